// pats-sim as a child process: --truth-json writes the scene truth after the first frame.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "child_process.hpp"

namespace pats::sim {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
constexpr const char* kDomain = "119";  // private to this test

TEST(PatsSimCli, WritesTheSceneTruthAfterTheFirstFrame) {
  const fs::path dir = fs::path(PATS_BINARY_DIR) / "tests" / "pats_sim_cli_truth";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path truth = dir / "truth.json";
  comms::testing::ChildProcess sim({std::string(PATS_BINARY_DIR) + "/bin/pats-sim", "--scene",
                                    "tabletop", "--loopback", "--domain", kDomain, "--no-cloud",
                                    "--speed", "0", "--duration", "2", "--truth-json",
                                    truth.string()});
  bool announced = false;
  while (auto line = sim.readLine(120s)) {
    if (line->rfind("pats-sim: truth written to ", 0) == 0) announced = true;
  }
  EXPECT_EQ(sim.wait(30s), 0);
  ASSERT_TRUE(announced);
  std::ifstream in(truth);
  ASSERT_TRUE(in.good());
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["scene"], "tabletop");
  ASSERT_EQ(json["objects"].size(), 10U);
  for (const auto& object : json["objects"]) {
    EXPECT_GT(object["visible_pixels"].get<int>(), 0) << object["name"];
    const int u = object["interior_pixel"]["u"];
    EXPECT_GE(u, object["bbox"]["u_min"].get<int>());
    EXPECT_LE(u, object["bbox"]["u_max"].get<int>());
  }
  EXPECT_FALSE(json["free_table_spots"].empty());
  EXPECT_FALSE(fs::exists(dir / "truth.json.partial"));
}

TEST(PatsSimCli, HelpDocumentsTheTruthFile) {
  comms::testing::ChildProcess sim({std::string(PATS_BINARY_DIR) + "/bin/pats-sim", "--help"});
  std::string help;
  while (auto line = sim.readLine(30s)) help += *line + "\n";
  EXPECT_EQ(sim.wait(10s), 0);
  EXPECT_NE(help.find("--truth-json"), std::string::npos);
  EXPECT_NE(help.find("interior_pixel"), std::string::npos);
  EXPECT_NE(help.find("free_table_spots"), std::string::npos);
}

}  // namespace
}  // namespace pats::sim
