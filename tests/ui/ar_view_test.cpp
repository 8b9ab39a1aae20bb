// The AR view under Xvfb, on OpenCV's own sample videos and calibration (Debian's opencv-doc): frame size
// and rate against the AVI headers read here byte by byte (Microsoft's AVI format), overlay pixels
// against the pinhole model and OpenCV's documented distortion model computed here, and against the
// calibration file OpenCV's calibration sample wrote.
#include "needlesteer/ui/ar_view.hpp"

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QTest>
#include <QTextStream>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>

using needlesteer::engine::Mat3;
using needlesteer::engine::Vec3;
using needlesteer::io::CameraPose;
using needlesteer::io::Vec2;
using needlesteer::ui::ArCameraPane;
using needlesteer::ui::ArCameraView;
using needlesteer::ui::ArLayer;
using needlesteer::ui::ArOverlayScene;

namespace {

const QString kData = QStringLiteral("/usr/share/doc/opencv-doc/examples/data");
const QString kVtest = kData + QStringLiteral("/vtest.avi");
const QString kMegamind = kData + QStringLiteral("/Megamind.avi");
const QString kLeftIntrinsics = kData + QStringLiteral("/left_intrinsics.yml");

#define REQUIRE_OPENCV_DATA(path)                                                                     \
  do {                                                                                                \
    if (!QFileInfo::exists(path))                                                                     \
      QSKIP(qPrintable(QStringLiteral("%1 is not installed (Debian package opencv-doc)").arg(path))); \
  } while (false)

// The AVI main header ("avih") and the first stream header's length ("strh" dwLength), from the bytes.
struct AviHeader {
  std::uint32_t microSecPerFrame = 0, totalFrames = 0, width = 0, height = 0, streamLength = 0;
};
std::optional<AviHeader> readAviHeader(const QString& path) {
  std::ifstream f(path.toStdString(), std::ios::binary);
  std::string head(8192, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (head.compare(0, 4, "RIFF") != 0 || head.compare(8, 4, "AVI ") != 0) return std::nullopt;
  const std::size_t avih = head.find("avih"), strh = head.find("strh");
  if (avih == std::string::npos || strh == std::string::npos || strh + 48 > head.size()) return std::nullopt;
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(head[at + i]);
    return v;
  };
  // Chunk data starts 8 bytes after its FourCC (FourCC, size).
  return AviHeader{u32(avih + 8), u32(avih + 8 + 16), u32(avih + 8 + 32), u32(avih + 8 + 36),
                   u32(strh + 8 + 32)};
}

// left_intrinsics.yml as OpenCV's calibration sample wrote it (640 × 480 px, 13 chessboard views).
constexpr double kLeftFx = 5.3591573396163199e+02, kLeftFy = 5.3591573396163199e+02;
constexpr double kLeftCx = 3.4228315473308373e+02, kLeftCy = 2.3557082909788173e+02;
constexpr double kLeftDist[5] = {-2.6637260909660682e-01, -3.8588898922304653e-02, 1.7831947042852964e-03,
                                 -2.8122100441115472e-04, 2.3839153080878486e-01};

struct Pinhole {
  double fx, fy, cx, cy;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

// OpenCV's camera model (calib3d documentation): x' = X/Z, y' = Y/Z, r² = x'² + y'²,
// x'' = x'(1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x'y' + p2 (r² + 2x'²), y'' likewise, u = fx x'' + cx.
QPointF project(const Pinhole& c, const Vec3& cameraPoint) {
  const double x = cameraPoint.x() / cameraPoint.z(), y = cameraPoint.y() / cameraPoint.z();
  const double r2 = x * x + y * y;
  const double radial = 1 + c.k1 * r2 + c.k2 * r2 * r2 + c.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y;
  return {c.fx * xd + c.cx, c.fy * yd + c.cy};
}

// A calibration file in OpenCV's YAML (FileStorage's layout, the keys of OpenCV's calibration sample).
QString writeCalibration(const QString& name, int width, int height, const Pinhole& c) {
  QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  const QString path = QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/") + name;
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) return {};
  const auto n = [](double v) { return QString::number(v, 'g', 17); };
  const QString text = QStringLiteral(
                           "%YAML:1.0\n---\nimage_width: %1\nimage_height: %2\n"
                           "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                           "   data: [ %3, 0., %4, 0., %5, %6, 0., 0., 1. ]\n"
                           "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
                           "   data: [ 0., 0., 0., 0., 0. ]\n")
                           .arg(width)
                           .arg(height)
                           .arg(n(c.fx), n(c.cx), n(c.fy), n(c.cy));
  f.write(text.toUtf8());
  return path;
}

// WorldToCamera: rotated about y then x, 0.5 m in front of the world's origin.
CameraPose testPose(double aboutYDeg, double aboutXDeg, const Vec3& translation) {
  const double a = aboutYDeg * std::numbers::pi / 180, b = aboutXDeg * std::numbers::pi / 180;
  Mat3 ry, rx;
  ry << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  rx << 1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b);
  CameraPose p;
  p.rotation = rx * ry;
  p.translation = translation;
  return p;
}

QPoint nearestPixel(const QPointF& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
}

bool isRed(QRgb c) { return qRed(c) > 230 && qGreen(c) < 30 && qBlue(c) < 30; }

// The pixel and its four neighbours: all inside a disc of radius 3 px around a point within 0.71 px of it.
bool discAt(const QImage& image, QPoint p, bool (*colour)(QRgb)) {
  for (const QPoint d : {QPoint(0, 0), QPoint(1, 0), QPoint(-1, 0), QPoint(0, 1), QPoint(0, -1)}) {
    const QPoint q = p + d;
    if (!image.rect().contains(q) || !colour(image.pixel(q))) return false;
  }
  return true;
}

void saveShot(const QImage& image, const QString& name) {
  QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  image.save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/") + name);
}

bool anyLabelSays(const QWidget& w, const QString& text) {
  for (const QLabel* l : w.findChildren<QLabel*>()) {
    if (l->isVisible() && l->text().contains(text)) return true;
  }
  return false;
}

// A foam block 80 × 60 × 40 mm at the world's origin seen from 0.5 m, with a curved path into it, a
// needle along its first part and stress points on a grid: the scene of the screenshot.
ArOverlayScene demoScene() {
  ArOverlayScene s;
  const double hx = 0.04, hy = 0.03;
  s.outline = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  for (int i = 0; i <= 20; ++i) {
    const double t = i / 20.0;
    s.trajectory.push_back({-0.03 + 0.06 * t, 0.01 * std::sin(std::numbers::pi * t), 0.0});
    if (i <= 12) s.needle.push_back({-0.03 + 0.06 * t, 0.012 * std::sin(std::numbers::pi * t), 0.0});
  }
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 7; ++j) {
      const Vec3 p(-hx + 0.01 * i, -hy + 0.01 * j, 0.0);
      s.stressPoints.push_back(p);
      s.stressValues.push_back(1000.0 * std::exp(-((p - Vec3(0.01, 0.0, 0.0)).squaredNorm()) / 4e-4));
    }
  }
  s.stressLow = 0;
  s.stressHigh = 1000;
  return s;
}

}  // namespace

class ArViewTest : public QObject {
  Q_OBJECT
 private slots:
  // vtest.avi: 768 × 576 px at 10 frames/s, as its AVI header says; the pane plays it at that size.
  void playsAVideoFileAtItsOwnSizeAndRate() {
    REQUIRE_OPENCV_DATA(kVtest);
    const auto header = readAviHeader(kVtest);
    QVERIFY(header);
    QCOMPARE(header->width, 768u);  // as OpenCV's documentation and ffprobe describe vtest.avi
    QCOMPARE(header->height, 576u);
    ArCameraPane pane(QStringLiteral("Top"));
    pane.show();
    QVERIFY2(pane.openFile(kVtest), qPrintable(pane.errorText()));
    QCOMPARE(pane.errorText(), QString());
    QCOMPARE(pane.sourceSize(), QSize(int(header->width), int(header->height)));
    QCOMPARE(pane.frameRate(), 1e6 / header->microSecPerFrame);
    QCOMPARE(pane.timerInterval(), int(std::lround(header->microSecPerFrame / 1000.0)));
    QCOMPARE(pane.frameIndex(), 0);  // the first frame shows at once, paused
    QVERIFY(!pane.isPlaying());
    const QImage first = pane.composedImage();
    QCOMPARE(first.size(), QSize(int(header->width), int(header->height)));
    QVERIFY(pane.captionText().contains(QStringLiteral("vtest.avi")));
    QVERIFY(pane.captionText().contains(QStringLiteral("768 × 576 px")));
    QVERIFY(pane.captionText().contains(QStringLiteral("10.0 frames/s")));

    pane.play();
    QVERIFY(pane.isPlaying());
    QTRY_VERIFY_WITH_TIMEOUT(pane.frameIndex() >= 5, 20000);
    pane.pause();
    const int shown = pane.frameIndex();
    QCOMPARE(pane.frameTime(), shown * header->microSecPerFrame * 1e-6);
    QVERIFY(pane.frameText().contains(QStringLiteral("Frame %1").arg(shown + 1)));
    QCOMPARE(pane.composedImage().size(), first.size());
    QVERIFY(pane.composedImage() != first);  // people walk in vtest.avi
    // Paused, it stays on its frame.
    QTest::qWait(300);
    QCOMPARE(pane.frameIndex(), shown);
    // On screen: scaled to fit, its aspect ratio kept, centred on black.
    pane.resize(900, 900);
    QTest::qWait(20);
    const QImage shot = pane.grab().toImage();
    const QRect r = pane.displayedFrameRect();
    QVERIFY(!r.isEmpty());
    QVERIFY(std::abs(r.width() * 576.0 / 768.0 - r.height()) <= 1.0);
    QVERIFY(r.width() >= 850);  // the width limits it: bars above and below
    const QRgb above = shot.pixel(r.center().x(), r.top() - 3),
               below = shot.pixel(r.center().x(), r.bottom() + 3);
    QCOMPARE(qGray(above), 0);
    QCOMPARE(qGray(below), 0);
    const QRgb onScreen = shot.pixel(r.center()), source = pane.composedImage().pixel(384, 288);
    QVERIFY(std::abs(qGray(onScreen) - qGray(source)) < 40);
    // Without a calibration there is a video but no overlay, and the pane says why.
    QVERIFY(!pane.overlayDrawn());
    QVERIFY(pane.overlayNote().contains(QStringLiteral("calibration")));
  }

  // At the end of a file the pane starts again from frame 0 (each file's length from its AVI headers).
  void loopsAtTheEndOfAFile_data() {
    QTest::addColumn<QString>("path");
    QTest::newRow("Megamind.avi") << kMegamind;
    QTest::newRow("vtest.avi") << kVtest;
  }
  void loopsAtTheEndOfAFile() {
    QFETCH(QString, path);
    REQUIRE_OPENCV_DATA(path);
    const auto header = readAviHeader(path);
    QVERIFY(header);
    const int frames = int(header->streamLength);
    QVERIFY(frames > 10);
    ArCameraPane pane(QStringLiteral("Front"));
    QVERIFY2(pane.openFile(path), qPrintable(pane.errorText()));
    qInfo("%s: %d frames in the stream header, %d in the main header, %d as OpenCV reports", qPrintable(path),
          frames, int(header->totalFrames), pane.frameCount());
    QVERIFY(pane.showFrame(3));
    const QImage three = pane.composedImage();
    QVERIFY(pane.showFrame(4));  // the next one: read on, no seek
    QCOMPARE(pane.frameIndex(), 4);
    QVERIFY(pane.composedImage() != three);
    QVERIFY(pane.showFrame(3));  // back: a seek, the same pixels as before
    QCOMPARE(pane.frameIndex(), 3);
    QCOMPARE(pane.composedImage(), three);
    QVERIFY2(pane.showFrame(frames - 2), qPrintable(pane.errorText()));
    QCOMPARE(pane.frameIndex(), frames - 2);
    QVERIFY(pane.step());
    QCOMPARE(pane.frameIndex(), frames - 1);
    QVERIFY2(pane.step(), qPrintable(pane.errorText()));
    QCOMPARE(pane.frameIndex(), 0);
    QCOMPARE(pane.frameTime(), 0.0);
    QVERIFY(pane.step());
    QCOMPARE(pane.frameIndex(), 1);
    // And while playing.
    QVERIFY(pane.showFrame(frames - 3));
    bool wrapped = false;
    connect(&pane, &ArCameraPane::frameShown, &pane,
            [&wrapped](int index) { wrapped = wrapped || index == 0; });
    pane.play();
    QTRY_VERIFY_WITH_TIMEOUT(wrapped, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(pane.frameIndex() >= 1, 20000);
    QVERIFY(pane.isPlaying());
    QCOMPARE(pane.errorText(), QString());
    // No such frame: said, and the pane keeps its frame.
    pane.pause();
    QVERIFY(!pane.showFrame(frames + 1000));
    QVERIFY(pane.errorText().contains(QStringLiteral("cannot seek")));
  }

  // A world point seen through a chosen pose and a pinhole calibration lands where u = fx·X/Z + cx,
  // v = fy·Y/Z + cy (camera coordinates R·x + t) puts it; so does the trajectory between two points.
  void overlayLandsWhereThePinholeModelSays() {
    REQUIRE_OPENCV_DATA(kVtest);
    const Pinhole camera{700.0, 690.0, 380.25, 290.75};
    const QString yml = writeCalibration(QStringLiteral("ar_view_pinhole_768x576.yml"), 768, 576, camera);
    ArCameraPane pane(QStringLiteral("Top"));
    QVERIFY(pane.openFile(kVtest));
    QVERIFY2(pane.loadIntrinsics(yml), qPrintable(pane.errorText()));
    const CameraPose pose = testPose(8.0, -5.0, Vec3(0.01, -0.02, 0.5));
    pane.setPose(pose);
    ArOverlayScene scene;
    scene.stressPoints = {{0.0, 0.0, 0.0}, {0.05, 0.03, 0.01}, {-0.06, -0.04, -0.02}, {0.08, -0.05, 0.0}};
    scene.stressValues = {1.0, 1.0, 1.0, 1.0};
    scene.stressLow = 0.0;
    scene.stressHigh = 1.0;  // all at the top of the scale: red
    scene.trajectory = {{-0.06, 0.06, 0.0}, {0.06, 0.07, 0.0}};
    pane.setOverlay(scene);
    QVERIFY(pane.overlayDrawn());
    QCOMPARE(pane.overlayNote(), QString());
    QVERIFY(pane.captionText().contains(QStringLiteral("pose set")));
    const QImage with = pane.composedImage();
    pane.setLayerVisible(ArLayer::Stress, false);
    pane.setLayerVisible(ArLayer::Trajectory, false);
    const QImage without = pane.composedImage();
    QCOMPARE(pane.frameIndex(), 0);
    for (const Vec3& x : scene.stressPoints) {
      const QPointF expected = project(camera, pose.rotation * x + pose.translation);
      const QPoint p = nearestPixel(expected);
      QVERIFY2(discAt(with, p, isRed),
               qPrintable(QStringLiteral("no red disc at (%1, %2)").arg(p.x()).arg(p.y())));
      QVERIFY(!isRed(without.pixel(p)));  // the video itself is not red there
      // 6 px away the disc (radius 3 px) does not reach: the frame is untouched.
      QCOMPARE(with.pixel(p + QPoint(6, 0)), without.pixel(p + QPoint(6, 0)));
      QCOMPARE(with.pixel(p + QPoint(0, -6)), without.pixel(p + QPoint(0, -6)));
    }
    // The trajectory, orange-yellow (BGR 0, 200, 255): the middle of its projected segment.
    const QPointF a = project(camera, pose.rotation * scene.trajectory[0] + pose.translation);
    const QPointF b = project(camera, pose.rotation * scene.trajectory[1] + pose.translation);
    const QRgb mid = with.pixel(nearestPixel((a + b) / 2));
    QVERIFY2(qRed(mid) > 200 && qGreen(mid) > 140 && qGreen(mid) < 230 && qBlue(mid) < 90,
             qPrintable(QStringLiteral("rgb %1 %2 %3").arg(qRed(mid)).arg(qGreen(mid)).arg(qBlue(mid))));
    // Behind the camera: nothing drawn, nothing broken.
    scene.stressPoints = {{0.0, 0.0, -1.0}};
    pane.setLayerVisible(ArLayer::Stress, true);
    pane.setOverlay(scene);
    QCOMPARE(pane.composedImage(), without);
  }

  // OpenCV's own calibration (640 × 480 px) used for vtest.avi (768 × 576 px, the same 4:3 at 1.2×):
  // scaled, with its distortion, the point lands where OpenCV's model puts it and not where a pinhole would.
  void calibrationWithDistortionIsScaledToTheVideo() {
    REQUIRE_OPENCV_DATA(kVtest);
    REQUIRE_OPENCV_DATA(kLeftIntrinsics);
    ArCameraPane pane(QStringLiteral("Top"));
    QVERIFY(pane.openFile(kVtest));
    QVERIFY2(pane.loadIntrinsics(kLeftIntrinsics), qPrintable(pane.errorText()));
    QVERIFY(
        pane.captionText().contains(QStringLiteral("left_intrinsics.yml (made at 640 × 480 px, scaled)")));
    const double k = 768.0 / 640.0;  // pixel centres at integers: the image spans [−0.5, w − 0.5]
    Pinhole c{kLeftFx * k,
              kLeftFy * k,
              (kLeftCx + 0.5) * k - 0.5,
              (kLeftCy + 0.5) * k - 0.5,
              kLeftDist[0],
              kLeftDist[1],
              kLeftDist[2],
              kLeftDist[3],
              kLeftDist[4]};
    const CameraPose pose = testPose(0.0, 0.0, Vec3(0.0, 0.0, 0.5));
    pane.setPose(pose);
    ArOverlayScene scene;
    scene.stressPoints = {{0.2, 0.15, 0.0}, {-0.15, 0.1, 0.0}, {0.0, 0.0, 0.0}};  // x' = 0.4, y' = 0.3 ...
    scene.stressValues = {5.0, 5.0, 5.0};  // one value: its own range, low = high, drawn blue
    pane.setOverlay(scene);
    QVERIFY(pane.overlayDrawn());
    const QImage with = pane.composedImage();
    pane.setLayerVisible(ArLayer::Stress, false);
    const QImage without = pane.composedImage();
    const auto isBlue = [](QRgb v) { return qBlue(v) > 230 && qRed(v) < 30 && qGreen(v) < 30; };
    Pinhole undistorted = c;
    undistorted.k1 = undistorted.k2 = undistorted.p1 = undistorted.p2 = undistorted.k3 = 0;
    for (const Vec3& x : scene.stressPoints) {
      const Vec3 xc = pose.rotation * x + pose.translation;
      const QPoint p = nearestPixel(project(c, xc));
      QVERIFY2(discAt(with, p, +isBlue),
               qPrintable(QStringLiteral("no blue disc at (%1, %2)").arg(p.x()).arg(p.y())));
      const QPoint q = nearestPixel(project(undistorted, xc));
      if ((q - p).manhattanLength() > 8) QCOMPARE(with.pixel(q), without.pixel(q));
    }
    // The first point is far off-axis: distortion moves it by more than the disc.
    const Vec3 far = pose.rotation * scene.stressPoints[0] + pose.translation;
    QVERIFY((project(c, far) - project(undistorted, far)).manhattanLength() > 10);
  }

  // Megamind.avi is 720 × 528 px: not the calibration's 4:3, so no overlay, and the pane says why.
  void calibrationOfAnotherAspectRatioIsNotUsed() {
    REQUIRE_OPENCV_DATA(kMegamind);
    REQUIRE_OPENCV_DATA(kLeftIntrinsics);
    const auto header = readAviHeader(kMegamind);
    QVERIFY(header);
    ArCameraPane pane(QStringLiteral("Front"));
    pane.show();
    QVERIFY(pane.openFile(kMegamind));
    QCOMPARE(pane.composedImage().size(), QSize(int(header->width), int(header->height)));
    QVERIFY(pane.loadIntrinsics(kLeftIntrinsics));
    pane.setPose(testPose(0, 0, Vec3(0, 0, 0.5)));
    QVERIFY(!pane.overlayDrawn());
    QVERIFY(!pane.effectiveIntrinsics());
    QCOMPARE(pane.overlayNote(),
             QStringLiteral("No overlay: the calibration is for 640 × 480 px, the video is %1 × %2 px.")
                 .arg(header->width)
                 .arg(header->height));
    QVERIFY(anyLabelSays(pane, QStringLiteral("the calibration is for 640 × 480 px")));
  }

  // The pose from six markers whose pixels the pinhole model gives: the true pose back, RMS 0 px shown.
  void poseFromMarkersShowsItsReprojectionError() {
    REQUIRE_OPENCV_DATA(kVtest);
    const Pinhole camera{650.0, 650.0, 383.5, 287.5};
    const QString yml = writeCalibration(QStringLiteral("ar_view_markers_768x576.yml"), 768, 576, camera);
    ArCameraPane pane(QStringLiteral("Front"));
    pane.show();
    QVERIFY(pane.openFile(kVtest));
    // Before a calibration: refused, said.
    const std::vector<Vec3> world = {{-0.04, -0.03, 0.0}, {0.04, -0.03, 0.0}, {0.04, 0.03, 0.0},
                                     {-0.04, 0.03, 0.0},  {0.0, 0.0, 0.04},   {0.02, -0.01, 0.04}};
    const CameraPose truth = testPose(-12.0, 20.0, Vec3(-0.01, 0.015, 0.45));
    std::vector<Vec2> pixels;
    for (const Vec3& x : world) {
      const QPointF p = project(camera, truth.rotation * x + truth.translation);
      pixels.emplace_back(p.x(), p.y());
    }
    QVERIFY(!pane.estimatePose(world, pixels));
    QVERIFY(pane.errorText().contains(QStringLiteral("calibration first")));
    // With it: estimated at once from the markers kept.
    QVERIFY(pane.loadIntrinsics(yml));
    QVERIFY2(pane.poseEstimate(), qPrintable(pane.errorText()));
    QCOMPARE(pane.errorText(), QString());
    QVERIFY(pane.poseEstimate()->rmsError < 1e-3);
    QVERIFY((pane.pose()->rotation - truth.rotation).norm() < 1e-6);
    QVERIFY((pane.pose()->translation - truth.translation).norm() < 1e-6);
    QVERIFY2(pane.captionText().contains(QStringLiteral("pose from 6 markers: RMS 0.00 px (max 0.00 px)")),
             qPrintable(pane.captionText()));
    QVERIFY(anyLabelSays(pane, QStringLiteral("RMS 0.00 px")));
    // One marker 3 px off: a reprojection error now, its RMS below the 3 px / √6 an exact fit of the
    // others would leave (the fit spreads it), and above 0.
    pixels[4] += Vec2(3.0, 0.0);
    QVERIFY(pane.estimatePose(world, pixels));
    QVERIFY(pane.poseEstimate()->rmsError > 0.05);
    QVERIFY(pane.poseEstimate()->rmsError <= 3.0 / std::sqrt(6.0) + 1e-9);
    QVERIFY(pane.captionText().contains(
        QStringLiteral("RMS %1 px").arg(pane.poseEstimate()->rmsError, 0, 'f', 2)));
    // Too few markers: refused, said, and no pose left from before.
    QVERIFY(!pane.estimatePose({world.begin(), world.begin() + 3}, {pixels.begin(), pixels.begin() + 3}));
    QVERIFY(pane.errorText().contains(QStringLiteral("at least 4")));
    QVERIFY(!pane.pose());
    QVERIFY(!pane.overlayDrawn());
  }

  // The same markers from a text file (mm, px), as the pane's "Pose from markers…" reads it.
  void poseFromAMarkerFile() {
    REQUIRE_OPENCV_DATA(kVtest);
    const Pinhole camera{650.0, 650.0, 383.5, 287.5};
    const QString yml = writeCalibration(QStringLiteral("ar_view_markerfile_768x576.yml"), 768, 576, camera);
    ArCameraPane pane(QStringLiteral("Top"));
    QVERIFY(pane.openFile(kVtest));
    QVERIFY(pane.loadIntrinsics(yml));
    const std::vector<Vec3> world = {{-0.04, -0.03, 0.0}, {0.04, -0.03, 0.0}, {0.04, 0.03, 0.0},
                                     {-0.04, 0.03, 0.0},  {0.0, 0.0, 0.04},   {0.02, -0.01, 0.04}};
    const CameraPose truth = testPose(8.0, -15.0, Vec3(0.01, -0.02, 0.40));
    const QString path = QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/ar_view_markers.txt");
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Text));
      QTextStream out(&f);
      out << "# x y z (mm)  u v (px)\n";
      out.setRealNumberPrecision(12);
      for (const Vec3& x : world) {
        const QPointF p = project(camera, truth.rotation * x + truth.translation);
        out << x.x() * 1e3 << ", " << x.y() * 1e3 << ", " << x.z() * 1e3 << "; " << p.x() << " " << p.y() << "\n";
      }
    }
    QVERIFY2(pane.loadMarkerCorrespondences(path), qPrintable(pane.errorText()));
    QVERIFY((pane.pose()->rotation - truth.rotation).norm() < 1e-6);
    QVERIFY((pane.pose()->translation - truth.translation).norm() < 1e-6);
    QVERIFY(pane.captionText().contains(QStringLiteral("pose from 6 markers")));
    // A bad line is named, and no pose is made up.
    const QString bad = QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/ar_view_markers_bad.txt");
    {
      QFile f(bad);
      QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Text));
      f.write("1 2 3 4 5\n\n1 2 three 4 5\n");
    }
    QVERIFY(!pane.loadMarkerCorrespondences(bad));
    QVERIFY2(pane.errorText().contains(QStringLiteral("line 3")), qPrintable(pane.errorText()));
    QVERIFY(!pane.loadMarkerCorrespondences(QStringLiteral("/nonexistent/markers.txt")));
    QVERIFY(pane.errorText().contains(QStringLiteral("cannot read")));
  }

  // Files that are missing or not videos or calibrations: said in the pane, no crash, and it recovers.
  void badFilesAreShownInWords() {
    ArCameraPane pane(QStringLiteral("Top"));
    pane.show();
    const QString missing = QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/no_such_video.avi");
    QFile::remove(missing);
    QVERIFY(!pane.openFile(missing));
    QVERIFY(!pane.hasSource());
    QVERIFY(pane.errorText().contains(QStringLiteral("no_such_video.avi': no such file")));
    QVERIFY(anyLabelSays(pane, QStringLiteral("no such file")));
    QVERIFY(pane.composedImage().isNull());
    QCOMPARE(pane.frameIndex(), -1);
    QVERIFY(!pane.step());
    pane.play();
    QVERIFY(!pane.isPlaying());

    QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
    const QString junk = QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/junk_video.avi");
    {
      QFile f(junk);
      QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
      f.write(QByteArray(20000, 'j'));
    }
    QVERIFY(!pane.openFile(junk));
    QVERIFY2(pane.errorText().contains(QStringLiteral("junk_video.avi': not a video")),
             qPrintable(pane.errorText()));
    QVERIFY(!pane.loadIntrinsics(junk));
    QVERIFY(pane.errorText().contains(QStringLiteral("camera calibration")));
    QVERIFY(!pane.intrinsics());

    // No camera with that index (a negative one never; 63 not on a test machine): said, never a crash.
    QVERIFY(!pane.openCamera(-1));
    QVERIFY(pane.errorText().contains(QStringLiteral("camera -1")));
    if (!pane.openCamera(63))
      QVERIFY2(pane.errorText().contains(QStringLiteral("camera 63")), qPrintable(pane.errorText()));
    pane.closeSource();
    QVERIFY(!pane.openFile(missing));
    pane.resize(640, 480);
    QTest::qWait(20);
    saveShot(pane.grab().toImage(), QStringLiteral("ar_view_error.png"));

    REQUIRE_OPENCV_DATA(kVtest);
    QVERIFY(pane.openFile(kVtest));
    QVERIFY(!pane.errorText().contains(QStringLiteral("no_such_video.avi")));
    QCOMPARE(pane.frameIndex(), 0);
    QVERIFY(!anyLabelSays(pane, QStringLiteral("no such file")));
  }

  // Top and front at once, each at its own rate, with the scene over both and the layers switched for both.
  void bothCamerasPlayAtOnce() {
    REQUIRE_OPENCV_DATA(kVtest);
    REQUIRE_OPENCV_DATA(kMegamind);
    const auto top = readAviHeader(kVtest), front = readAviHeader(kMegamind);
    QVERIFY(top && front);
    ArCameraView view;
    view.resize(1500, 700);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(view.top()->openFile(kVtest));
    QVERIFY(view.front()->openFile(kMegamind));
    const Pinhole topCamera{900.0, 900.0, 383.5, 287.5}, frontCamera{800.0, 800.0, 359.5, 263.5};
    QVERIFY(
        view.top()->loadIntrinsics(writeCalibration(QStringLiteral("ar_view_top.yml"), 768, 576, topCamera)));
    QVERIFY(view.front()->loadIntrinsics(
        writeCalibration(QStringLiteral("ar_view_front.yml"), 720, 528, frontCamera)));
    view.top()->setPose(testPose(0, 0, Vec3(0, 0, 0.5)));
    view.front()->setPose(testPose(15.0, -35.0, Vec3(0.0, 0.0, 0.45)));
    view.setOverlay(demoScene());
    QVERIFY(view.top()->overlayDrawn() && view.front()->overlayDrawn());
    view.play();
    QVERIFY(view.top()->isPlaying() && view.front()->isPlaying());
    QCOMPARE(view.top()->timerInterval(), int(std::lround(top->microSecPerFrame / 1000.0)));
    QCOMPARE(view.front()->timerInterval(), int(std::lround(front->microSecPerFrame / 1000.0)));
    QTRY_VERIFY_WITH_TIMEOUT(view.top()->frameIndex() >= 4 && view.front()->frameIndex() >= 4, 20000);
    view.pause();
    QVERIFY(!view.top()->isPlaying() && !view.front()->isPlaying());
    QCOMPARE(view.top()->composedImage().size(), QSize(int(top->width), int(top->height)));
    QCOMPARE(view.front()->composedImage().size(), QSize(int(front->width), int(front->height)));
    QCOMPARE(view.top()->errorText(), QString());
    QCOMPARE(view.front()->errorText(), QString());
    // The world origin through the top camera (identity rotation, 0.5 m): the principal point, where the
    // stress grid has a point, coloured by its value (here in the upper half: towards red).
    const QRgb centre = view.top()->composedImage().pixel(nearestPixel({topCamera.cx, topCamera.cy}));
    QVERIFY2(
        qRed(centre) > 100 && qBlue(centre) < 30,
        qPrintable(QStringLiteral("rgb %1 %2 %3").arg(qRed(centre)).arg(qGreen(centre)).arg(qBlue(centre))));
    QTest::qWait(50);
    saveShot(view.grab().toImage(), QStringLiteral("ar_view.png"));

    // The check boxes switch a layer in both panes.
    view.layerCheckBox(ArLayer::Stress)->setChecked(false);
    QVERIFY(!view.top()->layerVisible(ArLayer::Stress) && !view.front()->layerVisible(ArLayer::Stress));
    QVERIFY(!view.layerVisible(ArLayer::Stress));
    QVERIFY(view.top()->composedImage().pixel(nearestPixel({topCamera.cx, topCamera.cy})) != centre);
    view.layerCheckBox(ArLayer::Stress)->setChecked(true);
    QCOMPARE(view.top()->composedImage().pixel(nearestPixel({topCamera.cx, topCamera.cy})), centre);
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  ArViewTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "ar_view_test.moc"
