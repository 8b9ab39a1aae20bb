#include "needlesteer/ui/ar_camera_pane.hpp"

#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "needlesteer/io/camera/video_source.hpp"

namespace needlesteer::ui {

// The frame, scaled to fit with its aspect ratio kept, on black; a message where there is no frame.
class ArFrameDisplay : public QWidget {
 public:
  explicit ArFrameDisplay(QWidget* parent) : QWidget(parent) {
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    setMinimumSize(160, 120);
  }
  void setImage(const QImage& image) {
    image_ = image;
    update();
  }
  void setMessage(const QString& message) {
    message_ = message;
    update();
  }
  QSize sizeHint() const override { return {480, 360}; }
  // Where the frame is drawn [widget px]; empty without one.
  QRect targetRect() const {
    if (image_.isNull()) return {};
    const QSize fitted = image_.size().scaled(size(), Qt::KeepAspectRatio);
    return {QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted};
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.fillRect(rect(), Qt::black);
    if (!image_.isNull()) {
      p.setRenderHint(QPainter::SmoothPixmapTransform);
      p.drawImage(targetRect(), image_);
      return;
    }
    p.setPen(Qt::white);
    p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, message_);
  }

 private:
  QImage image_;
  QString message_;
};

namespace {

QString fileName(const QString& path) { return QFileInfo(path).fileName(); }

}  // namespace

ArCameraPane::ArCameraPane(const QString& title, QWidget* parent) : QWidget(parent), title_(title) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* top = new QHBoxLayout;
  auto* titleLabel = new QLabel(QStringLiteral("<b>%1</b>").arg(title_.toHtmlEscaped()), this);
  top->addWidget(titleLabel);
  caption_ = new QLabel(this);
  caption_->setWordWrap(true);
  caption_->setTextFormat(Qt::PlainText);
  top->addWidget(caption_, 1);
  layout->addLayout(top);

  display_ = new ArFrameDisplay(this);
  layout->addWidget(display_, 1);

  errors_ = new QLabel(this);
  errors_->setWordWrap(true);
  errors_->setTextFormat(Qt::PlainText);
  errors_->setStyleSheet(QStringLiteral("color: #c62828;"));
  layout->addWidget(errors_);
  note_ = new QLabel(this);
  note_->setWordWrap(true);
  note_->setTextFormat(Qt::PlainText);
  layout->addWidget(note_);

  auto* controls = new QHBoxLayout;
  openFile_ = new QPushButton(tr("Open video…"), this);
  openFile_->setToolTip(tr("Play a video file (the AR view without a connected camera)"));
  controls->addWidget(openFile_);
  cameraIndex_ = new QSpinBox(this);
  cameraIndex_->setRange(0, 63);
  cameraIndex_->setToolTip(tr("The camera's index (0: the first camera the system knows)"));
  controls->addWidget(cameraIndex_);
  openCamera_ = new QPushButton(tr("Open camera"), this);
  openCamera_->setToolTip(tr("Show the live video of the camera with this index"));
  controls->addWidget(openCamera_);
  loadCalibration_ = new QPushButton(tr("Calibration…"), this);
  loadCalibration_->setToolTip(
      tr("Load the camera's intrinsic calibration (OpenCV YAML, as calibrate-camera writes)"));
  controls->addWidget(loadCalibration_);
  loadMarkers_ = new QPushButton(tr("Pose from markers…"), this);
  loadMarkers_->setToolTip(tr("The camera's pose from markers seen in the image: a text file with one marker "
                              "per line, x y z (mm, world) u v (px); at least 4"));
  controls->addWidget(loadMarkers_);
  controls->addStretch(1);
  playPause_ = new QPushButton(tr("Play"), this);
  playPause_->setEnabled(false);
  controls->addWidget(playPause_);
  frameLabel_ = new QLabel(this);
  frameLabel_->setMinimumWidth(150);
  controls->addWidget(frameLabel_);
  layout->addLayout(controls);

  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  connect(timer_, &QTimer::timeout, this, &ArCameraPane::onTimer);
  connect(openFile_, &QPushButton::clicked, this, &ArCameraPane::chooseFile);
  connect(openCamera_, &QPushButton::clicked, this, [this] { openCamera(cameraIndex_->value()); });
  connect(loadCalibration_, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Load a camera calibration"), QString(),
                                     tr("Camera calibrations (*.yml *.yaml *.xml);;All files (*)"));
    if (!path.isEmpty()) loadIntrinsics(path);
  });
  connect(loadMarkers_, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Load marker correspondences"), QString(),
                                                      tr("Marker correspondences (*.txt *.csv);;All files (*)"));
    if (!path.isEmpty()) loadMarkerCorrespondences(path);
  });
  connect(playPause_, &QPushButton::clicked, this, [this] { isPlaying() ? pause() : play(); });
  updateTexts();
}

bool ArCameraPane::loadMarkerCorrespondences(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) {
    setPoseError(tr("Marker correspondences: cannot read %1").arg(path));
    updateTexts();
    return false;
  }
  std::vector<engine::Vec3> world;
  std::vector<io::Vec2> pixels;
  int lineNumber = 0;
  while (!file.atEnd()) {
    ++lineNumber;
    const QString line = QString::fromUtf8(file.readLine()).section(QLatin1Char('#'), 0, 0).trimmed();
    if (line.isEmpty()) continue;
    const QStringList v = line.split(QRegularExpression(QStringLiteral("[\\s,;]+")), Qt::SkipEmptyParts);
    double x[5] = {0, 0, 0, 0, 0};
    bool ok = v.size() == 5;
    for (int i = 0; ok && i < 5; ++i) x[i] = v[i].toDouble(&ok);
    if (!ok || !std::isfinite(x[0] + x[1] + x[2] + x[3] + x[4])) {
      setPoseError(tr("Marker correspondences: %1, line %2 is not x y z (mm) u v (px)").arg(path).arg(lineNumber));
      updateTexts();
      return false;
    }
    world.emplace_back(x[0] * 1e-3, x[1] * 1e-3, x[2] * 1e-3);
    pixels.emplace_back(x[3], x[4]);
  }
  return estimatePose(world, pixels);
}

ArCameraPane::~ArCameraPane() = default;

void ArCameraPane::chooseFile() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open a video"), QString(), tr("Videos (*.avi *.mp4 *.mkv *.mov *.mjpg);;All files (*)"));
  if (!path.isEmpty()) openFile(path);
}

bool ArCameraPane::openFile(const QString& path) {
  closeSource();
  auto source = io::VideoSource::openFile(path.toStdString());
  if (!source) {
    showSourceError(QString::fromStdString(source.error()));
    return false;
  }
  sourcePath_ = path;
  adoptSource(std::move(source).value());
  return hasFrame_;
}

bool ArCameraPane::openCamera(int index) {
  closeSource();
  auto source = io::VideoSource::openCamera(index);
  if (!source) {
    showSourceError(QString::fromStdString(source.error()));
    return false;
  }
  adoptSource(std::move(source).value());
  return hasFrame_;
}

void ArCameraPane::adoptSource(io::VideoSource source) {
  source_ = std::make_unique<io::VideoSource>(std::move(source));
  sourceError_.clear();
  // A file at its own rate; a camera blocks in read() until its next frame, so poll it often.
  if (source_->isFile()) {
    const double fps = source_->fps() > 0 ? source_->fps() : 30.0;
    timer_->setInterval(std::max(1, static_cast<int>(std::lround(1000.0 / fps))));
  } else {
    timer_->setInterval(10);
  }
  updatePose();
  readNext(true);  // the first frame, shown while paused
  updateTexts();
}

void ArCameraPane::closeSource() {
  pause();
  source_.reset();
  sourcePath_.clear();
  raw_ = io::CameraFrame();
  hasFrame_ = false;
  frameIndex_ = -1;
  frameTime_ = 0;
  composed_ = QImage();
  overlayDrawn_ = false;
  overlayNote_.clear();
  sourceError_.clear();
  display_->setImage(QImage());
  updateTexts();
}

QString ArCameraPane::sourceName() const {
  if (!source_) return {};
  return source_->isFile() ? fileName(sourcePath_) : QString::fromStdString(source_->name());
}
bool ArCameraPane::sourceIsFile() const { return source_ && source_->isFile(); }
QSize ArCameraPane::sourceSize() const {
  return source_ ? QSize(source_->width(), source_->height()) : QSize();
}
double ArCameraPane::frameRate() const { return source_ ? source_->fps() : 0.0; }
int ArCameraPane::frameCount() const { return source_ ? source_->frameCount() : -1; }

void ArCameraPane::play() {
  if (!source_) return;
  timer_->start();
  updateTexts();
}

void ArCameraPane::pause() {
  timer_->stop();
  updateTexts();
}

bool ArCameraPane::isPlaying() const { return timer_->isActive(); }
int ArCameraPane::timerInterval() const { return timer_->interval(); }

void ArCameraPane::onTimer() {
  if (!readNext(true)) pause();
}

bool ArCameraPane::step() {
  if (!source_) {
    showSourceError(tr("There is no video to step through: open a file or a camera."));
    return false;
  }
  return readNext(true);
}

bool ArCameraPane::showFrame(int index) {
  if (!source_ || !source_->isFile()) {
    showSourceError(tr("Only a video file can show a chosen frame."));
    return false;
  }
  if (hasFrame_ && index == frameIndex_) return true;
  // Replay asks for frame after frame: the next one needs no seek (seeking decodes from a key frame).
  if (hasFrame_ && index == frameIndex_ + 1) return readNext(false);
  if (auto s = source_->seek(index); !s) {
    showSourceError(QString::fromStdString(s.error()));
    return false;
  }
  return readNext(false);
}

void ArCameraPane::showRecordedFrame(io::CameraFrame frame) {
  pause();  // a playing source would replace it at its next tick
  setFrame(std::move(frame));
}

void ArCameraPane::setFrame(io::CameraFrame frame) {
  const bool resized = !hasFrame_ || frame.width != raw_.width || frame.height != raw_.height;
  raw_ = std::move(frame);
  hasFrame_ = true;
  // A camera may report another size before its first frame than it delivers: estimate at the real one.
  if (resized) updatePose();
  frameIndex_ = raw_.index;
  frameTime_ = raw_.time;
  sourceError_.clear();
  compose();
  updateTexts();
}

bool ArCameraPane::readNext(bool wrap) {
  auto next = source_->next();
  if (next && !*next && wrap && source_->isFile()) {
    // The end of the file: from the start again. Where the container's frame count is wrong, seeking to 0
    // is refused; opening the file anew starts it too.
    if (source_->seek(0)) {
      next = source_->next();
    } else if (auto reopened = io::VideoSource::openFile(sourcePath_.toStdString())) {
      *source_ = std::move(reopened).value();
      next = source_->next();
    } else {
      next = engine::makeError(reopened.error());
    }
  }
  if (!next) {
    pause();
    showSourceError(QString::fromStdString(next.error()));
    return false;
  }
  if (!*next) {
    pause();
    showSourceError(tr("The video '%1' gives no frame here.").arg(sourceName()));
    return false;
  }
  setFrame(std::move(**next));
  emit frameShown(frameIndex_, frameTime_);
  return true;
}

bool ArCameraPane::loadIntrinsics(const QString& path) {
  auto camera = io::loadIntrinsics(path.toStdString());
  if (!camera) {
    intrinsics_.reset();
    intrinsicsName_.clear();
    setCalibrationError(QString::fromStdString(camera.error()));
    updatePose();
    compose();
    updateTexts();
    return false;
  }
  setIntrinsics(camera.value());
  intrinsicsName_ = fileName(path);
  updateTexts();
  return true;
}

void ArCameraPane::setIntrinsics(const io::CameraIntrinsics& camera) {
  intrinsicsName_.clear();
  if (auto s = camera.validate(); !s) {
    intrinsics_.reset();
    setCalibrationError(tr("Camera calibration: %1").arg(QString::fromStdString(s.error())));
  } else {
    intrinsics_ = camera;
    calibrationError_.clear();
  }
  updatePose();
  compose();
  updateTexts();
}

std::optional<io::CameraIntrinsics> ArCameraPane::effectiveIntrinsics() const {
  if (!intrinsics_) return std::nullopt;
  const io::CameraIntrinsics& c = *intrinsics_;
  const QSize size = hasFrame_ ? QSize(raw_.width, raw_.height) : sourceSize();
  if (size.isEmpty() || (size.width() == c.width && size.height() == c.height)) return c;
  if (static_cast<long long>(size.width()) * c.height != static_cast<long long>(size.height()) * c.width) {
    return std::nullopt;
  }
  // The same sensor read out at another resolution: the image spans [−0.5, w − 0.5] px in OpenCV's
  // convention (pixel centres at integers), so that span scales; the distortion is in normalised
  // coordinates and stays.
  const double k = static_cast<double>(size.width()) / c.width;
  io::CameraIntrinsics s = c;
  s.width = size.width();
  s.height = size.height();
  s.fx *= k;
  s.fy *= k;
  s.cx = (c.cx + 0.5) * k - 0.5;
  s.cy = (c.cy + 0.5) * k - 0.5;
  return s;
}

void ArCameraPane::setPose(const io::CameraPose& pose) {
  markerWorld_.clear();
  markerPixels_.clear();
  estimate_.reset();
  poseError_.clear();
  if (!pose.rotation.allFinite() || !pose.translation.allFinite()) {
    pose_.reset();
    setPoseError(tr("Camera pose: the rotation and translation must be finite."));
  } else {
    pose_ = pose;
  }
  compose();
  updateTexts();
}

bool ArCameraPane::estimatePose(const std::vector<engine::Vec3>& world, const std::vector<io::Vec2>& pixels) {
  markerWorld_ = world;
  markerPixels_ = pixels;
  updatePose();
  compose();
  updateTexts();
  return estimate_.has_value();
}

void ArCameraPane::updatePose() {
  if (markerWorld_.empty() && markerPixels_.empty()) return;
  pose_.reset();
  estimate_.reset();
  const auto camera = effectiveIntrinsics();
  if (!camera) {
    setPoseError(intrinsics_ ? tr("Camera pose: the calibration does not fit the video's frame size.")
                             : tr("Camera pose: load the camera's calibration first."));
    return;
  }
  auto estimate = io::estimateCameraPose(*camera, markerWorld_, markerPixels_);
  if (!estimate) {
    setPoseError(QString::fromStdString(estimate.error()));
    return;
  }
  poseError_.clear();
  estimate_ = estimate.value();
  pose_ = estimate_->pose;
}

void ArCameraPane::setOverlay(const ArOverlayScene& scene) {
  scene_ = scene;
  compose();
}

void ArCameraPane::setLayerVisible(ArLayer layer, bool visible) {
  switch (layer) {
    case ArLayer::Trajectory:
      showTrajectory_ = visible;
      break;
    case ArLayer::Needle:
      showNeedle_ = visible;
      break;
    case ArLayer::Outline:
      showOutline_ = visible;
      break;
    case ArLayer::Stress:
      showStress_ = visible;
      break;
  }
  compose();
}

bool ArCameraPane::layerVisible(ArLayer layer) const {
  switch (layer) {
    case ArLayer::Trajectory:
      return showTrajectory_;
    case ArLayer::Needle:
      return showNeedle_;
    case ArLayer::Outline:
      return showOutline_;
    case ArLayer::Stress:
      return showStress_;
  }
  return false;
}

void ArCameraPane::setOverlayStyle(const io::OverlayStyle& style) {
  style_ = style;
  compose();
}

void ArCameraPane::compose() {
  overlayDrawn_ = false;
  overlayNote_.clear();
  if (!hasFrame_) {
    composed_ = QImage();
    display_->setImage(composed_);
    updateTexts();
    return;
  }
  io::CameraFrame frame = raw_;
  const auto camera = effectiveIntrinsics();
  if (!intrinsics_) {
    overlayNote_ = tr("No overlay: load the camera's calibration.");
  } else if (!camera) {
    overlayNote_ = tr("No overlay: the calibration is for %1 × %2 px, the video is %3 × %4 px.")
                       .arg(intrinsics_->width)
                       .arg(intrinsics_->height)
                       .arg(frame.width)
                       .arg(frame.height);
  } else if (!pose_) {
    overlayNote_ = tr("No overlay: set the camera's pose or estimate it from markers.");
  } else {
    const io::ArView view{*camera, *pose_};
    // Outline and stress under the paths; the needle on top.
    if (showOutline_) io::drawOutline(frame, view, scene_.outline, style_);
    if (showStress_ && !scene_.stressPoints.empty()) {
      double low = scene_.stressLow, high = scene_.stressHigh;
      if (!(low < high) && !scene_.stressValues.empty()) {
        const auto [mn, mx] = std::minmax_element(scene_.stressValues.begin(), scene_.stressValues.end());
        low = *mn;
        high = *mx;
      }
      io::drawValuePoints(frame, view, scene_.stressPoints, scene_.stressValues, low, high, style_);
    }
    if (showTrajectory_) io::drawTrajectory(frame, view, scene_.trajectory, style_);
    if (showNeedle_) io::drawNeedle(frame, view, scene_.needle, style_);
    overlayDrawn_ = true;
  }
  // Deep copy out of the frame's buffer, in the format QPainter draws fastest.
  composed_ = QImage(frame.bgr.data(), frame.width, frame.height, 3 * frame.width, QImage::Format_BGR888)
                  .convertToFormat(QImage::Format_RGB32);
  display_->setImage(composed_);
  note_->setText(overlayNote_);
  note_->setVisible(!overlayNote_.isEmpty());
}

void ArCameraPane::showSourceError(const QString& message) {
  sourceError_ = message;
  updateTexts();
  emit errorShown(message);
}

void ArCameraPane::setCalibrationError(const QString& message) {
  calibrationError_ = message;
  emit errorShown(message);
}

void ArCameraPane::setPoseError(const QString& message) {
  poseError_ = message;
  emit errorShown(message);
}

QString ArCameraPane::captionText() const {
  QStringList parts;
  if (source_) {
    parts << sourceName();
    parts << tr("%1 × %2 px").arg(source_->width()).arg(source_->height());
    if (source_->isFile() && source_->fps() > 0) parts << tr("%1 frames/s").arg(source_->fps(), 0, 'f', 1);
  } else {
    parts << tr("no video");
  }
  if (intrinsics_) {
    const QString name = intrinsicsName_.isEmpty() ? tr("calibration") : intrinsicsName_;
    const auto camera = effectiveIntrinsics();
    if (camera && (camera->width != intrinsics_->width || camera->height != intrinsics_->height)) {
      parts
          << tr("%1 (made at %2 × %3 px, scaled)").arg(name).arg(intrinsics_->width).arg(intrinsics_->height);
    } else {
      parts << name;
    }
  } else {
    parts << tr("no calibration");
  }
  if (estimate_) {
    // At least 4 markers: always the plural.
    parts << tr("pose from %1 markers: RMS %2 px (max %3 px)")
                 .arg(markerWorld_.size())
                 .arg(estimate_->rmsError, 0, 'f', 2)
                 .arg(estimate_->maxError, 0, 'f', 2);
  } else if (pose_) {
    parts << tr("pose set");
  } else {
    parts << tr("no pose");
  }
  return parts.join(QStringLiteral(" · "));
}

QRect ArCameraPane::displayedFrameRect() const {
  const QRect r = display_->targetRect();
  return r.isEmpty() ? r : r.translated(display_->mapTo(this, QPoint(0, 0)));
}

QString ArCameraPane::frameText() const {
  if (frameIndex_ < 0) return tr("No frame");
  const int count = frameCount();
  if (sourceIsFile() && count > 0) {
    return tr("Frame %1 of %2 · %3 s").arg(frameIndex_ + 1).arg(count).arg(frameTime_, 0, 'f', 2);
  }
  return tr("Frame %1 · %2 s").arg(frameIndex_ + 1).arg(frameTime_, 0, 'f', 2);
}

QString ArCameraPane::errorText() const {
  QStringList e;
  for (const QString* m : {&sourceError_, &calibrationError_, &poseError_}) {
    if (!m->isEmpty()) e << *m;
  }
  return e.join(QLatin1Char('\n'));
}

void ArCameraPane::updateTexts() {
  caption_->setText(captionText());
  const QString errors = errorText();
  errors_->setText(errors);
  errors_->setVisible(!errors.isEmpty());
  note_->setText(overlayNote_);
  note_->setVisible(!overlayNote_.isEmpty());
  frameLabel_->setText(frameText());
  playPause_->setEnabled(source_ != nullptr);
  playPause_->setText(isPlaying() ? tr("Pause") : tr("Play"));
  if (!hasFrame_) {
    display_->setMessage(sourceError_.isEmpty() ? tr("No video: open a video file or a camera.")
                                                : sourceError_);
  }
}

}  // namespace needlesteer::ui
