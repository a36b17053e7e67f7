#pragma once
/// \file
/// \brief The operator station's window: status strip on top; the scene view; the 3D cloud view
/// (when pats::ui_cloud is built) above the tree browser; the control panel with STOP; the phase
/// strip at the bottom; the help overlay over everything. A view over an OperatorController it
/// does not own. GUI thread only.

#include <QWidget>
#include <cstdint>
#include <optional>

namespace pats::ui {

class CloudView;
class ControlPanel;
class HelpOverlay;
class OperatorActions;
class OperatorController;
class PhaseStrip;
class SceneView;
class StatusStrip;
class TreeBrowser;

class MainWindow : public QWidget {
  Q_OBJECT

 public:
  /// The window size the layout is designed for (and the screenshot tests pin).
  static constexpr int kDefaultWidth = 1280;
  static constexpr int kDefaultHeight = 800;

  /// `controller` is borrowed and must outlive the window. `with3d` false leaves the 3D cloud
  /// view out even when it is built (machines where its render thread costs too much CPU).
  explicit MainWindow(OperatorController& controller, QWidget* parent = nullptr,
                      bool with3d = true);
  ~MainWindow() override;

  SceneView& sceneView() const { return *scene_; }
  TreeBrowser& treeBrowser() const { return *tree_; }
  ControlPanel& controlPanel() const { return *panel_; }
  PhaseStrip& phaseStrip() const { return *phases_; }
  StatusStrip& statusStrip() const { return *status_; }
  OperatorActions& actions() const { return *actions_; }
  HelpOverlay& helpOverlay() const { return *help_; }
  /// The 3D view; nullptr when pats::ui_cloud is not part of the build.
  CloudView* cloudView() const { return cloud_; }

 private:
  void updateCloudView();

  OperatorController& controller_;
  OperatorActions* actions_ = nullptr;
  SceneView* scene_ = nullptr;
  TreeBrowser* tree_ = nullptr;
  ControlPanel* panel_ = nullptr;
  PhaseStrip* phases_ = nullptr;
  StatusStrip* status_ = nullptr;
  HelpOverlay* help_ = nullptr;
  CloudView* cloud_ = nullptr;
  // What the cloud view was last given: it re-renders (on the GUI thread) on every setter, so
  // only real changes are passed on.
  struct CloudInputs {
    const void* snapshot = nullptr;
    std::uint64_t selectionRevision = 0;
    bool highlight = false;
    std::uint64_t proposalId = 0;
    bool proposalShown = false;
    bool placeShown = false;
    bool operator==(const CloudInputs&) const = default;
  };
  std::optional<CloudInputs> cloudInputs_;
};

}  // namespace pats::ui
