#pragma once
/// \file
/// \brief A child program of the embedded default (pats-sim, pats-executor): started with
/// QProcess, its output forwarded to ours, stopped cleanly (SIGTERM, then SIGKILL after a grace
/// period), and an unexpected exit reported (crashed / exited with code N) so the operator can
/// restart it. The child can be started at a lower CPU priority (a nice increment over ours):
/// the simulated robot stands in for hardware with its own computer, the station's GUI must
/// win the shared cores. GUI thread only.

#include <QObject>
#include <QProcess>
#include <QString>
#include <QStringList>
#include <optional>

namespace pats::operator_app {

class ChildProcess : public QObject {
  Q_OBJECT

 public:
  /// `name` labels messages ("pats-sim"); `program` is the executable path; `niceIncrement`
  /// (0..19) is added to our nice value in the child before exec (0: same priority as us).
  ChildProcess(QString name, QString program, QStringList arguments, int niceIncrement = 0,
               QObject* parent = nullptr);
  /// Stops the child (stop()).
  ~ChildProcess() override;

  /// Starts it (again). False, with problem() set, when it cannot be started.
  bool start();
  /// SIGTERM, wait up to `graceMs`, then SIGKILL. Blocks the calling thread for at most that
  /// long (used on exit). Not reported as a problem.
  void stop(int graceMs = 5000);
  bool running() const;
  qint64 pid() const;
  const QString& name() const { return name_; }
  const QString& program() const { return program_; }
  int niceIncrement() const { return niceIncrement_; }
  /// Why it is not running when it should be ("crashed (signal 11)", "exited with code 3",
  /// "could not start: …"); nullopt while it runs or after a requested stop.
  const std::optional<QString>& problem() const { return problem_; }
  /// How many times it ended unexpectedly.
  int unexpectedExits() const { return unexpectedExits_; }

 signals:
  /// It ended without stop() being called (problem() says how).
  void failed(const QString& name, const QString& problem);
  void started(const QString& name);

 private:
  void onFinished(int exitCode, QProcess::ExitStatus status);
  void onError(QProcess::ProcessError error);

  QString name_, program_;
  QStringList arguments_;
  int niceIncrement_ = 0;
  QProcess* process_ = nullptr;
  bool stopping_ = false;
  std::optional<QString> problem_;
  int unexpectedExits_ = 0;
};

}  // namespace pats::operator_app
