# Operator -> executor (/pats/command, reliable, keep all).
# CONFIRM and CANCEL name the request (and its Plan) by request_id; STOP halts everything at once,
# whatever request_id says.

uint8 ACTION_CONFIRM = 0
uint8 ACTION_CANCEL = 1
uint8 ACTION_STOP = 2                   # any station; latches the executor until a RESUME
uint8 ACTION_RESUME = 3                 # releases the latch of a STOP or a lost station

std_msgs/Header header                  # stamp: when sent
uint64 station_id                       # the sending station process
uint64 command_id                       # per-station sequence; a STOP's is echoed by ExecutorStatus.latch_command_id
string request_id                       # the request this command is about (ignored for STOP and RESUME)
uint8 action                            # ACTION_*
builtin_interfaces/Duration time_to_live  # reject once this long after receipt (STOP is never rejected as expired)
