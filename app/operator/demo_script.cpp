#include "demo_script.hpp"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMouseEvent>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "supervised_child.hpp"
#include "operator_app.hpp"
#include "pats/ui/control_panel.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/scene_view.hpp"
#ifdef PATS_UI_HAS_CLOUD
#include "pats/ui/cloud_view.hpp"
#endif

namespace pats::operator_app {

using session::WorkflowState;

namespace {
constexpr int kTickMs = 50;
constexpr std::size_t kMinVisiblePixels = 400;
constexpr double kPlaceToleranceM = 0.06;
constexpr int kMaxRefinements = 8;
constexpr int kMaxPicks = 3;  ///< executions tried before the demo gives up
}  // namespace

DemoScript::DemoScript(OperatorApp& app, DemoOptions options, QObject* parent)
    : QObject(parent), app_(app), options_(std::move(options)) {
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &DemoScript::tick);
}

void DemoScript::start() {
  QDir().mkpath(options_.outDir);
  totalClock_.start();
  go(Step::kWaitReady, "waiting for the camera, the executor and the scene truth");
  timer_.start();
}

void DemoScript::go(Step next, const QString& line) {
  step_ = next;
  stepClock_.start();
  std::printf("demo [%6.1f s] %s\n", static_cast<double>(totalClock_.elapsed()) / 1000.0,
              qPrintable(line));
  std::fflush(stdout);
}

bool DemoScript::timedOut(double seconds) const {
  return static_cast<double>(stepClock_.elapsed()) > seconds * 1000.0;
}

void DemoScript::fail(const QString& why) {
  timer_.stop();
  failure_ = why;
  ok_ = false;
  step_ = Step::kFinished;
  screenshot("99_failure");
  std::printf("demo FAILED: %s\n", qPrintable(why));
  std::fflush(stdout);
  emit finished(false);
}

void DemoScript::succeed() {
  timer_.stop();
  ok_ = true;
  step_ = Step::kFinished;
  std::printf("demo [%6.1f s] SUCCESS: %s picked and placed\n",
              static_cast<double>(totalClock_.elapsed()) / 1000.0, pickedName_.c_str());
  std::fflush(stdout);
  emit finished(true);
}

void DemoScript::screenshot(const QString& name) {
  QWidget& w = app_.window();
  // The scene view builds a new selection's overlay on a background thread: let it arrive (up
  // to 1 s) so the screenshot shows the selection of the moment.
  if (ui::SceneView& scene = app_.window().sceneView(); !scene.selectionOverlayCurrent()) {
    inScreenshot_ = true;
    QEventLoop loop;
    QTimer poll;
    QElapsedTimer waited;
    waited.start();
    connect(&poll, &QTimer::timeout, &loop, [&] {
      if (scene.selectionOverlayCurrent() || waited.elapsed() > 1000) loop.quit();
    });
    poll.start(2);
    loop.exec();
    inScreenshot_ = false;
  }
#ifdef PATS_UI_HAS_CLOUD
  // The 3D view renders on its own thread: let its frame catch up with the state shown (up to
  // 1 s), so the screenshot shows one moment. tick() does nothing meanwhile.
  if (ui::CloudView* cloud = app_.window().cloudView(); cloud && !cloud->frameCurrent()) {
    inScreenshot_ = true;
    QEventLoop loop;
    QTimer timeout;
    timeout.setSingleShot(true);
    connect(&timeout, &QTimer::timeout, &loop, &QEventLoop::quit);
    connect(cloud, &ui::CloudView::frameRendered, &loop, [&loop, cloud] {
      if (cloud->frameCurrent()) loop.quit();
    });
    timeout.start(1000);
    loop.exec();
    inScreenshot_ = false;
  }
#endif
  const QString path = options_.outDir + "/" + name + ".png";
  const bool saved = w.grab().toImage().save(path);
  app_.stalls().skipCurrentGap();
  if (saved) {
    shots_.push_back(path);
    std::printf("demo screenshot %s\n", qPrintable(path));
  } else {
    std::printf("demo screenshot %s could not be written\n", qPrintable(path));
  }
  std::fflush(stdout);
}

void DemoScript::tapImage(cv::Point px) {
  ui::SceneView& view = app_.window().sceneView();
  const QPointF local = view.widgetPointOf(px);
  const QPointF global = view.mapToGlobal(local);
  QMouseEvent press(QEvent::MouseButtonPress, local, global, Qt::LeftButton, Qt::LeftButton,
                    Qt::NoModifier);
  QApplication::sendEvent(&view, &press);
  QMouseEvent release(QEvent::MouseButtonRelease, local, global, Qt::LeftButton, Qt::NoButton,
                      Qt::NoModifier);
  QApplication::sendEvent(&view, &release);
}

void DemoScript::clickAction(QAction* action) {
  if (QToolButton* b = app_.window().controlPanel().buttonFor(action)) {
    b->click();
  } else {
    action->trigger();
  }
}

std::optional<sim::SceneTruth> DemoScript::readTruth() {
  try {
    return readTruthIfWritten(options_.truthJson.toStdString());
  } catch (const std::exception& e) {
    fail(QString::fromStdString(e.what()));
    return std::nullopt;
  }
}

bool DemoScript::signalSimulator() {
  long long pid = 0;
  if (options_.simPid) {
    pid = *options_.simPid;
  } else if (SupervisedChild* sim = app_.child("pats-sim"); sim && sim->running()) {
    pid = sim->pid();
  } else {
    fail("the simulator is not running: no truth to check the outcome on");
    return false;
  }
  if (::kill(static_cast<pid_t>(pid), SIGUSR1) != 0) {
    fail(QString("cannot ask the simulator (pid %1) for its truth: %2")
             .arg(pid)
             .arg(std::strerror(errno)));
    return false;
  }
  return true;
}

std::optional<sim::SceneTruth> DemoScript::startupTruth() {
  if (!options_.simPid) return readTruth();  // the embedded child's first truth is fresh
  // A simulator started separately may have written its file long ago: ask for a new one, once
  // a first one shows it is running (its SIGUSR1 handler is installed before that write).
  if (!startupTruthAsked_) {
    const auto first = readTruth();
    if (!first || !signalSimulator()) return std::nullopt;
    truthSequenceAsked_ = first->sequence;
    startupTruthAsked_ = true;
    return std::nullopt;
  }
  auto now = readTruth();
  if (now && now->sequence > truthSequenceAsked_) return now;
  return std::nullopt;
}

bool DemoScript::nextObject() {
  while (candidate_ < candidates_.size()) {
    const sim::VisibleObject* o = candidates_[candidate_++];
    pickedName_ = o->name;
    pickPixel_ = imagePoint(o->interior);
    return true;
  }
  return false;
}

void DemoScript::tick() {
  if (inScreenshot_) return;
  auto& c = app_.controller();
  const WorkflowState s = c.state();
  switch (step_) {
    case Step::kWaitReady: {
      if (options_.simPid &&
          (*options_.simPid <= 0 || ::kill(static_cast<pid_t>(*options_.simPid), 0) != 0)) {
        fail(QString("no simulator process %1 to ask for the truth (--sim-pid)")
                 .arg(*options_.simPid));
        return;
      }
      if (!truth_) truth_ = startupTruth();
      if (step_ == Step::kFinished) return;  // a malformed truth file, a simulator gone
      const bool ready = truth_ && c.liveFrame() && c.previewCloud() && app_.link().executorAlive() &&
                         app_.link().requestsMatched();
      if (!ready) {
        if (timedOut(options_.readyTimeoutS) && !app_.link().executorAlive())
          fail(QString("the robot never answered: no status from pats-executor on DDS domain %1 "
                       "within %2 s (is it running on this domain and namespace?); camera %3, "
                       "truth %4")
                   .arg(app_.domainId())
                   .arg(options_.readyTimeoutS)
                   .arg(c.liveFrame() ? "yes" : "no")
                   .arg(truth_ ? "read" : "missing"));
        else if (timedOut(options_.readyTimeoutS))
          fail(QString("not ready after %1 s (camera %2, cloud %3, executor %4, truth %5)")
                   .arg(options_.readyTimeoutS)
                   .arg(c.liveFrame() ? "yes" : "no")
                   .arg(c.previewCloud() ? "yes" : "no")
                   .arg(!app_.link().executorAlive()     ? "silent"
                        : app_.link().requestsMatched() ? "alive"
                                                        : "alive, its request readers not matched yet")
                   .arg(truth_ ? "read" : "missing"));
        return;
      }
      for (const auto& o : truth_->objects)
        if (o.visible_pixels >= kMinVisiblePixels) candidates_.push_back(&o);
      std::stable_sort(candidates_.begin(), candidates_.end(), [](auto* a, auto* b) {
        if (a->upright != b->upright) return a->upright;
        return a->interior.distance_px > b->interior.distance_px;
      });
      if (candidates_.empty() || truth_->free_spots.empty()) {
        fail("the scene truth has no visible object or no free table spot");
        return;
      }
      screenshot("01_live");
      nextObject();
      app_.stalls().reset();  // the figure covers the pick-and-place, not the start-up
      measuring_ = true;
      app_.window().sceneView().resetPaintStats();
      go(Step::kSelect, QString("ready: %1 objects visible, %2 free spots")
                            .arg(candidates_.size())
                            .arg(truth_->free_spots.size()));
      return;
    }
    case Step::kSelect:
      tapImage(pickPixel_);
      go(Step::kWaitSelection, QString("tap %1 at pixel (%2, %3): segmenting the snapshot")
                                   .arg(QString::fromStdString(pickedName_))
                                   .arg(pickPixel_.x)
                                   .arg(pickPixel_.y));
      return;
    case Step::kWaitSelection: {
      if (s != WorkflowState::kSelecting) {
        if (timedOut(options_.stepTimeoutS)) fail("no selection after the tap");
        return;
      }
      // Refine like an operator: coarser when the selection is much smaller than the object,
      // finer when it spills far over it.
      const auto* sel = c.workflow().selection();
      const sim::VisibleObject* o = truth_->find(pickedName_);
      for (int i = 0; i < kMaxRefinements && o != nullptr; ++i) {
        const double ratio = sel->area() / static_cast<double>(o->visible_pixels);
        if (ratio > 2.0 && app_.window().actions().down->isEnabled()) {
          clickAction(app_.window().actions().down);
        } else if (ratio < 0.4 && app_.window().actions().up->isEnabled()) {
          clickAction(app_.window().actions().up);
        } else {
          break;
        }
      }
      const double ratio = o ? sel->area() / static_cast<double>(o->visible_pixels) : 0;
      screenshot("02_selection");
      go(Step::kGraspPoint, QString("selected %1 px (%2 × the object's visible pixels)")
                                .arg(sel->area())
                                .arg(ratio, 0, 'f', 2));
      return;
    }
    case Step::kGraspPoint: {
      clickAction(app_.window().actions().graspPoint);
      // A side grasp inside the cabinet: the object's face towards the camera, when the
      // selection holds it.
      const sim::VisibleObject* o = truth_->find(pickedName_);
      const cv::Point grasp = o != nullptr ? graspPixel(*o) : pickPixel_;
      const auto* sel = c.workflow().selection();
      tapImage(sel != nullptr && sel->contains(grasp.x, grasp.y) ? grasp : pickPixel_);
      go(Step::kWaitGraspProposal, "grasp point tapped: waiting for the robot's proposal");
      return;
    }
    case Step::kWaitGraspProposal:
      if (s == WorkflowState::kGraspProposalShown) {
        const auto& p = *c.workflow().proposal();
        screenshot("03_grasp_proposal");
        go(Step::kConfirmGrasp, QString("proposal: %1 grasp, opening %2 mm, planned in %3 s")
                                    .arg(session::toString(p.graspType))
                                    .arg(p.gripperWidth * 1000, 0, 'f', 0)
                                    .arg(p.planningTime, 0, 'f', 2));
      } else if (s == WorkflowState::kGraspRejected) {
        const QString reason = QString::fromStdString(c.workflow().reason());
        screenshot(QString("03_grasp_rejected_%1").arg(candidate_));
        c.back();  // → selecting
        c.back();  // → live
        if (!nextObject()) {
          fail("every object's grasp was rejected; last: " + reason);
          return;
        }
        go(Step::kSelect, "rejected (" + reason + "): trying " + QString::fromStdString(pickedName_));
      } else if (timedOut(options_.stepTimeoutS)) {
        fail("no grasp proposal");
      }
      return;
    case Step::kConfirmGrasp:
      clickAction(app_.window().actions().confirm);
      go(Step::kWaitHolding, "confirmed: the robot picks");
      return;
    case Step::kWaitHolding: {
      const auto& st = c.workflow().taskStatus();
      if (!shotExecuting_ && s == WorkflowState::kExecuting && st &&
          st->phase >= session::Phase::kApproaching) {
        shotExecuting_ = true;
        screenshot("04_executing");
      }
      if (s == WorkflowState::kHolding) {
        screenshot("05_holding");
        go(Step::kPlaceTap, "holding the object");
      } else if (s == WorkflowState::kFailed || s == WorkflowState::kStopped) {
        const QString why = QString(session::toString(s)) + ": " +
                            QString::fromStdString(c.workflow().reason());
        screenshot(QString("05_pick_failed_%1").arg(++failedPicks_));
        c.back();  // dismiss → live (or holding, if the robot says it holds something)
        if (failedPicks_ >= kMaxPicks || c.state() != WorkflowState::kLive || !nextObject()) {
          fail("the pick ended " + why);
          return;
        }
        shotExecuting_ = false;
        go(Step::kSelect, "the pick ended " + why + "; trying " + QString::fromStdString(pickedName_));
      } else if (timedOut(options_.motionTimeoutS)) {
        fail("the pick did not finish");
      }
      return;
    }
    case Step::kPlaceTap: {
      const sim::FreeSpot& spot = truth_->free_spots[spot_];
      tapImage(cv::Point(spot.u, spot.v));
      go(Step::kWaitPlaceProposal, QString("place target tapped at pixel (%1, %2)")
                                       .arg(spot.u)
                                       .arg(spot.v));
      return;
    }
    case Step::kWaitPlaceProposal:
      if (s == WorkflowState::kPlaceProposalShown) {
        screenshot("06_place_proposal");
        go(Step::kConfirmPlace, QString("place proposal, planned in %1 s")
                                    .arg(c.workflow().proposal()->planningTime, 0, 'f', 2));
      } else if (s == WorkflowState::kPlaceRejected) {
        const QString reason = QString::fromStdString(c.workflow().reason());
        if (++spot_ >= truth_->free_spots.size()) {
          fail("every place target was rejected; last: " + reason);
          return;
        }
        go(Step::kPlaceTap, "place rejected (" + reason + "): trying the next free spot");
      } else if (timedOut(options_.stepTimeoutS)) {
        fail("no place proposal");
      }
      return;
    case Step::kConfirmPlace:
      clickAction(app_.window().actions().confirm);
      go(Step::kWaitDone, "confirmed: the robot places");
      return;
    case Step::kWaitDone:
      if (!shotPlacing_ && s == WorkflowState::kPlacing && c.workflow().taskStatus() &&
          c.workflow().taskStatus()->phase >= session::Phase::kPlacing) {
        shotPlacing_ = true;
        screenshot("07_placing");
      }
      if (s == WorkflowState::kDone) {
        screenshot("08_done");
        truthSequenceAsked_ = truth_->sequence;
        if (!signalSimulator()) return;
        go(Step::kWaitTruth, "done: asking the simulator where the object is");
      } else if (s == WorkflowState::kFailed || s == WorkflowState::kStopped) {
        fail("the place ended " + QString(session::toString(s)) + ": " +
             QString::fromStdString(c.workflow().reason()));
      } else if (timedOut(options_.motionTimeoutS)) {
        fail("the place did not finish");
      }
      return;
    case Step::kWaitTruth: {
      auto now = readTruth();
      if (step_ == Step::kFinished) return;  // a malformed truth file
      if (!now || now->sequence <= truthSequenceAsked_) {
        if (timedOut(20)) fail("the simulator wrote no new truth");
        return;
      }
      const sim::VisibleObject* o = now->find(pickedName_);
      const sim::FreeSpot& spot = truth_->free_spots[spot_];
      if (o == nullptr) {
        fail("the picked object is not in the truth any more");
        return;
      }
      const double dx = o->position_base.x() - spot.point_base.x();
      const double dy = o->position_base.y() - spot.point_base.y();
      const double off = std::hypot(dx, dy);
      std::printf("demo truth: %s at (%.3f, %.3f, %.3f) m, %.3f m from the target; held: %s\n",
                  pickedName_.c_str(), o->position_base.x(), o->position_base.y(), o->position_base.z(),
                  off, now->held_object ? now->held_object->c_str() : "nothing");
      if (now->held_object) {
        fail("the gripper still holds " + QString::fromStdString(*now->held_object));
      } else if (off > kPlaceToleranceM) {
        fail(QString("the object is %1 m from the place target").arg(off, 0, 'f', 3));
      } else {
        succeed();
      }
      return;
    }
    case Step::kFinished:
      return;
  }
}

}  // namespace pats::operator_app
