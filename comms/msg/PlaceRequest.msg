# Operator -> executor (/pats/place_request, reliable, keep all).
# "Put the held object down at `pixel` of the snapshot stamped `snapshot_stamp`."
# Answered by a pats_msgs/Plan with the same request_id.

std_msgs/Header header                  # stamp: when sent; frame_id: camera optical frame of the snapshot
uint64 station_id                       # the sending station process (random, never 0)
string request_id                       # per-station sequence
string grasp_request_id                 # the grasp whose object is being placed (empty if unknown)
builtin_interfaces/Duration time_to_live  # reject once this long after receipt (the executor's clock)
builtin_interfaces/Time snapshot_stamp  # header.stamp of the colour image the target was tapped on
uint32 pixel_u                          # column of the place target (pixels)
uint32 pixel_v                          # row of the place target (pixels)
