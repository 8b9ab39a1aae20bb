#pragma once
// A view resliced along the planned trajectory, as SlicerIGT's Volume Reslice Driver does:
// - InPlane: the plane that holds the trajectory (its best-fit plane; for a straight one, the plane through
//   it closest to axial), with the trajectory drawn and a marker at the arc position;
// - NeedlesEye: the plane perpendicular to the trajectory at the arc position, centred on it, as seen
//   looking down the needle from the entry.
// Painted by Qt from a CPU reslice (trilinear). Points are LPS millimetres; arc positions mm from the entry.
#include <Eigen/Core>
#include <QImage>
#include <QRectF>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/io/imaging/volume.hpp"
#include "needlesteer/ui/view_sampling.hpp"

namespace needlesteer::ui {

enum class ResliceMode { InPlane, NeedlesEye };

class ResliceView : public QWidget {
  Q_OBJECT
 public:
  explicit ResliceView(ResliceMode mode, QWidget* parent = nullptr);
  ~ResliceView() override;

  ResliceMode mode() const { return mode_; }
  void setVolume(std::shared_ptr<const io::Volume> volume);
  void setLabels(std::shared_ptr<const io::LabelImage> labels);  // nullptr clears the overlay
  void setLabelOpacity(double opacity);
  void setWindowLevel(double window, double level);
  double window() const { return options_.window; }
  double level() const { return options_.level; }
  // Polyline, LPS mm, from the entry. Fewer than two distinct points: nothing is resliced.
  void setTrajectory(const std::vector<Eigen::Vector3d>& pointsMm);
  double trajectoryLength() const;  // mm
  // Position along the trajectory (0 = entry), clamped to [0, length]. The mouse wheel moves it by
  // kWheelStepMm per notch and emits arcPositionChanged.
  void setArcPosition(double mm);
  static constexpr double kWheelStepMm = 1.0;
  double arcPosition() const { return arcPosition_; }
  // Side of the square field of view, mm (default 60; InPlane grows it to hold the whole trajectory).
  void setFieldOfView(double mm);

  QImage grabFrame();

  // What is shown now: the plane (empty when there is nothing to reslice) and where it is drawn.
  const std::optional<SlicePlane>& plane() const { return plane_; }
  QRectF sliceRect() const;
  // The trajectory point at an arc position (mm from the entry) and the unit tangent there.
  Eigen::Vector3d pointAt(double arcMm) const;
  Eigen::Vector3d tangentAt(double arcMm) const;

 signals:
  void arcPositionChanged(double mm);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void rebuild();
  void paintInto(QPainter& painter) const;

  ResliceMode mode_;
  std::shared_ptr<const io::Volume> volume_;
  std::shared_ptr<const io::LabelImage> labels_;
  std::vector<Eigen::Vector3d> trajectory_;
  std::vector<double> arc_;  // cumulative length at each trajectory point
  double arcPosition_ = 0.0;
  double fieldOfView_ = 60.0;
  ResliceOptions options_;
  std::optional<SlicePlane> plane_;
  QImage image_;
  int wheelAccumulated_ = 0;  // eighths of a degree not yet turned into a step
};

}  // namespace needlesteer::ui
