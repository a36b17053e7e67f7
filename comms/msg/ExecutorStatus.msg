# Executor -> operator (/pats/status, reliable, transient local, keep last 1, liveliness lease).
# Published on every change and periodically; a late joiner receives the last one.

uint8 STATE_IDLE = 0
uint8 STATE_PLANNING = 1
uint8 STATE_AWAITING_CONFIRMATION = 2
uint8 STATE_EXECUTING = 3
uint8 STATE_STOPPED = 4
uint8 STATE_ERROR = 5

uint8 RESULT_NONE = 0
uint8 RESULT_SUCCEEDED = 1
uint8 RESULT_FAILED = 2
uint8 RESULT_REJECTED = 3
uint8 RESULT_CANCELLED = 4
uint8 RESULT_STOPPED = 5

uint8 LATCH_NONE = 0
uint8 LATCH_STOP = 1                    # a STOP: nothing moves until a RESUME
uint8 LATCH_STATION_LOST = 2            # the confirming station's heartbeat lapsed during a motion
uint8 LATCH_FAULT = 3                   # the executor stopped the arm on a fault of its own

std_msgs/Header header                  # stamp: when published
uint8 state                             # STATE_*
string phase                            # current execution phase (e.g. "approach", "close", "lift"), empty when idle
float32 progress                        # progress of the current request, 0..1
uint64 owner_station_id                 # station whose request is planned / executed (0 when idle)
string current_request_id               # request being planned / executed (empty when idle)
bool holding                            # the gripper holds an object
uint64 last_station_id                  # station of the request last_result refers to
uint8 last_result                       # RESULT_* of the last finished request
string last_request_id                  # the request last_result refers to
uint8 latch                             # LATCH_*
uint64 latch_station_id                 # the station that stopped it, or the station lost (0 when not latched)
uint64 latch_command_id                 # the STOP command that latched it (its echo; 0 otherwise)
uint32 queue_length                     # requests waiting to be planned
string message                          # human-readable detail for the operator
