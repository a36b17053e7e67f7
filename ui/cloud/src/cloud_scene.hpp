#pragma once
/// \file
/// \brief The VTK side of CloudView (private to pats::ui_cloud): render window, renderer and the actors of the cloud (selection recoloured), ghost gripper, place marker, grid and axes.
/// Used on CloudView's render thread only (cloud_renderer.hpp), which also renders the window.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <vtkActor.h>
#include <vtkAssembly.h>
#include <vtkAxesActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include "pats/session/preview_cloud.hpp"
#include "pats/session/robot_link.hpp"

namespace pats::ui::detail {

using Vec3 = std::array<double, 3>;

class CloudScene {
 public:
  CloudScene();
  ~CloudScene();
  CloudScene(const CloudScene&) = delete;
  CloudScene& operator=(const CloudScene&) = delete;

  vtkGenericOpenGLRenderWindow* window() const { return window_; }

  /// False (and nothing shown) for an inconsistent cloud.
  bool setCloud(std::shared_ptr<const session::PreviewCloud> cloud);
  bool hasCloud() const { return cloud_ != nullptr; }
  void setHighlight(const cv::Mat1b& mask);
  void showProposal(const std::optional<session::Proposal>& proposal);
  void setPlaceTarget(std::optional<Vec3> point);
  void setViewpoint(std::optional<Vec3> eye) { viewpoint_ = eye; }
  /// See CloudView::setAutoFrame.
  void setAutoFrame(bool on);
  bool autoFrame() const { return autoFrame_; }
  void resetView();
  /// True until the camera is moved after the last resetView (a resize then re-frames).
  bool defaultView() const { return defaultView_; }
  /// Camera moves for touch (and tests): orbit about the focal point (a drag across the view's
  /// height turns 180°), dolly by `factor` (> 1 moves closer), pan so the content follows a drag
  /// of (dx, dy) pixels (y up). `viewHeight` in the same pixels.
  void orbit(double dxPixels, double dyPixels, int viewHeight);
  void dolly(double factor);
  void pan(double dxPixels, double dyPixels, int viewHeight);

  /// Before each render: point sizes so that neighbouring preview points about touch on screen
  /// at the current camera (a zoomed-in view of the sparse preview stays solid), within
  /// kMin/kMaxPointSize; the selection's points a few pixels larger still. Returns the cloud's.
  float adaptPointSize();
  float pointSize() const { return pointSize_; }

  std::size_t visiblePoints() const { return visibleIndex_.size(); }
  std::size_t highlightedPoints() const { return highlighted_; }
  Vec3 cameraPosition() const;
  Vec3 cameraFocalPoint() const;

 private:
  void rebuildPoints();
  void rebuildHighlight();
  void rebuildSelected();
  void rebuildGrid();
  void updateGhost(const std::optional<session::Proposal>& proposal);
  void updatePlaceMarker(std::optional<Vec3> point);
  void reframeIfAuto();

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkActor> points_;
  /// The selected points again, drawn larger on top (small objects stay visible).
  vtkSmartPointer<vtkActor> selected_;
  /// Colours of the drawn points (the clouds, selected ones in amber).
  vtkSmartPointer<vtkUnsignedCharArray> colours_;
  vtkSmartPointer<vtkActor> grid_;
  vtkSmartPointer<vtkAxesActor> axes_;
  vtkSmartPointer<vtkAssembly> ghost_;
  /// The ghost once more, faint, in a renderer layered over the scene without depth test: the
  /// gripper stays visible where the cloud hides it (fingers inside or behind the object).
  vtkSmartPointer<vtkRenderer> overlay_;
  vtkSmartPointer<vtkAssembly> ghostXray_;
  vtkSmartPointer<vtkActor> approach_;
  vtkSmartPointer<vtkAssembly> placeMarker_;

  std::shared_ptr<const session::PreviewCloud> cloud_;
  cv::Mat1b mask_;
  /// Cloud index of every finite point, in drawing order.
  std::vector<std::size_t> visibleIndex_;
  std::size_t highlighted_ = 0;
  /// Cloud index of every highlighted point.
  std::vector<std::size_t> highlightIndex_;
  bool autoFrame_ = false;
  float pointSize_ = 4;
  std::optional<Vec3> viewpoint_;
  bool defaultView_ = true;
  /// What the ghost and the place marker show now (outer nullopt: never set).
  std::optional<std::optional<session::Proposal>> ghostShown_;
  std::optional<std::optional<Vec3>> placeShown_;
};

}  // namespace pats::ui::detail
