#include "child_process.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>

namespace pats::operator_app {

ChildProcess::ChildProcess(QString name, QString program, QStringList arguments,
                           int niceIncrement, QObject* parent)
    : QObject(parent),
      name_(std::move(name)),
      program_(std::move(program)),
      arguments_(std::move(arguments)),
      niceIncrement_(std::clamp(niceIncrement, 0, 19)) {}

ChildProcess::~ChildProcess() { stop(); }

bool ChildProcess::start() {
  if (running()) return true;
  if (process_ != nullptr) {
    process_->disconnect(this);
    process_->deleteLater();
  }
  process_ = new QProcess(this);
  process_->setProgram(program_);
  process_->setArguments(arguments_);
  process_->setProcessChannelMode(QProcess::ForwardedChannels);
  // Cyclone DDS does not open its sockets close-on-exec: without this the child would keep this
  // process's DDS sockets bound (alive after we exit). Runs in the forked child before exec, so
  // only async-signal-safe calls; Qt's own start-up pipe is close-on-exec already.
  // The nice increment: setpriority of the forked process (its one thread), relative to the
  // thread that forked (ours, the GUI thread); every thread the child makes inherits it.
  const int increment = niceIncrement_;
  process_->setChildProcessModifier([increment] {
    const long limit = ::sysconf(_SC_OPEN_MAX);
    const int last = limit > 0 && limit < 65536 ? static_cast<int>(limit) : 65536;
    for (int fd = 3; fd < last; ++fd) ::fcntl(fd, F_SETFD, FD_CLOEXEC);
    if (increment > 0) {
      errno = 0;
      const int current = ::getpriority(PRIO_PROCESS, 0);
      if (errno == 0) ::setpriority(PRIO_PROCESS, 0, std::min(current + increment, 19));
    }
  });
  connect(process_, &QProcess::finished, this, &ChildProcess::onFinished);
  connect(process_, &QProcess::errorOccurred, this, &ChildProcess::onError);
  stopping_ = false;
  problem_.reset();
  process_->start();
  if (!process_->waitForStarted(10000)) {
    problem_ = "could not start " + program_ + ": " + process_->errorString();
    return false;
  }
  std::printf("pats-operator: started %s (pid %lld, nice +%d): %s %s\n", qPrintable(name_),
              static_cast<long long>(process_->processId()), niceIncrement_, qPrintable(program_),
              qPrintable(arguments_.join(' ')));
  std::fflush(stdout);
  emit started(name_);
  return true;
}

void ChildProcess::stop(int graceMs) {
  if (process_ == nullptr || process_->state() == QProcess::NotRunning) return;
  stopping_ = true;
  process_->terminate();  // SIGTERM: both children shut down cleanly on it
  if (!process_->waitForFinished(graceMs)) {
    std::fprintf(stderr, "pats-operator: %s did not stop within %d ms, killing it\n",
                 qPrintable(name_), graceMs);
    process_->kill();
    process_->waitForFinished(2000);
  }
}

bool ChildProcess::running() const {
  return process_ != nullptr && process_->state() != QProcess::NotRunning;
}

qint64 ChildProcess::pid() const { return process_ != nullptr ? process_->processId() : 0; }

void ChildProcess::onFinished(int exitCode, QProcess::ExitStatus status) {
  if (stopping_) return;
  ++unexpectedExits_;
  problem_ = status == QProcess::CrashExit ? QString("crashed") : QString("exited with code %1").arg(exitCode);
  std::fprintf(stderr, "pats-operator: %s %s\n", qPrintable(name_), qPrintable(*problem_));
  emit failed(name_, *problem_);
}

void ChildProcess::onError(QProcess::ProcessError error) {
  if (error == QProcess::FailedToStart && !stopping_) {
    problem_ = "could not start: " + process_->errorString();
    ++unexpectedExits_;
    emit failed(name_, *problem_);
  }
}

}  // namespace pats::operator_app
