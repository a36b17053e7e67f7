#include "nicer_participant.hpp"

#include <exception>
#include <thread>

#include "pats/common/thread_priority.hpp"

namespace pats::operator_app {

std::unique_ptr<comms::Participant> makeNicerParticipant(int domain, int increment) {
  const int nice = common::currentThreadNice() + increment;
  std::unique_ptr<comms::Participant> participant;
  std::exception_ptr error;
  std::thread([&] {
    try {
      common::lowerCurrentThreadTo(nice);
      participant = std::make_unique<comms::Participant>(domain);
    } catch (...) {
      error = std::current_exception();
    }
  }).join();
  if (error) std::rethrow_exception(error);
  return participant;
}

}  // namespace pats::operator_app
