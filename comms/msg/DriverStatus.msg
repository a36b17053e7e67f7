# Driver -> executor (/pats_driver/status, reliable, transient local, keep last 1).
# What the driver made of the last trajectory it received, and whether it is moving.

std_msgs/Header header                  # stamp: when published
builtin_interfaces/Time trajectory_stamp  # header.stamp of the last trajectory received
bool trajectory_accepted                # false: it was refused and the previous one goes on
string reason                           # why it was refused (empty when accepted)
bool executing                          # the arm follows a trajectory (false: holding)
string fault                            # the driver's own fault (empty when none)
