// ChildProcess: the embedded default's children start at a lower CPU priority than the station
// (a nice increment over ours, read back from /proc/<pid>/stat), an increment of 0 keeps ours,
// and a child stops cleanly (SIGTERM) and is not reported as a problem.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <QCoreApplication>
#include <algorithm>
#include <cerrno>
#include <fstream>
#include <sstream>
#include <string>

#include "child_process.hpp"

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
  ChildProcess child("sleeper", "/bin/sleep", {"30"}, 10);
  ASSERT_TRUE(child.start());
  ASSERT_GT(child.pid(), 0);
  EXPECT_EQ(niceOf(child.pid()), std::min(ourNice() + 10, 19));
  if (ourNice() < 19) EXPECT_GT(niceOf(child.pid()), niceOf(::getpid()));  // (19 is the floor)
  child.stop(2000);
  EXPECT_FALSE(child.running());
  EXPECT_FALSE(child.problem().has_value());
  EXPECT_EQ(child.unexpectedExits(), 0);
}

TEST(OperatorChildProcess, IncrementZeroKeepsOurPriorityAndRestartsKeepTheIncrement) {
  ChildProcess same("sleeper", "/bin/sleep", {"30"});
  ASSERT_TRUE(same.start());
  EXPECT_EQ(niceOf(same.pid()), ourNice());
  same.stop(2000);

  ChildProcess nicer("sleeper", "/bin/sleep", {"30"}, 5);
  ASSERT_TRUE(nicer.start());
  const long long first = nicer.pid();
  nicer.stop(2000);
  ASSERT_TRUE(nicer.start());  // a restart (the strip's Restart button) gets the same increment
  EXPECT_NE(nicer.pid(), first);
  EXPECT_EQ(niceOf(nicer.pid()), std::min(ourNice() + 5, 19));
  nicer.stop(2000);
  EXPECT_FALSE(nicer.running());
}

}  // namespace
}  // namespace pats::operator_app

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
