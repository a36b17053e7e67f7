#include "nicer_participant.hpp"

#include <exception>
#include <thread>

#include "pats/common/thread_priority.hpp"
#include "pats/comms/dds_environment.hpp"

namespace pats::operator_app {

std::unique_ptr<comms::Participant> makeNicerParticipant(int domain, int increment) {
  const int nice = common::currentThreadNice() + increment;
  std::unique_ptr<comms::Participant> participant;
  std::exception_ptr error;
  std::thread([&] {
    try {
      common::lowerCurrentThreadTo(nice);
      const std::optional<std::string> ordinary = comms::ordinaryReceiveVariant();
      participant = ordinary ? std::make_unique<comms::Participant>(domain, *ordinary)
                             : std::make_unique<comms::Participant>(domain);
    } catch (...) {
      error = std::current_exception();
    }
  }).join();
  if (error) std::rethrow_exception(error);
  return participant;
}

}  // namespace pats::operator_app
