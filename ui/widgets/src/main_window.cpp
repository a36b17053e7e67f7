#include "pats/ui/main_window.hpp"

#include <QAction>
#include <QHBoxLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>

#include "pats/ui/control_panel.hpp"
#include "pats/ui/help_overlay.hpp"
#include "pats/ui/operator_actions.hpp"
#include "pats/ui/operator_controller.hpp"
#include "pats/ui/phase_strip.hpp"
#include "pats/ui/scene_view.hpp"
#include "pats/ui/status_strip.hpp"
#include "pats/ui/theme.hpp"
#include "pats/ui/tree_browser.hpp"
#ifdef PATS_UI_HAS_CLOUD
#include "pats/ui/cloud_view.hpp"
#endif

namespace pats::ui {

namespace {
constexpr int kSideColumnWidth = 300;
constexpr int kPanelWidth = 340;
constexpr int kCloudHeight = 250;
constexpr double kZoomStep = 1.25;

QLabel* columnTitle(const QString& text) {
  auto* l = new QLabel(text);
  l->setObjectName("sectionTitle");
  return l;
}
}  // namespace

MainWindow::MainWindow(OperatorController& controller, QWidget* parent, bool with3d)
    : QWidget(parent), controller_(controller) {
  setObjectName("mainWindow");
  setWindowTitle(tr("pats operator"));
  setWindowIcon(applicationIcon());
  resize(kDefaultWidth, kDefaultHeight);

  actions_ = new OperatorActions(controller_, *this);
  scene_ = new SceneView(controller_);
  tree_ = new TreeBrowser(controller_);
  panel_ = new ControlPanel(controller_, *actions_);
  phases_ = new PhaseStrip(controller_);
  status_ = new StatusStrip(controller_);
  panel_->setFixedWidth(kPanelWidth);

  auto* side = new QFrame;
  side->setObjectName("panel");
  side->setFixedWidth(kSideColumnWidth);
  auto* sideLayout = new QVBoxLayout(side);
  sideLayout->setContentsMargins(10, 10, 10, 10);
  sideLayout->setSpacing(8);
#ifdef PATS_UI_HAS_CLOUD
  if (with3d) {
  sideLayout->addWidget(columnTitle(tr("3D VIEW")));
  cloud_ = new CloudView;
  cloud_->setAccessibleName(tr("3D view"));
  cloud_->setAccessibleDescription(
      tr("The cloud preview with the selection, the proposed gripper and the place target"));
  cloud_->setFixedHeight(kCloudHeight);
  // The side panel is small: frame the selection, ghost gripper and place target while there
  // are any (the whole cloud otherwise); "Reset the 3D view" goes back to that framing after
  // the operator has orbited.
  cloud_->setAutoFrame(true);
  sideLayout->addWidget(cloud_);
  connect(&controller_, &OperatorController::cloudChanged, this,
          [this] { cloud_->setCloud(controller_.previewCloud()); });
  connect(&controller_, &OperatorController::changed, this, &MainWindow::updateCloudView);
  connect(actions_->resetCloudView, &QAction::triggered, this, [this] { cloud_->resetView(); });
  } else {
    actions_->resetCloudView->setEnabled(false);
  }
#else
  (void)with3d;
  actions_->resetCloudView->setEnabled(false);
#endif
  sideLayout->addWidget(columnTitle(tr("SCALES · FINEST TO WHOLE IMAGE")));
  sideLayout->addWidget(tree_, 1);

  auto* middle = new QHBoxLayout;
  middle->setSpacing(8);
  middle->addWidget(scene_, 1);
  middle->addWidget(side);
  middle->addWidget(panel_);

  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(8, 8, 8, 8);
  outer->setSpacing(8);
  outer->addWidget(status_);
  outer->addLayout(middle, 1);
  outer->addWidget(phases_);

  help_ = new HelpOverlay(*actions_, *this);
  connect(actions_->help, &QAction::triggered, help_, &HelpOverlay::toggle);
  connect(actions_->fitView, &QAction::triggered, scene_, &SceneView::fitToView);
  // With the image focused, zoom about the keyboard cursor (the keyboard's way to pan).
  const auto zoomAnchor = [this] {
    return scene_->hasFocus() ? scene_->widgetPointOf(scene_->cursorPixel())
                              : QPointF(scene_->rect().center());
  };
  connect(actions_->zoomIn, &QAction::triggered, this,
          [this, zoomAnchor] { scene_->zoomBy(kZoomStep, zoomAnchor()); });
  connect(actions_->zoomOut, &QAction::triggered, this,
          [this, zoomAnchor] { scene_->zoomBy(1.0 / kZoomStep, zoomAnchor()); });
  connect(actions_->tapCursor, &QAction::triggered, scene_, &SceneView::tapAtCursor);

  // Tab goes through the window as it reads: the image, the scales, the 3D view, then the
  // panel from STOP down; the image has the focus first (arrows + Enter select at once).
  std::vector<QWidget*> chain{scene_, tree_->rows()};
  if (cloud_ != nullptr) chain.push_back(cloud_);
  for (QToolButton* b : panel_->buttons()) chain.push_back(b);
  for (std::size_t i = 1; i < chain.size(); ++i) setTabOrder(chain[i - 1], chain[i]);
  scene_->setFocus();
}

MainWindow::~MainWindow() = default;

void MainWindow::updateCloudView() {
#ifdef PATS_UI_HAS_CLOUD
  if (cloud_ == nullptr) return;
  const auto& wf = controller_.workflow();
  const session::Selection* selection = wf.selection();
  const auto s = wf.state();
  CloudInputs in;
  in.highlight = controller_.showsSnapshot() && selection != nullptr;
  if (in.highlight) {
    in.snapshot = selection->sharedSnapshot().get();
    in.selectionRevision = selection->revision();
  }
  in.proposalShown = (s == session::WorkflowState::kGraspProposalShown ||
                      s == session::WorkflowState::kPlaceProposalShown) &&
                     wf.proposal().has_value();
  in.proposalId = in.proposalShown ? wf.proposal()->requestId : 0;
  in.placeShown = s == session::WorkflowState::kPlaceProposalShown && wf.proposal() &&
                  wf.proposal()->feasible;
  const CloudInputs before = cloudInputs_.value_or(CloudInputs{});
  const bool first = !cloudInputs_;
  cloudInputs_ = in;
  if (first || in.highlight != before.highlight || in.snapshot != before.snapshot ||
      in.selectionRevision != before.selectionRevision)
    cloud_->setHighlight(in.highlight ? selection->mask() : cv::Mat1b());
  if (first || in.proposalShown != before.proposalShown || in.proposalId != before.proposalId)
    cloud_->showProposal(in.proposalShown ? wf.proposal() : std::nullopt);
  if (first || in.placeShown != before.placeShown || in.proposalId != before.proposalId) {
    if (in.placeShown)
      cloud_->setPlaceTarget(wf.proposal()->pose.position);
    else
      cloud_->setPlaceTarget(std::nullopt);
  }
#endif
}

}  // namespace pats::ui
