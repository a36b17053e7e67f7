// `pats faults` end to end: each scenario starts pats-sim and pats-executor itself (private
// loopback domain), injects its fault into a real process and judges from the simulator's joint
// log and truth. One test per scenario, each printing what it measured.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;

using pats::cli::testing::runCommand;

nlohmann::json scenario(const std::string& name, int domain) {
  const fs::path out = fs::path(PATS_BINARY_DIR) / "tests" / ("pats_faults_" + name);
  fs::remove_all(out);
  const std::string command = std::string(PATS_BINARY_DIR) + "/bin/pats faults --scenario " + name +
                              " --domain " + std::to_string(domain) + " --json --quiet --out " + out.string();
  int status = -1;
  const std::string text = runCommand(command, status);
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("scenarios") || j["scenarios"].size() != 1) {
    ADD_FAILURE() << "pats faults printed no report (status " << status << "): " << text;
    return nlohmann::json::object();
  }
  const auto& r = j["scenarios"][0];
  std::printf("%s: %s %s\n", name.c_str(), r["passed"].get<bool>() ? "passed" : "FAILED", r["figures"].dump().c_str());
  EXPECT_EQ(status == 0, r["passed"].get<bool>()) << "the exit status says the verdict";
  return r;
}

TEST(PatsFaults, AKilledExecutorLeavesTheArmAtRestWithinASecond) {
  const auto r = scenario("executor-kill", 181);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_LE(r["figures"]["rest_after_fault_s"].get<double>(), 1.0);
  EXPECT_EQ(r["figures"]["moving_before_fault"].get<double>(), 1.0);
}

TEST(PatsFaults, AKilledStationStopsTheArmWithinASecondAndTheObjectStaysHeld) {
  const auto r = scenario("station-kill", 182);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_LE(r["figures"]["rest_after_fault_s"].get<double>(), 1.0);
  EXPECT_FALSE(r["notes"]["held_after"].get<std::string>().empty());
}

TEST(PatsFaults, AFrozenStationStopsTheArmAndNothingMovesAfterItThaws) {
  const auto r = scenario("station-freeze", 183);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_EQ(r["figures"]["moved_after_sigcont"].get<double>(), 0.0);
}

TEST(PatsFaults, AFloodStaysBoundedAndEveryStopIsAcknowledgedWithin100ms) {
  const auto r = scenario("burst", 184);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_LE(r["figures"]["rss_growth_mb"].get<double>(), 50.0);
  EXPECT_LE(r["figures"]["stop_ack_p99_ms"].get<double>(), 100.0);
  EXPECT_EQ(r["figures"]["stops_timed"].get<double>(), 100.0);
}

TEST(PatsFaults, AnExecutorRestartedWhileHoldingPlacesTheObject) {
  const auto r = scenario("restart-holding", 185);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_TRUE(r["notes"]["held_after"].get<std::string>().empty());
}

TEST(PatsFaults, ARestartedStationGetsItsOwnAnswersAndNeverAnEarlierProcesss) {
  const auto r = scenario("restarted-station", 186);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_NE(r["notes"]["first_station"], r["notes"]["restarted_station"]);
}

TEST(PatsFaults, AnotherStationsConfirmOrCancelIsRefusedAndNothingMoves) {
  const auto r = scenario("two-stations", 187);
  ASSERT_TRUE(r.value("passed", false)) << r.value("reason", std::string("no report"));
  EXPECT_EQ(r["figures"]["moved"].get<double>(), 0.0);
}

}  // namespace
