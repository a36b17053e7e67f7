#include "supervised_child.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "pats/common/child_process.hpp"

namespace pats::operator_app {
namespace {
constexpr int kLowestPriority = 19;  // the largest nice increment that means anything
}  // namespace

SupervisedChild::SupervisedChild(QString name, QString program, QStringList arguments,
                                 int niceIncrement, QObject* parent)
    : QObject(parent),
      name_(std::move(name)),
      program_(std::move(program)),
      arguments_(std::move(arguments)),
      niceIncrement_(std::clamp(niceIncrement, 0, kLowestPriority)) {
  watch_.setInterval(kWatchPeriodMs);
  connect(&watch_, &QTimer::timeout, this, [this] { check(true); });
}

SupervisedChild::~SupervisedChild() { stop(); }

bool SupervisedChild::start() {
  if (running()) return true;
  common::ChildOptions options;
  options.name = name_.toStdString();
  options.argv.push_back(program_.toStdString());
  for (const QString& a : arguments_) options.argv.push_back(a.toStdString());
  options.output = common::ChildOutput::kInherit;  // forwarded: the children's lines are ours
  options.nice_increment = niceIncrement_;
  stopping_ = false;
  reported_ = false;
  problem_.reset();
  process_.reset();  // the last run, ended and reaped
  try {
    process_ = std::make_unique<common::ChildProcess>(std::move(options));
  } catch (const common::ChildProcessError& e) {
    problem_ = QString::fromStdString(e.what());
    return false;
  }
  std::printf("pats-operator: started %s (pid %lld, nice +%d): %s %s\n", qPrintable(name_),
              static_cast<long long>(process_->pid()), niceIncrement_, qPrintable(program_),
              qPrintable(arguments_.join(' ')));
  std::fflush(stdout);
  watch_.start();
  emit started(name_);
  return true;
}

void SupervisedChild::stop(int graceMs) {
  watch_.stop();
  if (process_ == nullptr || !process_->running()) return;
  stopping_ = true;
  process_->terminate(std::chrono::milliseconds(graceMs));  // both children end cleanly on SIGTERM
  if (process_->ended() && process_->ended()->signal == SIGKILL) {
    std::fprintf(stderr, "pats-operator: %s did not stop within %d ms, killed it\n",
                 qPrintable(name_), graceMs);
  }
}

bool SupervisedChild::running() {
  if (process_ == nullptr) return false;
  const bool alive = process_->running();
  if (!alive) check(false);
  return alive;
}

qint64 SupervisedChild::pid() const { return process_ != nullptr ? process_->pid() : 0; }

void SupervisedChild::check(bool emitNow) {
  if (process_ == nullptr || stopping_ || reported_ || process_->running()) return;
  reported_ = true;
  watch_.stop();
  ++unexpectedExits_;
  const auto& ended = process_->ended();
  problem_ = QString::fromStdString(ended ? ended->describe() : std::string("ended"));
  std::fprintf(stderr, "pats-operator: %s %s\n", qPrintable(name_), qPrintable(*problem_));
  if (emitNow) {
    emit failed(name_, *problem_);
  } else {  // found by a caller of running(): not inside its call
    QMetaObject::invokeMethod(
        this, [this, problem = *problem_] { emit failed(name_, problem); }, Qt::QueuedConnection);
  }
}

}  // namespace pats::operator_app
