#pragma once
// Step 2, Segment: the thresholds (HU) with a live preview of the classes they give, one click to segment the
// foam, thread, markers and obstacles, and the results with their statistics.
#include <QWidget>
#include <memory>

#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"

class QLabel;
class QPushButton;
class QSlider;
class QTreeWidget;

namespace needlesteer::ui {

class SegmentPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SegmentPanel(QWidget* parent = nullptr);

  // The thresholds as the sliders show them (the other parameters untouched).
  io::CaseParameters parameters(io::CaseParameters base) const;
  void setParameters(const io::CaseParameters& parameters);
  void showResults(const io::Segmentation* segmentation, const io::Case& c);

  QSlider* foamSlider() const { return foam_; }
  QSlider* brightSlider() const { return bright_; }
  QSlider* obstacleSlider() const { return obstacle_; }
  QSlider* opacitySlider() const { return opacity_; }
  QPushButton* segmentButton() const { return segment_; }
  QTreeWidget* results() const { return results_; }

 signals:
  void thresholdsChanged();
  void opacityChanged(double opacity);
  void segmentRequested();

 private:
  QSlider* addSlider(const QString& label, const QString& tip, int min, int max, QLabel** valueLabel);
  QSlider* foam_ = nullptr;
  QSlider* bright_ = nullptr;
  QSlider* obstacle_ = nullptr;
  QSlider* opacity_ = nullptr;
  QLabel* foamValue_ = nullptr;
  QLabel* brightValue_ = nullptr;
  QLabel* obstacleValue_ = nullptr;
  QPushButton* segment_ = nullptr;
  QTreeWidget* results_ = nullptr;
};

// The classes the thresholds give voxel by voxel (no morphology): the live preview while sliding.
// Below foam → air, foam…obstacleMin → foam, obstacleMin…bright → obstacle, above bright → thread.
std::shared_ptr<io::LabelImage> thresholdPreview(const io::Volume& volume, const io::CaseParameters& parameters);

}  // namespace needlesteer::ui
