#pragma once
// An orthogonal slice view of a CT volume (axial, coronal or sagittal) with window/level, slice scrolling,
// a crosshair (the linked cursor), a label overlay, the planned trajectory and its control points.
// Painted by Qt from a CPU reslice (a QImage), so it renders identically on any display, Xvfb included.
// Coordinates: every point in and out is LPS millimetres, as io::Volume defines them.
//
// Screen layout (radiological convention, as 3D Slicer): axial — patient left (+x) to the right, posterior
// (+y) down; coronal — +x to the right, superior (+z) up; sagittal — posterior (+y) to the right, +z up.
#include <Eigen/Core>
#include <QImage>
#include <QPointF>
#include <QRectF>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/io/imaging/volume.hpp"
#include "needlesteer/ui/view_sampling.hpp"

namespace needlesteer::ui {

enum class SliceOrientation { Axial, Coronal, Sagittal };

class SliceView : public QWidget {
  Q_OBJECT
 public:
  explicit SliceView(SliceOrientation orientation, QWidget* parent = nullptr);
  ~SliceView() override;

  SliceOrientation orientation() const { return orientation_; }

  // Resets window/level to the CT default (kDefaultWindow, kDefaultLevel) and the cursor to the volume centre.
  void setVolume(std::shared_ptr<const io::Volume> volume);
  std::shared_ptr<const io::Volume> volume() const { return volume_; }
  // nullptr clears the overlay. Sampled by its own geometry (normally the volume's); colours: labelColour().
  void setLabels(std::shared_ptr<const io::LabelImage> labels);
  void setLabelOpacity(double opacity);  // 0…1
  double labelOpacity() const { return labelOpacity_; }

  // Linear window/level in HU: grey = 255 · clamp((v − (level − window/2)) / window, 0, 1).
  void setWindowLevel(double window, double level);
  double window() const { return window_; }
  double level() const { return level_; }

  // Shows the slice that contains the point (nearest slice) and draws the crosshair through it.
  void setCursor(const Eigen::Vector3d& lpsMm);
  Eigen::Vector3d cursor() const { return cursor_; }
  using QWidget::setCursor;  // the mouse pointer's shape, which the linked cursor's name would hide
  void setCrosshairVisible(bool visible);

  int sliceIndex() const { return sliceIndex_; }
  int sliceCount() const;
  void setSliceIndex(int index);  // clamped to 0 … sliceCount() − 1; moves the cursor onto that slice

  // Polyline (LPS mm): the part within half a slice is drawn solid, the projection of the rest dashed.
  void setTrajectory(const std::vector<Eigen::Vector3d>& pointsMm);
  void setControlPoints(const std::vector<Eigen::Vector3d>& pointsMm, int selectedIndex = -1);
  // When on, a left click emits pointClicked instead of moving the cursor.
  void setPlacementEnabled(bool enabled);
  bool placementEnabled() const { return placementEnabled_; }

  // Zoom (1 = the whole field of view fits the widget; Ctrl + wheel, about the mouse) and pan (middle drag,
  // widget pixels of the slice's centre from the widget's). setVolume and resetView restore 1 and none.
  void setZoom(double zoom, const QPointF& about);
  double zoom() const { return zoom_; }
  void panBy(const QPointF& pixels);
  void resetView();
  static constexpr double kMinZoom = 0.5;
  static constexpr double kMaxZoom = 16.0;

  // Renders the widget as it is now (its size) into an image.
  QImage grabFrame();

  // Geometry of what is shown, for the workflow and tests.
  // The rectangle (widget pixels) where the slice's field of view is drawn; empty without a volume.
  QRectF sliceRect() const;
  // Widget position → LPS mm on the current slice; and back (the normal component is dropped).
  std::optional<Eigen::Vector3d> widgetToLps(const QPointF& position) const;
  std::optional<QPointF> lpsToWidget(const Eigen::Vector3d& lpsMm) const;
  // The current slice's plane: origin (LPS mm of the field of view's first sample), screen axes, normal.
  const SlicePlane& plane() const { return plane_; }

  static constexpr double kDefaultWindow = 600.0;  // HU, a foam/lung window: air black, foam grey, denser white
  static constexpr double kDefaultLevel = -700.0;

 signals:
  void cursorMoved(const Eigen::Vector3d& lpsMm);
  void pointClicked(const Eigen::Vector3d& lpsMm);
  void controlPointDragged(int index, const Eigen::Vector3d& lpsMm);
  void windowLevelChanged(double window, double level);
  void sliceChanged(int index);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void rebuildGeometry();
  void updateSliceImage();
  void paintInto(QPainter& painter) const;
  int nearestControlPoint(const QPointF& position) const;
  void moveCursorTo(const QPointF& position);

  SliceOrientation orientation_;
  std::shared_ptr<const io::Volume> volume_;
  std::shared_ptr<const io::LabelImage> labels_;
  SliceStack stack_;   // the slices of the volume along this orientation
  SlicePlane plane_;   // the current one
  QImage image_;       // grey values (window/level applied) with the label overlay blended in
  double labelOpacity_ = 0.4;
  double window_ = kDefaultWindow;
  double level_ = kDefaultLevel;
  Eigen::Vector3d cursor_ = Eigen::Vector3d::Zero();
  int sliceIndex_ = 0;
  bool crosshairVisible_ = true;
  bool placementEnabled_ = false;
  std::vector<Eigen::Vector3d> trajectory_;
  std::vector<Eigen::Vector3d> controlPoints_;
  int selectedControlPoint_ = -1;
  // Mouse interaction state.
  enum class Drag { None, Cursor, ControlPoint, WindowLevel, Pan } drag_ = Drag::None;
  double zoom_ = 1.0;
  QPointF pan_;
  int draggedPoint_ = -1;
  QPointF dragStart_;
  double dragStartWindow_ = 0.0, dragStartLevel_ = 0.0;
  int wheelAccumulated_ = 0;  // eighths of a degree not yet turned into a slice step
};

}  // namespace needlesteer::ui
