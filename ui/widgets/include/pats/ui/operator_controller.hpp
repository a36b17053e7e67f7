#pragma once
/// \file
/// \brief The operator station's logic on the GUI thread: owns the session::Workflow, turns taps
/// on the image into workflow actions according to the chosen tool, segments a new snapshot on a
/// worker thread, and keeps what the views draw (live frame, preview cloud, link health, timing).
///
/// Threading: lives on the GUI thread; every public member must be called there. Two timers of
/// the GUI thread's event loop keep the fail-safe command path (docs/interfaces.md §3.3, §4.5):
/// the heartbeat timer calls Workflow::beat() (RobotLink::heartbeat) at
/// ControllerOptions::heartbeatHz, so a blocked GUI thread stops beating and the executor's
/// deadman fires; the tick (ControllerOptions::tickPeriod, 100 ms) re-sends an unacknowledged
/// STOP. Neither runs on a worker or DDS thread. The RobotLink's
/// wakeup (any thread) is turned into a queued Workflow::update() on the GUI thread. Segmentation
/// runs on two private one-thread pools (speculative, and on-tap); each job gets its own copy of
/// the frame header (the pixels are shared read-only, see LiveFrame) and hands its result back
/// with a queued invocation; all bookkeeping (which frame is in flight, which tree is ready) is
/// touched on the GUI thread only.
///
/// Speculative segmentation (ControllerOptions::speculate): while a tap would start a selection
/// (state kLive, or done / failed / stopped, which a tap dismisses into kLive) the newest live
/// frame is segmented in the background, one job at a time, coalesced: a frame arriving while a
/// job runs is not queued, the newest frame is taken when the job ends. The tree of the most
/// recently segmented frame is kept. On a tap the frozen snapshot is always the live frame on
/// screen at the tap (never an older one): if that frame shows the same scene as the kept tree's
/// frame (sameScene: equal up to sensor noise, see SceneTolerance), the selection starts at once
/// on the tapped frame's pixels and stamp with the kept tree; if it shows the same scene as the
/// frame in flight, the tap waits for that job; otherwise the frame is segmented on the on-tap
/// pool as without speculation. A live frame showing the same scene as the kept tree's is not
/// segmented again. No speculation in any other state, so the CPU is left to the robot side
/// during execution.

#include <QObject>
#include <QThreadPool>
#include <QTimer>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "pats/session/clock.hpp"
#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"
#include "pats/session/workflow.hpp"
#include "pats/ui/queued_wakeup.hpp"
#include "pats/ui/station_status.hpp"
#include "pats/ui/view_model.hpp"
#include "pats/vision/segmenter.hpp"

namespace pats::ui {

/// What a tap on the image does while a snapshot is frozen.
enum class Tool {
  kSelect,      ///< start the selection over at the tap
  kAdd,         ///< add the segment at the tap
  kSubtract,    ///< subtract the segment at the tap
  kGraspPoint,  ///< the tap is the grasp point: a grasp request is sent at once
};
const char* toString(Tool tool);

/// How two camera frames of equal size are compared: per pixel, the largest of the three
/// channels' absolute differences (0 … 255), on every `stride`-th row and column.
struct SceneDifference {
  double meanAbsDiff = 0;      ///< mean of the per-pixel differences
  double changedFraction = 0;  ///< fraction of pixels whose difference exceeds changeLevel
};
/// When two frames count as "the same scene" for reusing a segmentation tree: no global change
/// (mean difference small: lighting, exposure, a camera that moved) and no local one (hardly any
/// pixel changed by more than sensor noise can: an object moved, the arm entered the view). The
/// defaults pass two frames with independent Gaussian sensor noise up to σ ≈ 7 grey levels per
/// channel (mean difference ≈ 1.9 σ; a 4.8 σ excursion past changeLevel is rare), and refuse a
/// brightness step of 15 levels or an object of 100 px that moved by half its width (≈ 100
/// changed pixels, 0.03 % of a 640×480 image).
struct SceneTolerance {
  double maxMeanAbsDiff = 14;
  int changeLevel = 48;
  double maxChangedFraction = 0.0002;
  int stride = 2;
};
/// Compares two 8-bit 3-channel images of the same size (CV_8UC3): a pixel has changed when its
/// difference exceeds `changeLevel`. Stops early once more than `stopAbove` of the pixels have
/// changed (the figures are then those of the rows compared so far).
/// \throws std::invalid_argument for other types or different sizes.
SceneDifference compareScenes(const cv::Mat& a, const cv::Mat& b, int changeLevel,
                              int stride = 2, double stopAbove = 1.0);
/// True for the same buffer, or same size and type within `tolerance`.
bool sameScene(const cv::Mat& a, const cv::Mat& b, const SceneTolerance& tolerance);

struct ControllerOptions {
  session::WorkflowOptions workflow;
  vision::SegmenterOptions segmenter;
  /// Period of expiry checks, of the STOP repeats while a STOP is unacknowledged, and of the
  /// elapsed-time refresh while the robot moves.
  std::chrono::milliseconds tickPeriod{100};
  /// Deadman heartbeats per second (OperatorController::kMinHeartbeatHz … kMaxHeartbeatHz).
  double heartbeatHz = 20;
  /// Segment live frames in the background while a tap would start a selection (see above).
  bool speculate = true;
  /// When a speculated tree serves another frame (see sameScene).
  SceneTolerance sameScene;
};

/// One measured tap: from the input event to the end of the first paint showing its result.
struct TapLatency {
  bool segmented = false;  ///< the tap froze a new snapshot (includes its segmentation)
  double milliseconds = 0;
};

class OperatorController : public QObject {
  Q_OBJECT

 public:
  using Clock = std::chrono::steady_clock;

  /// The controller's segmentation threads (on-tap and speculative) run this much nicer than the
  /// GUI thread that made the controller: only the GUI thread keeps the station's priority.
  static constexpr int kWorkerThreadNice = 5;
  /// The heartbeat rates accepted (Hz): at least 10, so a station lease of 250 ms spans two
  /// beats and more (docs/interfaces.md §3.3).
  static constexpr double kMinHeartbeatHz = 10;
  static constexpr double kMaxHeartbeatHz = 200;
  /// The heartbeat timer's period for `hz`. \throws std::invalid_argument outside the range.
  static std::chrono::milliseconds heartbeatPeriod(double hz);

  /// `link` and `clock` are borrowed and must outlive the controller.
  /// \throws std::invalid_argument for a heartbeat rate outside the range.
  OperatorController(session::RobotLink& link, const session::Clock& clock,
                     ControllerOptions options = {}, QObject* parent = nullptr);
  /// Waits for a running segmentation to finish (its result is dropped).
  ~OperatorController() override;

  // --- inputs from the transport (GUI thread) ---

  void setLiveFrame(LiveFrame frame);
  void setPreviewCloud(std::shared_ptr<const session::PreviewCloud> cloud);
  void setLinkHealth(LinkHealth health);

  // --- operator actions; a refused action changes nothing and its reason is posted ---

  /// A tap on the image at pixel `px` (u = column, v = row of the image shown): live → freeze and
  /// select (segmentation on the worker); selecting → the tool's edit; holding → place target;
  /// done / failed / stopped → dismiss, then as from the state reached.
  session::ActionResult tap(cv::Point px);
  /// Starts a selection on an already segmented snapshot (offline inputs, tests); kLive only.
  session::ActionResult selectOn(std::shared_ptr<const session::Snapshot> snapshot, cv::Point px);
  void setTool(Tool tool);
  Tool tool() const { return tool_; }
  session::ActionResult up();
  session::ActionResult down();
  session::ActionResult removeActive();
  session::ActionResult undo();
  session::ActionResult redo();
  session::ActionResult resetSelection();
  session::ActionResult jumpToScale(vision::NodeId node);
  session::ActionResult confirm();
  session::ActionResult back();
  session::ActionResult stop();
  /// Release the robot's latch (Workflow::resume): never implied by another action.
  session::ActionResult resume();
  session::ActionResult republish();
  /// Switches to the grasp-point tool: the next tap on the selection is the new grasp point.
  session::ActionResult chooseAnotherGraspPoint();

  // --- what the views show ---

  const session::Workflow& workflow() const { return workflow_; }
  session::WorkflowState state() const { return workflow_.state(); }
  /// True while the frozen snapshot (not the live frame) is shown: selecting … grasp rejected.
  bool showsSnapshot() const;
  /// A snapshot is being segmented after a live tap.
  bool segmenting() const { return segmenting_; }
  /// A speculative segmentation of a live frame is running.
  bool speculating() const { return specInFlight_.has_value(); }
  /// The kept tree serves the live frame shown now (same scene, see sameScene): a tap selects
  /// without segmenting.
  bool liveFrameSegmented() const;
  /// Segmentations started so far (speculative and on-tap), for tests and figures.
  std::uint64_t segmentationsStarted() const { return segmentationsStarted_; }
  std::optional<cv::Point> pendingTap() const;
  const std::optional<LiveFrame>& liveFrame() const { return live_; }
  /// Age of the shown image on the robot clock (now − stamp), seconds: the live frame's, or the
  /// frozen snapshot's; nullopt without an image. Meaningful when the clocks agree (the
  /// embedded simulator, or a robot synchronised by NTP/PTP).
  std::optional<double> shownImageAgeSeconds() const;
  /// The image the scene view shows (the snapshot's while one is frozen, else the live frame);
  /// empty Mat before the first frame.
  cv::Mat shownImage() const;
  const std::shared_ptr<const session::PreviewCloud>& previewCloud() const { return cloud_; }
  const LinkHealth& linkHealth() const { return health_; }
  /// What the station is doing and how far its view can be trusted, from the workflow, the
  /// link health and the live frame's age: the one source of the state chip, the stale / lost
  /// cues and whether Confirm is offered.
  StationStatus stationStatus() const;
  /// Elapsed times below are measured on the session clock given to the constructor.
  /// Seconds since the current execution (grasp or place) was confirmed; nullopt when idle.
  std::optional<double> executionElapsed() const;
  /// Seconds since the executor entered its current phase; nullopt when idle.
  std::optional<double> phaseElapsed() const;
  /// Seconds since the current grasp / place request was sent, while its proposal is awaited.
  std::optional<double> awaitingSeconds() const;
  /// Last action's outcome text, and whether it was a refusal or a warning.
  const QString& lastMessage() const { return lastMessage_; }
  bool lastMessageIsWarning() const { return lastWarning_; }
  /// Bumps on every change the views must redraw (state, selection, proposal, tool, frame).
  std::uint64_t revision() const { return revision_; }

  // --- instrumentation ---

  /// Called by the scene view at the end of each paint with the revision it drew.
  void notePainted(std::uint64_t revision);
  const std::vector<TapLatency>& tapLatencies() const { return tapLatencies_; }

 signals:
  /// The workflow, the selection, the tool or the proposal changed.
  void changed();
  void liveFrameChanged();
  void cloudChanged();
  void healthChanged();
  /// An action's outcome or a workflow warning.
  void messagePosted(const QString& text, bool warning);

 private:
  session::ActionResult report(session::ActionResult result);
  session::ActionResult refuse(const QString& why);
  session::ActionResult editSelection(session::EditResult (session::Selection::*edit)());
  session::ActionResult applyEdit(const session::EditResult& result);
  session::ActionResult startLiveSelection(cv::Point px);
  void onSegmented(std::shared_ptr<const session::Snapshot> snapshot, cv::Point px,
                   Clock::time_point tapTime, QString error);
  void speculate();
  void onSpeculated(std::uint64_t seq, std::shared_ptr<const session::Snapshot> snapshot,
                    QString error);
  bool speculationAllowed() const;
  void pump();
  void onTick();
  void onHeartbeat();
  void onStateChange(session::WorkflowState from, session::WorkflowState to);
  void trackPhase();
  void bump();
  void awaitPaint(Clock::time_point tapTime, bool segmented);

  void syncSelectionMode();

  session::RobotLink& link_;
  const session::Clock& clock_;
  ControllerOptions options_;
  session::Workflow workflow_;
  QueuedWakeup wakeup_;
  int workerNice_ = 0;    ///< nice value of the segmentation threads
  QThreadPool pool_;      ///< on-tap segmentation
  QThreadPool specPool_;  ///< speculative segmentation
  QTimer tick_;
  QTimer heartbeat_;
  Tool tool_ = Tool::kSelect;
  bool segmenting_ = false;
  std::optional<cv::Point> pendingTap_;
  std::optional<LiveFrame> live_;
  std::uint64_t liveSeq_ = 0;  ///< bumps with every accepted live frame
  struct SpecFrame {
    std::uint64_t seq = 0;
    LiveFrame frame;
  };
  std::optional<SpecFrame> specInFlight_;               ///< frame being segmented speculatively
  std::optional<SpecFrame> specReadyFrame_;             ///< frame of specReady_
  std::shared_ptr<const session::Snapshot> specReady_;  ///< tree of the last segmented frame
  struct WaitingTap {
    std::uint64_t seq = 0;  ///< the in-flight job the tap waits for
    LiveFrame frame;        ///< the frame tapped (what is frozen)
    cv::Point px;
    Clock::time_point tapTime;
  };
  std::optional<WaitingTap> waitingTap_;
  std::uint64_t segmentationsStarted_ = 0;
  std::shared_ptr<const session::PreviewCloud> cloud_;
  LinkHealth health_;
  /// On the session clock (so elapsed times follow the injected clock, as the workflow does).
  std::optional<session::TimeNs> executionStart_, phaseStart_, awaitStart_;
  std::optional<session::Phase> lastPhase_;
  QString lastMessage_;
  bool lastWarning_ = false;
  std::uint64_t revision_ = 1;
  struct AwaitedPaint {
    std::uint64_t revision = 0;
    Clock::time_point tapTime;
    bool segmented = false;
  };
  std::optional<AwaitedPaint> awaited_;
  std::vector<TapLatency> tapLatencies_;
};

}  // namespace pats::ui
