#pragma once
// One camera of the AR view (Guide and Replay steps): a video source (a camera by index, or a video file
// played at its own frame rate and looped, for when no camera is connected), the camera's intrinsic
// calibration (OpenCV YAML) and pose (set, or estimated from 2D–3D marker correspondences with its
// reprojection error), and the planned trajectory, the needle, the foam outline and stress points drawn
// over each frame (io/ar_overlay.hpp). Errors (a missing file, not a video, a calibration that does not
// fit) are shown in the pane in words; the pane keeps working.
#include <QImage>
#include <QRect>
#include <QSize>
#include <QString>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "needlesteer/io/camera/ar_overlay.hpp"
#include "needlesteer/io/camera/camera_frame.hpp"
#include "needlesteer/io/camera/camera_intrinsics.hpp"
#include "needlesteer/io/camera/camera_pose.hpp"

class QCheckBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTimer;

namespace needlesteer::io {
class VideoSource;
}

namespace needlesteer::ui {

// What is drawn over the video, in world coordinates [m] (the frame the camera poses map from).
struct ArOverlayScene {
  std::vector<engine::Vec3> trajectory;    // the desired path, entry to target
  std::vector<engine::Vec3> needle;        // the needle's nodes, base to tip
  std::vector<engine::Vec3> outline;       // the foam's outline, a closed polyline
  std::vector<engine::Vec3> stressPoints;  // where the stress is shown
  std::vector<double> stressValues;        // [Pa], one per stress point (e.g. von Mises)
  double stressLow = 0, stressHigh = 0;    // colour scale [Pa]; when not low < high: the values' own range
};

enum class ArLayer { Trajectory, Needle, Outline, Stress };

class ArFrameDisplay;

class ArCameraPane : public QWidget {
  Q_OBJECT
 public:
  // `title` names the camera ("Top", "Front"), already translated.
  explicit ArCameraPane(const QString& title, QWidget* parent = nullptr);
  ~ArCameraPane() override;

  QString title() const { return title_; }

  // The source; replaces the current one. On failure: false, the error shown, no source.
  bool openFile(const QString& path);
  bool openCamera(int index);
  void closeSource();
  bool hasSource() const { return source_ != nullptr; }
  QString sourceName() const;
  QString sourcePath() const { return sourcePath_; }  // files: the full path; empty for a camera
  // The frame shown, without the overlay (for the recording).
  const io::CameraFrame& rawFrame() const { return raw_; }
  bool sourceIsFile() const;
  QSize sourceSize() const;  // as the source reports it [px]; empty without one
  double frameRate() const;  // [frames/s] as the file says; 0 for a camera or when it does not say
  int frameCount() const;    // files: as the container says (may be −1 or wrong); cameras: −1

  // Playback. A file plays at its frame rate and starts again at its end; a camera as it delivers.
  void play();
  void pause();
  bool isPlaying() const;
  int timerInterval() const;  // [ms] between frames while playing
  // Shows the next frame (the first after the end of a file); false on a read error (shown).
  bool step();
  // Files only: shows frame `index` (for Replay's timeline); false (and the error shown) when there is
  // no such frame.
  bool showFrame(int index);
  // A recorded frame (Replay: a camera's pixels kept in the recording), with the overlay; the source,
  // if any, pauses.
  void showRecordedFrame(io::CameraFrame frame);
  int frameIndex() const { return frameIndex_; }   // of the frame shown; −1 before the first
  double frameTime() const { return frameTime_; }  // [s] on the source's clock

  // Calibration: from OpenCV YAML (the keys of OpenCV's calibration sample), or set directly. The
  // overlay needs it; it is used at the source's frame size, scaled when the calibration was made at
  // another resolution of the same aspect ratio, and not at all for another aspect ratio.
  bool loadIntrinsics(const QString& path);
  void setIntrinsics(const io::CameraIntrinsics& camera);
  const std::optional<io::CameraIntrinsics>& intrinsics() const { return intrinsics_; }
  // The calibration at the source's frame size (the loaded one without a source); none when it does not fit.
  std::optional<io::CameraIntrinsics> effectiveIntrinsics() const;

  // Pose (WorldToCamera), set directly, or by cv::solvePnP from markers: world[i] [m] seen at pixels[i]
  // [px of the source's frames]. The estimate is redone when the calibration or the frame size changes.
  void setPose(const io::CameraPose& pose);
  bool estimatePose(const std::vector<engine::Vec3>& world, const std::vector<io::Vec2>& pixels);
  // The same from a text file: one marker a line, "x y z u v" (world mm, image px; spaces, commas or
  // semicolons between; '#' starts a comment). Errors name the file and the line.
  bool loadMarkerCorrespondences(const QString& path);
  const std::optional<io::CameraPose>& pose() const { return pose_; }
  const std::optional<io::CameraPoseEstimate>& poseEstimate() const { return estimate_; }

  void setOverlay(const ArOverlayScene& scene);
  const ArOverlayScene& overlay() const { return scene_; }
  void setLayerVisible(ArLayer layer, bool visible);
  bool layerVisible(ArLayer layer) const;
  void setOverlayStyle(const io::OverlayStyle& style);
  // True when the last frame was drawn with the overlay (calibration and pose known and fitting).
  bool overlayDrawn() const { return overlayDrawn_; }

  // What the pane shows: the last frame with the overlay at the frame's own size (null before the first),
  // the caption (camera, source, size, rate, pose and its reprojection error), the frame counter, the
  // errors (empty when none) and why the overlay is not drawn (empty when it is, or there is no frame).
  QImage composedImage() const { return composed_; }
  QString captionText() const;
  QString frameText() const;
  QString errorText() const;
  QString overlayNote() const { return overlayNote_; }
  // Where the composed frame is drawn, scaled to fit with its aspect ratio kept [pane px]; empty without one.
  QRect displayedFrameRect() const;

 signals:
  void frameShown(int index, double time);
  void errorShown(const QString& message);

 private:
  void setFrame(io::CameraFrame frame);  // shows it (overlay, texts); the pose again on a new size
  void chooseFile();
  void onTimer();
  bool readNext(bool wrap);
  void compose();
  void updatePose();
  void updateTexts();
  void showSourceError(const QString& message);
  void setCalibrationError(const QString& message);
  void setPoseError(const QString& message);
  void adoptSource(io::VideoSource source);

  QString title_;
  std::unique_ptr<io::VideoSource> source_;
  QString sourcePath_;  // files: to reopen it when seeking back to the start fails
  io::CameraFrame raw_;
  bool hasFrame_ = false;
  int frameIndex_ = -1;
  double frameTime_ = 0;
  QImage composed_;

  std::optional<io::CameraIntrinsics> intrinsics_;
  QString intrinsicsName_;
  std::optional<io::CameraPose> pose_;
  std::optional<io::CameraPoseEstimate> estimate_;
  std::vector<engine::Vec3> markerWorld_;
  std::vector<io::Vec2> markerPixels_;
  ArOverlayScene scene_;
  io::OverlayStyle style_;
  bool showTrajectory_ = true, showNeedle_ = true, showOutline_ = true, showStress_ = true;
  bool overlayDrawn_ = false;

  QString sourceError_, calibrationError_, poseError_;
  QString overlayNote_;

  QTimer* timer_ = nullptr;
  QLabel* caption_ = nullptr;
  ArFrameDisplay* display_ = nullptr;
  QLabel* errors_ = nullptr;
  QLabel* note_ = nullptr;
  QPushButton* openFile_ = nullptr;
  QSpinBox* cameraIndex_ = nullptr;
  QPushButton* openCamera_ = nullptr;
  QPushButton* loadCalibration_ = nullptr;
  QPushButton* loadMarkers_ = nullptr;
  QPushButton* playPause_ = nullptr;
  QLabel* frameLabel_ = nullptr;
};

}  // namespace needlesteer::ui
