# Executor -> driver (/gripper/command, reliable).

uint8 MODE_MOVE = 0                     # move the fingers to `width` at `speed`
uint8 MODE_GRASP = 1                    # close at `speed` until contact, then hold with `force`
uint8 MODE_STOP = 2                     # stop the fingers where they are

std_msgs/Header header                  # stamp: when sent
string request_id                       # unique per command, echoed by GripperState.last_request_id
builtin_interfaces/Time expiry          # the driver rejects the command after this wall-clock time
uint8 mode                              # MODE_*
float64 width                           # target opening (metres), MODE_MOVE
float64 speed                           # finger speed (metres per second)
float64 force                           # grasp force (newtons), MODE_GRASP
