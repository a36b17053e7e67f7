# Operator -> executor (/pats/grasp_request, reliable, keep all).
# "Grasp the object under `pixel`, selected by `mask`, in the snapshot stamped `snapshot_stamp`."
# The executor pairs the mask with the organized cloud of the same instant and answers with a
# pats_msgs/Plan carrying the same request_id (a proposal, or a rejection with its reason).

std_msgs/Header header                  # stamp: when the operator sent it; frame_id: camera optical frame of the snapshot
uint64 station_id                       # the sending station process (random, never 0), echoed by every answer
string request_id                       # per-station sequence (decimal digits), echoed by Plan, Command and ExecutorStatus
builtin_interfaces/Duration time_to_live  # the executor rejects the request, never acts on it, once this long after receipt (its own clock)
builtin_interfaces/Time snapshot_stamp  # header.stamp of the colour image the mask was drawn on
uint32 pixel_u                          # column of the operator's grasp point (pixels, 0 = left)
uint32 pixel_v                          # row of the operator's grasp point (pixels, 0 = top)
sensor_msgs/Image mask                  # mono8, size of the snapshot, 255 = selected segment, 0 = background
