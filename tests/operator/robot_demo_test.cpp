// `pats-operator --robot --domain N --demo --truth-json FILE --sim-pid PID --out DIR` against a
// pats-sim and a pats-executor this test starts itself on a private loopback domain: the scripted
// pick-and-place runs to SUCCESS with the embedded demo's progress lines and screenshots, the
// truth asked of the given simulator by SIGUSR1. And with no robot on the domain the demo fails
// with a message that says the robot never answered.
#include <gtest/gtest.h>
#include <unistd.h>

#include <QProcess>
#include <QProcessEnvironment>
#include <QTest>
#include <filesystem>
#include <memory>
#include <string>

#include "pats/comms/dds_environment.hpp"
#include "supervised_child.hpp"
#include "truth_taps.hpp"

namespace pats::operator_app {
namespace {

namespace fs = std::filesystem;

constexpr int kDemoMs = 280'000;
constexpr int kReadyMs = 90'000;

/// A domain of this test process: 200 … 229 by process id, away from the embedded default's
/// 100 … 199 and the usual 0.
int privateDomain() { return 200 + static_cast<int>(getpid() % 30); }

QString binary(const char* name) { return QString(PATS_BIN_DIR) + "/" + name; }

struct DemoRun {
  int exitCode = -1;
  bool finished = false;
  std::string output;
};

DemoRun runOperator(const QStringList& arguments, int timeoutMs) {
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(binary("pats-operator"), arguments);
  DemoRun run;
  if (!p.waitForStarted(10'000)) {
    run.output = "pats-operator did not start: " + p.errorString().toStdString();
    return run;
  }
  run.finished = p.waitForFinished(timeoutMs);
  if (!run.finished) {
    p.kill();
    p.waitForFinished(5'000);
  }
  run.output = p.readAll().toStdString();
  run.exitCode = p.exitCode();
  return run;
}

class OperatorRobotDemo : public ::testing::Test {
 protected:
  void SetUp() override {
    comms::useLoopbackConfigUnlessUserSet();  // children and pats-operator inherit it
    dir_ = fs::path(PATS_BINARY_DIR) / "operator-robot-demo" / std::to_string(getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    // The executor first: it stops commanding the arm before the simulator goes.
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->stop();
    children_.clear();
  }
  SupervisedChild& start(const char* name, const QStringList& arguments) {
    children_.push_back(std::make_unique<SupervisedChild>(name, binary(name), arguments, 5));
    EXPECT_TRUE(children_.back()->start()) << name;
    return *children_.back();
  }
  std::string truthPath() const { return (dir_ / "truth.json").string(); }

  fs::path dir_;
  std::vector<std::unique_ptr<SupervisedChild>> children_;
};

TEST_F(OperatorRobotDemo, PicksAndPlacesOnASimulatorAndExecutorStartedSeparately) {
  const QString domain = QString::number(privateDomain());
  SupervisedChild& sim =
      start("pats-sim", {"--scene", "cabinet1", "--seed", "0", "--domain", domain, "--loopback",
                         "--truth-json", QString::fromStdString(truthPath())});
  start("pats-executor", {"--domain", domain, "--loopback"});
  // pats-operator signals the simulator only after its first truth: wait for that here too,
  // so a slow start is told apart from a demo failure.
  ASSERT_TRUE(QTest::qWaitFor([&] { return fs::exists(truthPath()); }, kReadyMs))
      << "pats-sim wrote no truth";
  const auto first = readTruthIfWritten(truthPath());
  ASSERT_TRUE(first);

  const fs::path out = dir_ / "demo";
  const DemoRun run =
      runOperator({"--robot", "--domain", domain, "--demo", "--truth-json",
                   QString::fromStdString(truthPath()), "--sim-pid", QString::number(sim.pid()),
                   "--out", QString::fromStdString(out.string()), "--no-3d"},
                  kDemoMs);
  std::printf("%s\n", run.output.c_str());
  ASSERT_TRUE(run.finished) << "pats-operator --robot --demo did not finish";
  EXPECT_EQ(run.exitCode, 0);
  for (const char* line :
       {"joining a robot", "pats-operator: station ", "ready: ", "confirmed: the robot picks",
        "holding the object", "confirmed: the robot places",
        "done: asking the simulator where the object is", "SUCCESS"})
    EXPECT_NE(run.output.find(line), std::string::npos) << "missing: " << line;
  EXPECT_TRUE(fs::exists(out / "01_live.png"));
  EXPECT_TRUE(fs::exists(out / "08_done.png"));
  // The demo asked this simulator for its truth: at the start and after the place.
  const auto last = readTruthIfWritten(truthPath());
  ASSERT_TRUE(last);
  EXPECT_GE(last->sequence, first->sequence + 2);
}

TEST_F(OperatorRobotDemo, SaysTheRobotNeverAnsweredWhenNothingRunsOnTheDomain) {
  // A stand-in process id that is alive (never signalled: no truth file is ever written).
  SupervisedChild& sleeper = *children_.emplace_back(
      std::make_unique<SupervisedChild>("sleeper", "/bin/sleep", QStringList{"60"}));
  ASSERT_TRUE(sleeper.start());
  const DemoRun run = runOperator(
      {"--robot", "--domain", QString::number(privateDomain()), "--demo", "--truth-json",
       QString::fromStdString(truthPath()), "--sim-pid", QString::number(sleeper.pid()), "--out",
       QString::fromStdString((dir_ / "demo").string()), "--no-3d", "--ready-timeout", "4"},
      60'000);
  std::printf("%s\n", run.output.c_str());
  ASSERT_TRUE(run.finished);
  EXPECT_NE(run.exitCode, 0);
  EXPECT_NE(run.output.find("demo FAILED: the robot never answered"), std::string::npos);
  EXPECT_NE(run.output.find("truth missing"), std::string::npos);
  EXPECT_TRUE(sleeper.running()) << "the stand-in must not have been signalled";
}

TEST_F(OperatorRobotDemo, RefusesARobotDemoWithoutTheSimulatorsTruthAndPid) {
  const DemoRun run = runOperator({"--robot", "--demo", "--out", "unused"}, 30'000);
  ASSERT_TRUE(run.finished);
  EXPECT_EQ(run.exitCode, 2);
  EXPECT_NE(run.output.find("--robot --demo needs the simulator's --truth-json FILE and --sim-pid"),
            std::string::npos)
      << run.output;
}

}  // namespace
}  // namespace pats::operator_app
