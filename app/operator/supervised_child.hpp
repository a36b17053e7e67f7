#pragma once
/// \file
/// \brief A child program of the embedded default (pats-sim, pats-executor) as the station
/// supervises it: started (again) through pats::common::ChildProcess (pats/common/child_process.hpp:
/// fork + exec, no descriptor of ours inherited, a nice increment), its output forwarded to
/// ours, stopped cleanly (SIGTERM, then SIGKILL after a grace period), and an unexpected end
/// reported ("crashed (signal 9)", "exited with code 3") so the operator can restart it. The
/// child can be started at a lower CPU priority (a nice increment over the GUI thread's): the
/// simulated robot stands in for hardware with its own computer, the station's GUI must win the
/// shared cores.
///
/// Threading: GUI thread only (a QTimer there looks for an unexpected end every kWatchPeriodMs).

#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <memory>
#include <optional>

namespace pats::common {
class ChildProcess;
}

namespace pats::operator_app {

class SupervisedChild : public QObject {
  Q_OBJECT

 public:
  /// ms between two looks for an unexpected end (the strip shows it at most this late).
  static constexpr int kWatchPeriodMs = 100;

  /// `name` labels messages ("pats-sim"); `program` is the executable's path; `niceIncrement`
  /// (0..19, clamped) is added to our nice value in the child before exec (0: our priority).
  SupervisedChild(QString name, QString program, QStringList arguments, int niceIncrement = 0,
                  QObject* parent = nullptr);
  /// Stops the child (stop()).
  ~SupervisedChild() override;

  /// Starts it (again). False, with problem() set, when it cannot be started.
  bool start();
  /// SIGTERM, wait up to `graceMs`, then SIGKILL. Blocks the calling thread for at most that
  /// long (used on exit). Not reported as a problem.
  void stop(int graceMs = 5000);
  /// Whether the child runs (an end found here is reported as by the watch timer).
  bool running();
  /// The running (or last) child's process id; 0 before the first start.
  qint64 pid() const;
  const QString& name() const { return name_; }
  const QString& program() const { return program_; }
  int niceIncrement() const { return niceIncrement_; }
  /// Why it is not running when it should be ("crashed (signal 11)", "exited with code 3",
  /// "could not start …"); nullopt while it runs or after a requested stop.
  const std::optional<QString>& problem() const { return problem_; }
  /// How many times it ended unexpectedly.
  int unexpectedExits() const { return unexpectedExits_; }

 signals:
  /// It ended without stop() being called (problem() says how). Emitted from the event loop.
  void failed(const QString& name, const QString& problem);
  void started(const QString& name);

 private:
  /// Notes an unexpected end of the child (once per run); `emitNow` false queues the signal.
  void check(bool emitNow);

  QString name_, program_;
  QStringList arguments_;
  int niceIncrement_ = 0;
  std::unique_ptr<common::ChildProcess> process_;
  bool stopping_ = false;
  bool reported_ = false;
  std::optional<QString> problem_;
  int unexpectedExits_ = 0;
  QTimer watch_;
};

}  // namespace pats::operator_app
