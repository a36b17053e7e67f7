// Debian's ddsperf (not ours) runs a ping/pong across two processes over the same loopback
// configuration pats uses, proving discovery and data flow without multicast.
#include <gtest/gtest.h>

#include <string>

#include "pats/common/child_process.hpp"
#include "pats/comms/dds_environment.hpp"

namespace pats::comms {
namespace {

using common::ChildProcess;
using namespace std::chrono_literals;

TEST(DdsperfTest, PingPongOverLoopbackConfig) {
  const std::string ddsperf = PATS_DDSPERF;
  if (ddsperf.empty() || ddsperf.find("NOTFOUND") != std::string::npos) {
    GTEST_SKIP() << "ddsperf (cyclonedds-tools) not installed";
  }
  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
  ASSERT_EQ(useLoopbackConfigUnlessUserSet(), DdsConfigSource::kLoopback);
  const std::string domain = "45";
  ChildProcess pong({ddsperf, "-i", domain, "-D", "12", "pong"});
  // -Qminmatch/-Qroundtrips make ddsperf's exit status the verdict.
  ChildProcess ping({ddsperf, "-i", domain, "-D", "4", "-Qminmatch:1", "-Qinitwait:8",
                     "-Qroundtrips:20", "ping", "50Hz"});
  int roundtrip_lines = 0;
  while (auto line = ping.readLine(15s)) {
    if (line->find(" size ") != std::string::npos && line->find("cnt") != std::string::npos) {
      ++roundtrip_lines;
    }
  }
  EXPECT_EQ(ping.wait(15s), 0) << "ddsperf ping failed its success criteria";
  EXPECT_GE(roundtrip_lines, 1) << "ddsperf printed no round-trip statistics";
}

}  // namespace
}  // namespace pats::comms
