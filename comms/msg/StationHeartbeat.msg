# Station -> executor (/pats/heartbeat, best effort, volatile, keep last 1).
# Sent at 20 Hz from the station's GUI thread (a frozen GUI counts as lost). During a motion the
# executor stops the arm when the confirming station sends none for its lease (250 ms).

std_msgs/Header header                  # stamp: when sent (the station's clock)
uint64 station_id                       # the sending station process (random, never 0)
uint64 sequence                         # +1 per beat
string station_name                     # for people: configured name, else host:pid
