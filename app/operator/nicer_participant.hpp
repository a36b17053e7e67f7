#pragma once
// The operator's DDS participant with Cyclone DDS's threads below the GUI thread's priority,
// none of them realtime.

#include <memory>

#include "pats/comms/participant.hpp"

namespace pats::operator_app {

/// Cyclone's threads of the station (receive, timed events, delivery queues, ...) run this much
/// nicer than the GUI thread: they take in full-rate camera frames and clouds, and on a shared
/// machine a frame a few ms late is better than a late repaint.
inline constexpr int kDdsThreadNice = 5;

/// \brief A participant on `domain`, made on a short-lived thread `increment` nicer than the
/// calling thread. When it is the process's first participant on that domain, Cyclone starts the
/// domain's threads from that thread and they inherit its nice value; with an existing one they
/// keep theirs. Where the process's configuration is the loopback one with a realtime receive
/// thread (root: the embedded children inherit it), the station's own domain is made without
/// it: a SCHED_FIFO thread is above every nice value, and taking in a preview cloud it would keep
/// the GUI thread off its core. The calling thread's
/// priority is untouched. Blocks until made; throws what comms::Participant throws (on the
/// calling thread).
std::unique_ptr<comms::Participant> makeNicerParticipant(int domain, int increment = kDdsThreadNice);

}  // namespace pats::operator_app
