// SupervisedChild: the embedded default's children start at a lower CPU priority than the station
// (a nice increment over ours, read back from /proc/<pid>/stat), an increment of 0 keeps ours,
// and a child stops cleanly (SIGTERM) and is not reported as a problem.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <QCoreApplication>
#include <QSignalSpy>
#include <algorithm>
#include <cerrno>
#include <fstream>
#include <sstream>
#include <string>

#include "supervised_child.hpp"

namespace pats::operator_app {
namespace {

/// Field 19 of /proc/<pid>/stat (the nice value); the comm field may hold spaces, so the
/// fields are counted after its closing parenthesis.
int niceOf(long long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return 1000;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 19; ++i) rest >> field;  // fields 3 (state) .. 19 (nice)
  return std::stoi(field);
}

int ourNice() {
  errno = 0;
  return ::getpriority(PRIO_PROCESS, 0);
}

TEST(OperatorChildProcess, StartsWithTheNiceIncrementOverOurs) {
  SupervisedChild child("sleeper", "/bin/sleep", {"30"}, 10);
  ASSERT_TRUE(child.start());
  ASSERT_GT(child.pid(), 0);
  EXPECT_EQ(niceOf(child.pid()), std::min(ourNice() + 10, 19));
  if (ourNice() < 19) {  // (19 is the floor)
    EXPECT_GT(niceOf(child.pid()), niceOf(::getpid()));
  }
  child.stop(2000);
  EXPECT_FALSE(child.running());
  EXPECT_FALSE(child.problem().has_value());
  EXPECT_EQ(child.unexpectedExits(), 0);
}

TEST(OperatorChildProcess, IncrementZeroKeepsOurPriorityAndRestartsKeepTheIncrement) {
  SupervisedChild same("sleeper", "/bin/sleep", {"30"});
  ASSERT_TRUE(same.start());
  EXPECT_EQ(niceOf(same.pid()), ourNice());
  same.stop(2000);

  SupervisedChild nicer("sleeper", "/bin/sleep", {"30"}, 5);
  ASSERT_TRUE(nicer.start());
  const long long first = nicer.pid();
  nicer.stop(2000);
  ASSERT_TRUE(nicer.start());  // a restart (the strip's Restart button) gets the same increment
  EXPECT_NE(nicer.pid(), first);
  EXPECT_EQ(niceOf(nicer.pid()), std::min(ourNice() + 5, 19));
  nicer.stop(2000);
  EXPECT_FALSE(nicer.running());
}

TEST(OperatorChildProcess, AnUnexpectedEndIsReportedOnceAndARestartClearsIt) {
  SupervisedChild quitter("quitter", "/bin/sh", {"-c", "exit 3"});
  QSignalSpy failed(&quitter, &SupervisedChild::failed);
  ASSERT_TRUE(quitter.start());
  ASSERT_TRUE(failed.wait(5000));
  EXPECT_EQ(failed.at(0).at(0).toString(), "quitter");
  EXPECT_EQ(failed.at(0).at(1).toString(), "exited with code 3");
  EXPECT_FALSE(quitter.running());
  ASSERT_TRUE(quitter.problem().has_value());
  EXPECT_EQ(*quitter.problem(), "exited with code 3");
  EXPECT_FALSE(failed.wait(3 * SupervisedChild::kWatchPeriodMs));  // once, not on every look
  EXPECT_EQ(quitter.unexpectedExits(), 1);

  SupervisedChild crasher("crasher", "/bin/sh", {"-c", "kill -KILL $$"});
  QSignalSpy crashed(&crasher, &SupervisedChild::failed);
  ASSERT_TRUE(crasher.start());
  ASSERT_TRUE(crashed.wait(5000));
  EXPECT_EQ(*crasher.problem(), "crashed (signal 9)");

  QSignalSpy crashedAgain(&crasher, &SupervisedChild::failed);
  ASSERT_TRUE(crasher.start());  // the strip's Restart
  EXPECT_FALSE(crasher.problem().has_value());
  ASSERT_TRUE(crashedAgain.wait(5000));  // the new run is watched too
  EXPECT_EQ(crasher.unexpectedExits(), 2);
}

TEST(OperatorChildProcess, AProgramThatCannotStartIsAProblemNotACrash) {
  SupervisedChild missing("missing", "/nonexistent/pats-sim", {});
  QSignalSpy failed(&missing, &SupervisedChild::failed);
  EXPECT_FALSE(missing.start());
  EXPECT_FALSE(missing.running());
  ASSERT_TRUE(missing.problem().has_value());
  EXPECT_TRUE(missing.problem()->contains("/nonexistent/pats-sim")) << missing.problem()->toStdString();
  EXPECT_TRUE(missing.problem()->contains("No such file")) << missing.problem()->toStdString();
  EXPECT_EQ(missing.unexpectedExits(), 0);
  EXPECT_EQ(failed.count(), 0);
}

}  // namespace
}  // namespace pats::operator_app

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
