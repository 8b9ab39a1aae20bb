#pragma once
// The AR view of the Guide and Replay steps: two calibrated cameras side by side, "Top" and "Front" as in
// the paper's set-up, each showing its video with the scene drawn over it (ar_camera_pane.hpp), and the
// overlay's layers switched on and off for both at once. (Not io::ArView, which is one camera's
// calibration and pose for the drawing functions.)
#include <QWidget>

#include "needlesteer/ui/ar_camera_pane.hpp"

class QCheckBox;
class QPushButton;

namespace needlesteer::ui {

class ArCameraView : public QWidget {
  Q_OBJECT
 public:
  explicit ArCameraView(QWidget* parent = nullptr);

  ArCameraPane* top() const { return top_; }
  ArCameraPane* front() const { return front_; }

  // The same scene over both cameras.
  void setOverlay(const ArOverlayScene& scene);
  void setLayerVisible(ArLayer layer, bool visible);
  bool layerVisible(ArLayer layer) const;
  QCheckBox* layerCheckBox(ArLayer layer) const;

  // Both panes at once (each at its own source's rate).
  void play();
  void pause();
  QPushButton* playBothButton() const { return playBoth_; }

 private:
  ArCameraPane* top_ = nullptr;
  ArCameraPane* front_ = nullptr;
  QCheckBox* trajectory_ = nullptr;
  QCheckBox* needle_ = nullptr;
  QCheckBox* outline_ = nullptr;
  QCheckBox* stress_ = nullptr;
  QPushButton* playBoth_ = nullptr;
};

}  // namespace needlesteer::ui
