# Driver -> executor (/gripper/state, reliable).

uint8 RESULT_NONE = 0
uint8 RESULT_SUCCEEDED = 1
uint8 RESULT_FAILED = 2                 # e.g. a grasp closed fully without contact
uint8 RESULT_REJECTED = 3               # expired or malformed command

std_msgs/Header header                  # stamp: measurement time
float64 width                           # current opening (metres)
bool moving                             # the fingers are moving
bool grasped                            # an object is held (contact with force)
float64 force                           # measured grip force (newtons, 0 when open or moving freely)
string last_request_id                  # the command last_result refers to
uint8 last_result                       # RESULT_*
