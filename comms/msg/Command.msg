# Operator -> executor (/pats/command, reliable, keep all).
# CONFIRM and CANCEL name the request (and its Plan) by request_id; STOP halts everything at once,
# whatever request_id says.

uint8 ACTION_CONFIRM = 0
uint8 ACTION_CANCEL = 1
uint8 ACTION_STOP = 2

std_msgs/Header header                  # stamp: when sent
string request_id                       # the request this command is about (ignored for STOP)
uint8 action                            # ACTION_*
builtin_interfaces/Time expiry          # reject after this wall-clock time (STOP is never rejected as expired)
