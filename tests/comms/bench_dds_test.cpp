// A short end-to-end run of bench-dds (two real processes): the JSON report has the promised
// keys and figures that are consistent with each other. No speed is asserted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pats/common/child_process.hpp"

namespace pats::comms {
namespace {

using namespace std::chrono_literals;

/// Runs a short bench-dds on `domain` (plus `extra` flags) and checks its JSON report.
void checkShortRun(const std::string& domain, const std::string& extra, bool callbacks) {
  std::vector<std::string> args{PATS_BENCH_DDS_DRIVER, "bench-dds", "--json", "--seconds", "2",
                                "--ramp-seconds", "1", "--domain", domain};
  if (!extra.empty()) args.push_back(extra);
  common::ChildProcess bench(args);
  std::string text;
  while (auto line = bench.readLine(90s)) text += *line + "\n";
  ASSERT_EQ(bench.wait(30s), 0) << text;
  const auto j = nlohmann::json::parse(text);
  ASSERT_TRUE(j.contains("image_p99_ms"));
  ASSERT_TRUE(j.contains("reliable_lost"));
  ASSERT_TRUE(j.contains("cloud_max_hz"));
  ASSERT_EQ(j["topics"].size(), 4u);
  std::uint64_t keep_all_lost = 0;
  for (const auto& t : j["topics"]) {
    EXPECT_GT(t["sent"].get<std::uint64_t>(), 0u) << t["name"];
    EXPECT_LE(t["received"].get<std::uint64_t>(), t["sent"].get<std::uint64_t>()) << t["name"];
    EXPECT_EQ(t["lost"].get<std::uint64_t>(),
              t["sent"].get<std::uint64_t>() - t["received"].get<std::uint64_t>());
    EXPECT_LE(t["p50_ms"].get<double>(), t["p99_ms"].get<double>());
    if (t["qos"] == "reliable/keep-all") keep_all_lost += t["lost"].get<std::uint64_t>();
  }
  EXPECT_EQ(j["reliable_lost"].get<std::uint64_t>(), keep_all_lost);
  EXPECT_EQ(j["topics"][0]["sample_bytes"], 640 * 480 * 3);
  EXPECT_EQ(j["topics"][1]["sample_bytes"], 640 * 480 * 32);
  EXPECT_EQ(j["cloud_ramp"].size(), 6u);
  double expected_max = 0;
  for (const auto& step : j["cloud_ramp"]) {
    if (!step["sustained"].get<bool>()) break;
    expected_max = step["target_hz"].get<double>();
  }
  EXPECT_EQ(j["cloud_max_hz"].get<double>(), expected_max);
  // "loopback", or "loopback, realtime receive thread" where SCHED_FIFO is permitted.
  EXPECT_EQ(j["config"].get<std::string>().rfind("loopback", 0), 0u) << j["config"];
  EXPECT_EQ(j["callbacks"].get<bool>(), callbacks);
}

TEST(BenchDdsTest, ShortRunReportsEveryStream) { checkShortRun("46", "", false); }

// The subscriber taking samples in listener callbacks (Cyclone's receive thread) instead.
TEST(BenchDdsTest, ShortRunWithListenerCallbacks) { checkShortRun("54", "--callbacks", true); }

}  // namespace
}  // namespace pats::comms
