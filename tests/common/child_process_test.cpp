// pats::common::ChildProcess with real programs: stdout lines (a last one without '\n' too),
// exit codes and signals, SIGTERM then SIGKILL, the log file, the nice increment, no descriptor
// of ours in the child, a program that cannot start, and a destructor that a grandchild holding
// the output pipe does not hold up.
#include "pats/common/child_process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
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

}  // namespace
}  // namespace pats::common
