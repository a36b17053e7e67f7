#pragma once
/// \file
/// \brief pats-operator's wiring: the DDS side (DdsRobotLink + OperatorFeeds on one
/// participant), the embedded default's child processes (pats-sim and pats-executor on a
/// private loopback domain), the OperatorController and the MainWindow, the periodic link
/// health, and a GUI event-loop stall monitor. GUI thread only; nothing here blocks on DDS
/// (feeds are read on a queued wakeup, the link is polled by the controller).

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <memory>
#include <optional>
#include <vector>

#include "pats/comms/dds_robot_link.hpp"
#include "pats/comms/operator_feeds.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/session/clock.hpp"
#include "pats/ui/main_window.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/queued_wakeup.hpp"
#include "stall_monitor.hpp"

namespace pats::operator_app {

class SupervisedChild;

struct AppOptions {
  /// false: the embedded default (start pats-sim and pats-executor); true: join a robot.
  bool joinRobot = false;
  /// Domain id: embedded default picks a private one when unset; joining uses ROS_DOMAIN_ID / 0.
  std::optional<int> domain;
  std::string robotNamespace = "/pats";
  /// Embedded: pats-sim scene, seed, speed; extra arguments; where the programs are.
  std::string scene = "cabinet1";
  std::uint64_t seed = 0;
  double simSpeed = 1.0;
  QString binDir;  ///< folder of pats-sim and pats-executor (default: next to pats-operator)
  /// Embedded: pats-sim writes its ground truth here (--truth-json) when non-empty.
  QString truthJson;
  bool verboseChildren = false;
  /// Embedded: the children run this much nicer than us (0..19; 0: same priority), so that on
  /// a shared machine the GUI thread gets a core before the simulator and the planner.
  int childNice = 10;
  /// false: no 3D cloud view (slow software GL).
  bool with3d = true;
  /// Deadman heartbeats per second, sent from the GUI thread (ui::OperatorController).
  double heartbeatHz = 20;
};

class OperatorApp : public QObject {
  Q_OBJECT

 public:
  /// Sets the DDS configuration (embedded: loopback only), creates the participant, link and
  /// feeds, and (embedded) starts the children. \throws std::exception when DDS cannot start
  /// or a child program is missing.
  explicit OperatorApp(AppOptions options, QObject* parent = nullptr);
  /// Stops the children cleanly.
  ~OperatorApp() override;

  int domainId() const { return domain_; }
  ui::OperatorController& controller() { return *controller_; }
  ui::MainWindow& window() { return *window_; }
  comms::DdsRobotLink& link() { return *link_; }
  comms::OperatorFeeds& feeds() { return *feeds_; }
  StallMonitor& stalls() { return stalls_; }
  /// The embedded children (empty when joining a robot).
  const std::vector<SupervisedChild*>& children() const { return children_; }
  SupervisedChild* child(const QString& name) const;
  /// Stops the children (idempotent).
  void stopChildren();

 private:
  void pullFeeds();
  void refreshHealth();
  void restartChild(const QString& name);

  AppOptions options_;
  int domain_ = 0;
  std::unique_ptr<comms::Participant> participant_;
  std::unique_ptr<comms::TopicCatalog> topics_;
  std::unique_ptr<comms::DdsRobotLink> link_;
  std::unique_ptr<comms::OperatorFeeds> feeds_;
  session::SystemClock clock_;
  std::unique_ptr<ui::OperatorController> controller_;
  std::unique_ptr<ui::MainWindow> window_;
  std::unique_ptr<ui::QueuedWakeup> feedWakeup_;
  std::vector<SupervisedChild*> children_;
  QTimer healthTimer_;
  StallMonitor stalls_;
  session::TimeNs lastColorStamp_ = -1;
  const void* lastCloud_ = nullptr;
  QElapsedTimer cloudClock_;
  QTimer cloudRetry_;
  bool everAlive_ = false;
};

}  // namespace pats::operator_app
