# Executor -> operator (/pats/plan, reliable): the answer to a GraspRequest or PlaceRequest.
# Either a proposal (accepted = true) the operator confirms with a pats_msgs/Command, or a
# rejection (accepted = false) with a machine-readable code and a human-readable reason.

uint8 KIND_GRASP = 0
uint8 KIND_PLACE = 1

uint8 APPROACH_TOP = 0                  # gripper comes down along -z of the base frame
uint8 APPROACH_SIDE = 1                 # gripper comes in horizontally

uint8 REJECT_NONE = 0
uint8 REJECT_EXPIRED = 1                # the request's expiry had passed when it was examined
uint8 REJECT_UNKNOWN_REQUEST = 2        # no such request id (e.g. a confirm for a plan never made)
uint8 REJECT_NO_SNAPSHOT = 3            # no cloud for the snapshot stamp in the executor's ring
uint8 REJECT_INVALID = 4                # malformed request (empty mask, pixel outside the image, ...)
uint8 REJECT_NO_GRASP = 5               # no feasible grasp / place pose for the selection
uint8 REJECT_NO_PATH = 6                # motion planning failed
uint8 REJECT_BUSY = 7                   # executor is executing another request
uint8 REJECT_QUEUE_FULL = 8             # admission: 4 waiting requests of this station, or 8 in all
uint8 REJECT_WRONG_STATION = 9          # the request belongs to another station, or its station id to another participant
uint8 REJECT_LATCHED = 10               # stopped (STOP or a lost station): Resume first
uint8 REJECT_STALE_STATE = 11           # the newest joint state was older than 100 ms when planning started
uint8 REJECT_HAND_FULL = 12             # a grasp while the hand holds an object
uint8 REJECT_HAND_EMPTY = 13            # a place with nothing in the hand

std_msgs/Header header                  # stamp: when planned; frame_id: frame of the poses (the robot base frame)
uint64 station_id                       # the station that sent the request
string request_id                       # the request this answers
uint8 kind                              # KIND_*
bool accepted                           # true: proposal; false: rejection
uint8 reject_code                       # REJECT_* (REJECT_NONE when accepted)
string reason                           # why it was rejected (empty when accepted)
builtin_interfaces/Duration confirm_within  # a confirmation arriving later than this after the plan was sent is rejected
geometry_msgs/Pose pose                 # grasp (or place) pose of the tool centre point, header.frame_id, metres
uint8 approach_type                     # APPROACH_*
float64 width                           # gripper opening at the grasp (metres)
geometry_msgs/Vector3 approach          # unit direction of the final approach motion, header.frame_id
float64 approach_distance               # length of the straight final approach (metres)
trajectory_msgs/JointTrajectory trajectory  # the planned arm motion to the pre-grasp pose
