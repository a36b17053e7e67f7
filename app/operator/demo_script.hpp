#pragma once
/// \file
/// \brief The scripted demo (`pats-operator --demo --out DIR`): one whole pick-and-place on the
/// embedded simulated robot — or, with `--robot --truth-json FILE --sim-pid PID`, on a pats-sim
/// and pats-executor started separately — performed through the operator window like a user
/// would — taps on
/// the scene view (synthesised mouse events), clicks on the panel's buttons — at the pixels an
/// operator who sees the scene would choose (pats-sim's ground truth: an object's interior
/// pixel, a free table spot). Progress on stdout, screenshots in DIR, the outcome checked on the
/// simulator's truth afterwards. Every truth the demo acts on is fresh: the simulator (the
/// embedded child, or the process DemoOptions::simPid) is sent SIGUSR1 and the demo waits for a
/// truth of a higher sequence — except the embedded simulator's first one, written at its first
/// camera frame. Runs on the GUI thread from a timer: never blocks it.

#include <QAction>
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <functional>
#include <optional>

#include <opencv2/core.hpp>

#include "truth_taps.hpp"

namespace pats::operator_app {

class OperatorApp;

struct DemoOptions {
  QString outDir;     ///< screenshots go here (created)
  QString truthJson;  ///< the file pats-sim writes (--truth-json)
  /// A simulator started separately: its process id, signalled (SIGUSR1) before each truth
  /// read. Unset: the app's embedded pats-sim child.
  std::optional<long long> simPid;
  double readyTimeoutS = 120;   ///< camera, executor and truth
  double stepTimeoutS = 90;     ///< each proposal / segmentation
  double motionTimeoutS = 240;  ///< each execution (grasp, place)
};

class DemoScript : public QObject {
  Q_OBJECT

 public:
  DemoScript(OperatorApp& app, DemoOptions options, QObject* parent = nullptr);
  void start();
  bool succeeded() const { return ok_; }
  /// True from the first tap on (what the figures cover; not the start-up).
  bool measuring() const { return measuring_; }
  const QString& failure() const { return failure_; }
  const std::vector<QString>& screenshots() const { return shots_; }

 signals:
  void finished(bool ok);

 private:
  enum class Step {
    kWaitReady, kSelect, kWaitSelection, kGraspPoint, kWaitGraspProposal, kConfirmGrasp,
    kWaitHolding, kPlaceTap, kWaitPlaceProposal, kConfirmPlace, kWaitDone, kWaitTruth, kFinished
  };
  void tick();
  void go(Step next, const QString& line);
  void fail(const QString& why);
  void succeed();
  bool timedOut(double seconds) const;
  void tapImage(cv::Point px);
  void clickAction(QAction* action);
  void screenshot(const QString& name);
  bool nextObject();
  /// The truth file (nullopt while not written yet); a malformed one fails the demo.
  std::optional<sim::SceneTruth> readTruth();
  /// Sends SIGUSR1 to the simulator; fails the demo (false) when it cannot.
  bool signalSimulator();
  /// The truth to start from (nullopt while it is not there yet; see the file comment).
  std::optional<sim::SceneTruth> startupTruth();

  OperatorApp& app_;
  DemoOptions options_;
  QTimer timer_;
  QElapsedTimer stepClock_, totalClock_;
  Step step_ = Step::kWaitReady;
  std::optional<sim::SceneTruth> truth_;
  std::vector<const sim::VisibleObject*> candidates_;
  std::size_t candidate_ = 0;
  std::size_t spot_ = 0;
  std::string pickedName_;
  cv::Point pickPixel_;
  std::uint64_t truthSequenceAsked_ = 0;
  bool startupTruthAsked_ = false;
  bool shotExecuting_ = false, shotPlacing_ = false;
  int failedPicks_ = 0;
  bool ok_ = false;
  bool measuring_ = false;
  bool inScreenshot_ = false;  ///< screenshot() waits for the 3D frame; tick() must not run
  QString failure_;
  std::vector<QString> shots_;
};

}  // namespace pats::operator_app
