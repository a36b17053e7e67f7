// The station's DDS threads run below the GUI thread's priority (operator issue: the GUI thread
// must not wait behind the camera stream's receive threads on a shared machine).
#include "nicer_participant.hpp"

#include <sched.h>
#include <stdlib.h>

#include <chrono>
#include <map>
#include <thread>
#include <string>

#include <gtest/gtest.h>

#include "pats/common/thread_priority.hpp"
#include "pats/comms/dds_environment.hpp"

namespace pats::operator_app {
namespace {

/// name → nice of this process's threads (the last one of a name wins), once threads named
/// "recv" and "tev" are there or after 5 s: a thread names itself after it starts, so on a
/// loaded host Cyclone's may still be unnamed right after the participant is made.
std::map<std::string, int> threadNices() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {
    std::map<std::string, int> out;
    for (const common::ThreadInfo& t : common::processThreads()) out[t.name] = t.nice;
    if ((out.count("recv") > 0 && out.count("tev") > 0) || std::chrono::steady_clock::now() > deadline) return out;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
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

// Where the loopback configuration runs the receive thread realtime (root, CAP_SYS_NICE), the
// station's participant still gets an ordinary one: SCHED_FIFO would be above the GUI thread
// whatever its nice value. The environment (what the embedded children inherit) keeps realtime.
TEST(NicerParticipant, TheReceiveThreadIsNotRealtimeEvenWhereTheConfigurationAsksForIt) {
  if (!comms::realtimeThreadsPermitted()) GTEST_SKIP() << "this process may not run realtime threads";
  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
  ASSERT_EQ(unsetenv("PATS_DDS_REALTIME_RECEIVE"), 0);
  comms::useLoopbackConfigUnlessUserSet();
  ASSERT_EQ(comms::describeDdsConfig(), "loopback, realtime receive thread");
  const auto participant = makeNicerParticipant(229);
  ASSERT_NE(participant, nullptr);
  ASSERT_EQ(threadNices().count("recv"), 1U);
  int recv = 0;
  for (const common::ThreadInfo& t : common::processThreads()) {
    if (t.name != "recv") continue;
    ++recv;
    EXPECT_EQ(sched_getscheduler(t.tid), SCHED_OTHER) << "thread " << t.tid;
  }
  EXPECT_EQ(recv, 1);
  EXPECT_EQ(comms::describeDdsConfig(), "loopback, realtime receive thread") << "the children's";
  // A plain participant on another domain takes the environment's configuration: realtime.
  const comms::Participant plain(228);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  std::size_t named = 0;
  while (named < 2 && std::chrono::steady_clock::now() < deadline) {
    named = 0;
    for (const common::ThreadInfo& t : common::processThreads()) named += t.name == "recv" ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(named, 2U) << "both domains' receive threads";
  int realtime = 0;
  for (const common::ThreadInfo& t : common::processThreads())
    if (t.name == "recv" && sched_getscheduler(t.tid) == SCHED_FIFO) ++realtime;
  EXPECT_EQ(realtime, 1);
}

TEST(NicerParticipant, AnInvalidDomainThrowsOnTheCallingThread) {
  EXPECT_ANY_THROW(makeNicerParticipant(-5));
}

}  // namespace
}  // namespace pats::operator_app
