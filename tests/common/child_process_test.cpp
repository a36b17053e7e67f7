// pats::common::ChildProcess with real programs: stdout lines (a last one without '\n' too),
// exit codes and signals, SIGTERM then SIGKILL, the log file, the nice increment, no descriptor
// of ours in the child, a program that cannot start, and a destructor that a grandchild holding
// the output pipe does not hold up, and a child that dies with a parent killed by SIGKILL.
#include "pats/common/child_process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pats::common {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> sh(const std::string& script) { return {"/bin/sh", "-c", script}; }

TEST(ChildProcess, ReadsStdoutLineByLineAndTheLastLineWithoutANewline) {
  ChildProcess child(sh("echo one; echo two; printf three"));
  EXPECT_EQ(child.readLine(10s), "one");
  EXPECT_EQ(child.readLine(10s), "two");
  EXPECT_EQ(child.readLine(10s), "three");
  EXPECT_FALSE(child.readLine(10s).has_value());  // the end of its output
  EXPECT_EQ(child.wait(10s), 0);
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.exitStatus(), 0);
}

TEST(ChildProcess, WaitForLineSkipsOthersAndTimesOut) {
  ChildProcess child(sh("echo starting; echo ready 7; exec sleep 30"));
  const auto line =
      child.waitForLine([](const std::string& l) { return l.rfind("ready", 0) == 0; }, 10s);
  EXPECT_EQ(line, "ready 7");
  EXPECT_FALSE(child.waitForLine("never", 200ms));  // still running: the timeout ends the wait
  EXPECT_TRUE(child.running());
}

TEST(ChildProcess, ReportsTheExitCodeAndTheSignal) {
  ChildProcess exits(sh("exit 3"));
  EXPECT_EQ(exits.wait(10s), 3);
  ASSERT_TRUE(exits.ended().has_value());
  EXPECT_EQ(exits.ended()->describe(), "exited with code 3");
  ChildProcess crashes(sh("kill -SEGV $$"));
  EXPECT_EQ(crashes.wait(10s), -1);
  ASSERT_TRUE(crashes.ended().has_value());
  EXPECT_EQ(crashes.ended()->signal, SIGSEGV);
  EXPECT_EQ(crashes.ended()->describe(), "crashed (signal 11)");
  EXPECT_EQ(crashes.exitStatus(), -1);
  EXPECT_FALSE(crashes.signal(SIGTERM));  // ended: nothing is sent (its pid may be reused)
}

TEST(ChildProcess, TerminateSendsSigtermThenSigkillAfterTheGrace) {
  ChildProcess polite(sh("trap 'exit 5' TERM; echo ready; while :; do sleep 0.05; done"));
  ASSERT_TRUE(polite.waitForLine("ready", 10s));
  EXPECT_EQ(polite.terminate(10s), 5);  // its SIGTERM handler's code
  EXPECT_EQ(polite.ended()->signal, 0);
  ChildProcess deaf(sh("trap '' TERM; echo ready; while :; do sleep 0.05; done"));
  ASSERT_TRUE(deaf.waitForLine("ready", 10s));
  EXPECT_EQ(deaf.terminate(300ms), -1);
  EXPECT_EQ(deaf.ended()->signal, SIGKILL);
  EXPECT_FALSE(deaf.running());
}

TEST(ChildProcess, SignalReachesARunningChild) {
  ChildProcess child(sh("trap 'echo got USR1' USR1; echo ready; while :; do sleep 0.05; done"));
  ASSERT_TRUE(child.waitForLine("ready", 10s));
  ASSERT_TRUE(child.signal(SIGUSR1));
  EXPECT_TRUE(child.waitForLine("got USR1", 10s));
  child.killNow();
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.ended()->signal, SIGKILL);
}

TEST(ChildProcess, TheLogGetsStdoutLinesAndStderr) {
  const auto log = std::filesystem::temp_directory_path() /
                   ("pats_child_process_test_" + std::to_string(::getpid()) + ".log");
  std::filesystem::remove(log);
  {
    ChildProcess child("talker", sh("echo out; echo err >&2"), log);
    EXPECT_EQ(child.name(), "talker");
    EXPECT_EQ(child.readLine(10s), "out");
    EXPECT_EQ(child.wait(10s), 0);
  }  // the reader has written every line once the object is gone
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("out\n"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("err\n"), std::string::npos) << text.str();
  std::filesystem::remove(log);
  EXPECT_THROW(ChildProcess("talker", sh("true"), "/nonexistent/dir/x.log"), ChildProcessError);
}

TEST(ChildProcess, TheNiceIncrementIsAddedToOurs) {
  errno = 0;
  const int ours = ::getpriority(PRIO_PROCESS, 0);
  ChildOptions options;
  options.argv = {"/usr/bin/nice"};  // with no argument it prints its niceness
  options.nice_increment = 7;
  ChildProcess child(options);
  EXPECT_EQ(child.readLine(10s), std::to_string(std::min(ours + 7, 19)));
  options.nice_increment = 0;
  ChildProcess same(options);
  EXPECT_EQ(same.readLine(10s), std::to_string(ours));
}

TEST(ChildProcess, TheChildInheritsNoDescriptorButTheStandardOnes) {
  // An inheritable descriptor (as Cyclone DDS's sockets are) at a known number.
  const int fd = ::open("/dev/null", O_RDONLY);
  ASSERT_GE(fd, 0);
  constexpr int kHigh = 57;
  ASSERT_EQ(::dup2(fd, kHigh), kHigh);
  ::close(fd);
  ChildProcess child(sh("if [ -e /proc/self/fd/57 ]; then echo open; else echo closed; fi"));
  EXPECT_EQ(child.readLine(10s), "closed");
  ::close(kHigh);
}

TEST(ChildProcess, AProgramThatCannotStartIsOneClearError) {
  try {
    ChildProcess child(std::vector<std::string>{"/nonexistent/pats-sim", "--help"});
    FAIL() << "a missing program must throw";
  } catch (const ChildProcessError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot start /nonexistent/pats-sim: No such file or directory");
  }
  EXPECT_THROW(ChildProcess(std::vector<std::string>{}), ChildProcessError);
}

TEST(ChildProcess, InheritedOutputIsNotCaptured) {
  ChildOptions options;
  options.argv = sh("exit 0");
  options.output = ChildOutput::kInherit;
  ChildProcess child(options);
  EXPECT_FALSE(child.readLine(100ms).has_value());
  EXPECT_EQ(child.wait(10s), 0);
}

TEST(ChildProcess, AGrandchildHoldingTheOutputDoesNotHoldUpTheDestructor) {
  pid_t grandchild = -1;
  {
    ChildProcess child(sh("sleep 600 & echo $!; wait"));
    const auto line = child.readLine(10s);
    ASSERT_TRUE(line.has_value());
    grandchild = static_cast<pid_t>(std::stol(*line));
  }  // SIGKILL to the shell; `sleep 600` keeps the pipe open: the reader must stop anyway
  ASSERT_GT(grandchild, 0);
  EXPECT_EQ(::kill(grandchild, SIGKILL), 0);  // still there: it was holding the pipe
}

// A process that starts `sleep 300` as its ChildProcess, reports the sleeper's pid through a pipe
// and waits to be killed: the station or trial of the real programs, killed from outside.
struct KilledParent {
  pid_t parent = -1;
  pid_t child = -1;
};

KilledParent startParentOfASleeper(bool die_with_parent) {
  int report[2];
  if (::pipe(report) != 0) return {};
  const pid_t parent = ::fork();
  if (parent == 0) {
    ::close(report[0]);
    ChildOptions options;
    options.argv = {"/bin/sleep", "300"};
    options.output = ChildOutput::kInherit;
    options.die_with_parent = die_with_parent;
    ChildProcess sleeper(options);
    const pid_t pid = sleeper.pid();
    [[maybe_unused]] const ssize_t n = ::write(report[1], &pid, sizeof pid);
    while (true) ::pause();
  }
  ::close(report[1]);
  pid_t child = -1;
  if (::read(report[0], &child, sizeof child) != static_cast<ssize_t>(sizeof child)) child = -1;
  ::close(report[0]);
  return {parent, child};
}

// Alive and not a zombie (an orphan may be re-parented to a subreaper that has not reaped it).
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

bool endsWithin(pid_t pid, std::chrono::milliseconds deadline) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  while (alive(pid)) {
    if (std::chrono::steady_clock::now() > until) return false;
    ::usleep(10000);
  }
  return true;
}

TEST(ChildProcess, DiesWithAParentKilledBySigkill) {
  const KilledParent dying = startParentOfASleeper(true);
  const KilledParent keeping = startParentOfASleeper(false);
  ASSERT_GT(dying.child, 0);
  ASSERT_GT(keeping.child, 0);
  ASSERT_TRUE(alive(dying.child));
  ASSERT_TRUE(alive(keeping.child));
  for (const pid_t parent : {dying.parent, keeping.parent}) {
    ASSERT_EQ(::kill(parent, SIGKILL), 0);
    ASSERT_EQ(::waitpid(parent, nullptr, 0), parent);
  }
  EXPECT_TRUE(endsWithin(dying.child, 10s)) << "the child outlived its killed parent";
  // Without the setting the orphan goes on: the check above is what makes the difference.
  EXPECT_TRUE(alive(keeping.child));
  ::kill(keeping.child, SIGKILL);
  EXPECT_TRUE(endsWithin(keeping.child, 10s));
}

}  // namespace
}  // namespace pats::common
