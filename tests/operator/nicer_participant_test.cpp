// The station's DDS threads run below the GUI thread's priority (operator issue: the GUI thread
// must not wait behind the camera stream's receive threads on a shared machine).
#include "nicer_participant.hpp"

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "pats/common/thread_priority.hpp"
#include "pats/comms/dds_environment.hpp"

namespace pats::operator_app {
namespace {

/// name → nice of this process's threads (the last one of a name wins).
std::map<std::string, int> threadNices() {
  std::map<std::string, int> out;
  for (const common::ThreadInfo& t : common::processThreads()) out[t.name] = t.nice;
  return out;
}

TEST(NicerParticipant, CycloneThreadsRunNicerThanTheCaller) {
  comms::useLoopbackConfigUnlessUserSet();
  const int base = common::currentThreadNice();
  const int want = std::min(base + kDdsThreadNice, common::kLowestNice);
  const auto participant = makeNicerParticipant(231);
  ASSERT_NE(participant, nullptr);
  EXPECT_EQ(common::currentThreadNice(), base);
  const auto nices = threadNices();
  int cyclone = 0;
  for (const char* name : {"recv", "tev", "gc", "dq.builtins", "dq.user", "recvUC", "recvMC", "lease"}) {
    const auto it = nices.find(name);
    if (it == nices.end()) continue;
    ++cyclone;
    EXPECT_EQ(it->second, want) << name;
  }
  EXPECT_GE(cyclone, 2) << "Cyclone's receive and timed-event threads should exist";
}

TEST(NicerParticipant, AnInvalidDomainThrowsOnTheCallingThread) {
  EXPECT_ANY_THROW(makeNicerParticipant(-5));
}

}  // namespace
}  // namespace pats::operator_app
