// SliceView on the demo phantom, under Xvfb: what each orientation shows is checked against the phantom's
// ground truth and the volume's geometry (origin, spacing, size), never against the view's own mapping.
#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>
#include <cmath>
#include <memory>

#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/ui/slice_view.hpp"
#include "phantom_fixture.hpp"

using needlesteer::io::LabelImage;
using needlesteer::io::Phantom;
using needlesteer::io::Volume;
using needlesteer::ui::SliceOrientation;
using needlesteer::ui::SliceView;
using needlesteer::ui::test::saveFrame;
using needlesteer::ui::test::vec;

Q_DECLARE_METATYPE(Eigen::Vector3d)

namespace {

struct Data {
  const Phantom& phantom = needlesteer::ui::test::phantom();
  std::shared_ptr<const Volume> volume;
  std::shared_ptr<const LabelImage> labels;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    out.volume = std::make_shared<Volume>(out.phantom.volume);
    auto segmentation = needlesteer::io::segment(out.phantom.volume);
    if (segmentation) out.labels = std::make_shared<LabelImage>(segmentation.value().labels);
    return out;
  }();
  return d;
}

// The volume's field of view along world axis a: from the first voxel's face to the last one's (mm).
// The phantom's direction is the identity, so index axis a is world axis a.
double fovLow(const Volume& v, int a) { return v.origin[a] - v.spacing[a] / 2; }
double fovSize(const Volume& v, int a) { return v.size[a] * v.spacing[a]; }

// Screen axes per orientation, as the radiological convention defines them: (world axis, flipped?).
struct ScreenAxes {
  int right, down;
  bool downFlipped;  // true when screen-down is −axis (superior up)
  int normal;
};
ScreenAxes screenAxes(SliceOrientation o) {
  switch (o) {
    case SliceOrientation::Axial: return {0, 1, false, 2};
    case SliceOrientation::Coronal: return {0, 2, true, 1};
    case SliceOrientation::Sagittal: return {1, 2, true, 0};
  }
  return {};
}

// Where an LPS point lands in the widget, from the volume geometry and the drawn rectangle only.
QPointF expectedWidgetPosition(const SliceView& view, const Volume& v, const Eigen::Vector3d& p) {
  const ScreenAxes s = screenAxes(view.orientation());
  const QRectF r = view.sliceRect();
  const double fx = (p[s.right] - fovLow(v, s.right)) / fovSize(v, s.right);
  double fy = (p[s.down] - fovLow(v, s.down)) / fovSize(v, s.down);
  if (s.downFlipped) fy = 1.0 - fy;
  return {r.left() + fx * r.width(), r.top() + fy * r.height()};
}

Eigen::Vector3d expectedLps(const SliceView& view, const Volume& v, const QPointF& w, double normalCoordinate) {
  const ScreenAxes s = screenAxes(view.orientation());
  const QRectF r = view.sliceRect();
  Eigen::Vector3d p;
  p[s.right] = fovLow(v, s.right) + (w.x() - r.left()) / r.width() * fovSize(v, s.right);
  double fy = (w.y() - r.top()) / r.height();
  if (s.downFlipped) fy = 1.0 - fy;
  p[s.down] = fovLow(v, s.down) + fy * fovSize(v, s.down);
  p[s.normal] = normalCoordinate;
  return p;
}

// A coordinate along `axis` inside the foam, as far as possible from every marker (so the slice misses them).
double awayFromMarkers(const Phantom& ph, int axis) {
  double best = 0, bestDistance = -1;
  for (double c = ph.truth.foamMin[axis] + 1; c <= ph.truth.foamMax[axis] - 1; c += 0.25) {
    double d = 1e9;
    for (const auto& m : ph.truth.markerCentres) d = std::min(d, std::abs(m[axis] - c));
    if (d > bestDistance) bestDistance = d, best = c;
  }
  return best;
}

bool isCyan(QRgb c) { return qRed(c) < 60 && qGreen(c) > 200 && qBlue(c) > 200; }

}  // namespace

class SliceViewTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    qRegisterMetaType<Eigen::Vector3d>();
    QVERIFY(data().volume && !data().volume->empty());
    QVERIFY2(data().labels, "segmentation of the phantom failed");
  }

  void foamCoversTheExpectedFraction_data() {
    QTest::addColumn<int>("orientation");
    QTest::newRow("axial") << int(SliceOrientation::Axial);
    QTest::newRow("coronal") << int(SliceOrientation::Coronal);
    QTest::newRow("sagittal") << int(SliceOrientation::Sagittal);
  }
  void foamCoversTheExpectedFraction() {
    QFETCH(int, orientation);
    const auto o = static_cast<SliceOrientation>(orientation);
    const Data& d = data();
    const Volume& v = *d.volume;
    const auto& t = d.phantom.truth;
    SliceView view(o);
    view.resize(560, 420);
    view.setVolume(d.volume);
    QCOMPARE(view.window(), SliceView::kDefaultWindow);
    view.setCrosshairVisible(false);
    // A cut through the foam's middle that misses the markers on its top face.
    Eigen::Vector3d cut = (vec(t.foamMin) + vec(t.foamMax)) / 2;
    const ScreenAxes s = screenAxes(o);
    if (o != SliceOrientation::Axial) cut[s.normal] = awayFromMarkers(d.phantom, s.normal);
    view.setCursor(cut);
    // Air −1000 → 32, foam −850 → 223 (σ = 20 HU noise is 25 grey levels): 128 splits them.
    view.setWindowLevel(200, -925);
    const QImage frame = view.grabFrame();
    saveFrame(frame, QStringLiteral("slice_view_fraction_%1.png").arg(QTest::currentDataTag()));

    // The drawn rectangle has the field of view's aspect ratio.
    const QRectF r = view.sliceRect();
    QVERIFY(r.width() > 200);
    QVERIFY2(std::abs(r.width() / r.height() - fovSize(v, s.right) / fovSize(v, s.down)) < 0.01,
             qPrintable(QString("%1 x %2").arg(r.width()).arg(r.height())));

    long foam = 0, total = 0;
    for (int y = int(std::ceil(r.top())); y < int(r.bottom()); ++y)
      for (int x = int(std::ceil(r.left())); x < int(r.right()); ++x, ++total)
        if (qRed(frame.pixel(x, y)) > 128) ++foam;
    // Ground truth: the foam's cross-section over the field of view (everything inside the foam —
    // thread, obstacle — is at least as dense, so it counts as foam).
    const double expected = (t.foamMax[s.right] - t.foamMin[s.right]) * (t.foamMax[s.down] - t.foamMin[s.down]) /
                            (fovSize(v, s.right) * fovSize(v, s.down));
    const double measured = double(foam) / double(total);
    qInfo("foam fraction %.4f, expected %.4f", measured, expected);
    QVERIFY2(std::abs(measured - expected) < 0.01,
             qPrintable(QString("foam fraction %1, expected %2").arg(measured).arg(expected)));
    // And the foam is where the truth puts it: its centre is foam-grey, a corner of the field of view air.
    const QPointF centre = expectedWidgetPosition(view, v, cut);
    QVERIFY(qRed(frame.pixel(centre.toPoint())) > 128);
    QVERIFY(qRed(frame.pixel(QPoint(int(r.left()) + 2, int(r.top()) + 2))) < 80);

    // A picture with the default window and the labels, to look at.
    view.setWindowLevel(SliceView::kDefaultWindow, SliceView::kDefaultLevel);
    view.setLabels(d.labels);
    view.setCrosshairVisible(true);
    saveFrame(view.grabFrame(), QStringLiteral("slice_view_labels_%1.png").arg(QTest::currentDataTag()));
  }

  void labelOverlayColoursTheThread() {
    const Data& d = data();
    SliceView view(SliceOrientation::Axial);
    view.resize(560, 420);
    view.setVolume(d.volume);
    view.setCrosshairVisible(false);
    const auto& line = d.phantom.truth.threadCenterline;
    const Eigen::Vector3d onThread = vec(line[line.size() / 2]);
    view.setCursor(onThread);
    const Eigen::Vector3d foamOnly(20.0, 50.0, onThread.z());  // far from thread and obstacle
    const QPointF threadPx = expectedWidgetPosition(view, *d.volume, onThread);
    const QPointF foamPx = expectedWidgetPosition(view, *d.volume, foamOnly);
    const auto redDominant = [](QRgb c) { return qRed(c) > qGreen(c) + 60 && qRed(c) > qBlue(c) + 60; };
    const auto countRedNear = [&](const QImage& img, const QPointF& p) {
      int n = 0;
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx) n += redDominant(img.pixel(p.toPoint() + QPoint(dx, dy)));
      return n;
    };
    const QImage plain = view.grabFrame();
    QCOMPARE(countRedNear(plain, threadPx), 0);
    const QRgb foamPlain = plain.pixel(foamPx.toPoint());
    QCOMPARE(qRed(foamPlain), qBlue(foamPlain));  // grey

    view.setLabels(d.labels);
    view.setLabelOpacity(0.6);
    const QImage overlaid = view.grabFrame();
    saveFrame(overlaid, QStringLiteral("slice_view_thread_overlay.png"));
    QVERIFY2(countRedNear(overlaid, threadPx) > 0, "no thread colour where the truth puts the thread");
    // The foam gets its amber tint (red and green above blue), the corner (air) stays as it was.
    const QRgb foamTinted = overlaid.pixel(foamPx.toPoint());
    QVERIFY(qRed(foamTinted) > qBlue(foamTinted) + 40 && qGreen(foamTinted) > qBlue(foamTinted) + 40);
    const QPoint corner = view.sliceRect().topLeft().toPoint() + QPoint(3, 3);
    QCOMPARE(overlaid.pixel(corner), plain.pixel(corner));

    view.setLabels(nullptr);
    QCOMPARE(view.grabFrame(), plain);
  }

  void crosshairFollowsTheCursor() {
    const Data& d = data();
    const Volume& v = *d.volume;
    SliceView view(SliceOrientation::Coronal);
    view.resize(560, 420);
    view.setVolume(d.volume);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(30.0, 20.0, 4.0), Eigen::Vector3d(95.0, 41.0, 8.0)}) {
      view.setCursor(p);
      QCOMPARE(view.cursor(), p);
      // Coronal slices advance along +y, one per voxel row j.
      QCOMPARE(view.sliceIndex(), int(std::lround((p.y() - v.origin[1]) / v.spacing[1])));
      const QImage frame = view.grabFrame();
      const QRectF r = view.sliceRect();
      const QPointF expected = expectedWidgetPosition(view, v, p);
      // The vertical line crosses the top row of the slice at the cursor's x; the horizontal one the left column.
      std::vector<int> columns, rows;
      for (int x = int(r.left()) + 1; x < int(r.right()); ++x)
        if (isCyan(frame.pixel(x, int(r.top()) + 2))) columns.push_back(x);
      for (int y = int(r.top()) + 1; y < int(r.bottom()); ++y)
        if (isCyan(frame.pixel(int(r.left()) + 2, y))) rows.push_back(y);
      QCOMPARE(int(columns.size()), 1);
      QCOMPARE(int(rows.size()), 1);
      QVERIFY2(std::abs(columns[0] - expected.x()) <= 1.0, qPrintable(QString("%1 vs %2").arg(columns[0]).arg(expected.x())));
      QVERIFY2(std::abs(rows[0] - expected.y()) <= 1.0, qPrintable(QString("%1 vs %2").arg(rows[0]).arg(expected.y())));
    }
  }

  void scrollingStaysWithinTheVolume_data() {
    QTest::addColumn<int>("orientation");
    QTest::addColumn<int>("axis");
    QTest::newRow("axial") << int(SliceOrientation::Axial) << 2;
    QTest::newRow("coronal") << int(SliceOrientation::Coronal) << 1;
    QTest::newRow("sagittal") << int(SliceOrientation::Sagittal) << 0;
  }
  void scrollingStaysWithinTheVolume() {
    QFETCH(int, orientation);
    QFETCH(int, axis);
    const Volume& v = *data().volume;
    SliceView view(static_cast<SliceOrientation>(orientation));
    view.resize(400, 300);
    view.setVolume(data().volume);
    QCOMPARE(view.sliceCount(), v.size[axis]);
    QCOMPARE(view.sliceIndex(), int(std::lround((v.size[axis] - 1) / 2.0)));
    QSignalSpy moved(&view, &SliceView::cursorMoved);
    const auto wheel = [&](int notches) {
      QWheelEvent event(QPointF(200, 150), QPointF(200, 150), QPoint(), QPoint(0, 120 * notches), Qt::NoButton,
                        Qt::NoModifier, Qt::NoScrollPhase, false);
      QApplication::sendEvent(&view, &event);
    };
    const int start = view.sliceIndex();
    wheel(1);
    QCOMPARE(view.sliceIndex(), start + 1);
    QCOMPARE(moved.count(), 1);
    // The cursor moved onto the slice: voxel layer start + 1 along the axis.
    QVERIFY(std::abs(view.cursor()[axis] - (v.origin[axis] + (start + 1) * v.spacing[axis])) < 1e-9);
    wheel(-3);
    QCOMPARE(view.sliceIndex(), start - 2);
    QTest::keyClick(&view, Qt::Key_PageUp);
    QCOMPARE(view.sliceIndex(), start - 1);
    QTest::keyClick(&view, Qt::Key_PageDown);
    QCOMPARE(view.sliceIndex(), start - 2);
    wheel(10 * v.size[axis]);
    QCOMPARE(view.sliceIndex(), v.size[axis] - 1);
    wheel(-10 * v.size[axis]);
    QCOMPARE(view.sliceIndex(), 0);
    view.setSliceIndex(-5);
    QCOMPARE(view.sliceIndex(), 0);
    view.setSliceIndex(v.size[axis] + 5);
    QCOMPARE(view.sliceIndex(), v.size[axis] - 1);
  }

  void windowLevelFollowsTheLinearFormula() {
    const Data& d = data();
    const Volume& v = *d.volume;
    SliceView view(SliceOrientation::Axial);
    view.resize(560, 420);
    view.setVolume(d.volume);
    view.setCrosshairVisible(false);
    // A foam voxel: its centre, from the volume geometry.
    const int i = int(std::lround((25.0 - v.origin[0]) / v.spacing[0]));
    const int j = int(std::lround((12.0 - v.origin[1]) / v.spacing[1]));
    const int k = int(std::lround((3.0 - v.origin[2]) / v.spacing[2]));
    const Eigen::Vector3d centre(v.origin[0] + i * v.spacing[0], v.origin[1] + j * v.spacing[1], v.origin[2] + k * v.spacing[2]);
    const double hu = v.at(i, j, k);
    QVERIFY2(hu > -950 && hu < -750, qPrintable(QString::number(hu)));  // foam, as the phantom says
    view.setCursor(centre);
    QCOMPARE(view.sliceIndex(), k);
    const QPoint px = expectedWidgetPosition(view, v, centre).toPoint();
    for (const auto& [window, level] : {std::pair{400.0, -850.0}, {100.0, -900.0}, {2000.0, 0.0}, {50.0, -700.0}}) {
      view.setWindowLevel(window, level);
      QCOMPARE(view.window(), window);
      QCOMPARE(view.level(), level);
      const double t = std::clamp((hu - (level - window / 2)) / window, 0.0, 1.0);
      const int expected = int(std::lround(255 * t));
      const QRgb c = view.grabFrame().pixel(px);
      QVERIFY2(std::abs(qRed(c) - expected) <= 1 && qRed(c) == qGreen(c) && qGreen(c) == qBlue(c),
               qPrintable(QString("W %1 L %2: grey %3, expected %4").arg(window).arg(level).arg(qRed(c)).arg(expected)));
    }
    // Right-drag to the right widens the window, and says so.
    QSignalSpy changed(&view, &SliceView::windowLevelChanged);
    view.setWindowLevel(400, -850);
    const QPoint start(280, 210);
    QMouseEvent press(QEvent::MouseButtonPress, start, Qt::RightButton, Qt::RightButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &press);
    QMouseEvent move(QEvent::MouseMove, start + QPoint(50, 0), Qt::NoButton, Qt::RightButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
    QMouseEvent release(QEvent::MouseButtonRelease, start + QPoint(50, 0), Qt::RightButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &release);
    QCOMPARE(changed.count(), 1);
    QVERIFY(view.window() > 400);
    QCOMPARE(changed.first().at(0).toDouble(), view.window());
  }

  void clicksMapToLps_data() {
    QTest::addColumn<int>("orientation");
    QTest::newRow("axial") << int(SliceOrientation::Axial);
    QTest::newRow("coronal") << int(SliceOrientation::Coronal);
    QTest::newRow("sagittal") << int(SliceOrientation::Sagittal);
  }
  void clicksMapToLps() {
    QFETCH(int, orientation);
    const auto o = static_cast<SliceOrientation>(orientation);
    const Volume& v = *data().volume;
    SliceView view(o);
    view.resize(560, 420);
    view.setVolume(data().volume);
    // Clicks land on the slice shown: voxel layer sliceIndex() along the normal axis.
    const int normalAxis = screenAxes(o).normal;
    const double normal = v.origin[normalAxis] + view.sliceIndex() * v.spacing[normalAxis];
    const QRectF r = view.sliceRect();
    const QPoint click = (r.topLeft() + QPointF(0.3 * r.width(), 0.7 * r.height())).toPoint();
    const Eigen::Vector3d expected = expectedLps(view, v, click, normal);

    QSignalSpy moved(&view, &SliceView::cursorMoved);
    QSignalSpy clicked(&view, &SliceView::pointClicked);
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, click);
    QCOMPARE(moved.count(), 1);
    QCOMPARE(clicked.count(), 0);
    const auto got = moved.first().at(0).value<Eigen::Vector3d>();
    QVERIFY2((got - expected).norm() < 1e-6,
             qPrintable(QString("(%1, %2, %3) vs (%4, %5, %6)").arg(got.x()).arg(got.y()).arg(got.z())
                            .arg(expected.x()).arg(expected.y()).arg(expected.z())));
    QVERIFY((view.cursor() - expected).norm() < 1e-6);

    view.setPlacementEnabled(true);
    const QPoint second = (r.topLeft() + QPointF(0.8 * r.width(), 0.25 * r.height())).toPoint();
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, second);
    QCOMPARE(moved.count(), 1);
    QCOMPARE(clicked.count(), 1);
    QVERIFY((clicked.first().at(0).value<Eigen::Vector3d>() - expectedLps(view, v, second, normal)).norm() < 1e-6);
    QVERIFY((view.cursor() - expected).norm() < 1e-6);  // placement leaves the cursor alone
  }

  void zoomKeepsThePointUnderTheMouse() {
    const Volume& v = *data().volume;
    SliceView view(SliceOrientation::Axial);
    view.resize(560, 420);
    view.setVolume(data().volume);
    const double pxPerMm = view.sliceRect().width() / fovSize(v, 0);
    const QPointF mouse(200, 180);
    const auto before = view.widgetToLps(mouse);
    QVERIFY(before.has_value());
    QWheelEvent event(mouse, mouse, QPoint(), QPoint(0, 2 * 120), Qt::NoButton, Qt::ControlModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&view, &event);
    QVERIFY(std::abs(view.zoom() - 1.5625) < 1e-12);  // 1.25² for two notches
    QCOMPARE(view.sliceIndex(), int(std::lround((v.size[2] - 1) / 2.0)));  // Ctrl + wheel does not scroll
    QVERIFY(std::abs(view.sliceRect().width() / fovSize(v, 0) - 1.5625 * pxPerMm) < 1e-9);
    QVERIFY((*view.widgetToLps(mouse) - *before).norm() < 1e-9);
    // Clicks still map by the volume geometry through the zoomed rectangle.
    QSignalSpy moved(&view, &SliceView::cursorMoved);
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, QPoint(300, 250));
    QCOMPARE(moved.count(), 1);
    const double normal = v.origin[2] + view.sliceIndex() * v.spacing[2];
    QVERIFY((moved.first().at(0).value<Eigen::Vector3d>() - expectedLps(view, v, QPointF(300, 250), normal)).norm() < 1e-6);
    // A middle drag pans by the drag.
    const QRectF zoomed = view.sliceRect();
    QTest::mousePress(&view, Qt::MiddleButton, Qt::NoModifier, QPoint(300, 250));
    QMouseEvent drag(QEvent::MouseMove, QPoint(330, 240), Qt::NoButton, Qt::MiddleButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &drag);
    QTest::mouseRelease(&view, Qt::MiddleButton, Qt::NoModifier, QPoint(330, 240));
    QVERIFY(std::abs(view.sliceRect().left() - zoomed.left() - 30) < 1e-9);
    QVERIFY(std::abs(view.sliceRect().top() - zoomed.top() + 10) < 1e-9);
    saveFrame(view.grabFrame(), QStringLiteral("slice_view_zoomed.png"));
    QTest::keyClick(&view, Qt::Key_Home);
    QCOMPARE(view.zoom(), 1.0);
    QVERIFY(std::abs(view.sliceRect().width() / fovSize(v, 0) - pxPerMm) < 1e-9);
  }

  void rotatedVolumesAreShownInLps() {
    // Index axis i along +y (posterior), j along −x (right), k along +z: a volume scanned lying sideways.
    auto rotated = std::make_shared<Volume>();
    rotated->size = {20, 12, 6};
    rotated->spacing = {0.5, 0.8, 2.0};
    rotated->origin = {10.0, -4.0, 3.0};
    rotated->direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    rotated->voxels.assign(20 * 12 * 6, needlesteer::io::kAirHu);
    rotated->at(15, 3, 2) = 2000;  // one bright voxel
    const auto world = rotated->indexToPhysical({15, 3, 2});
    const Eigen::Vector3d bright(world[0], world[1], world[2]);
    QVERIFY(std::abs(bright.x() - (10.0 - 3 * 0.8)) < 1e-12 && std::abs(bright.y() - (-4.0 + 15 * 0.5)) < 1e-12);
    SliceView view(SliceOrientation::Axial);
    view.resize(500, 400);
    view.setVolume(rotated);
    view.setCrosshairVisible(false);
    view.setCursor(bright);
    QCOMPARE(view.sliceCount(), 6);
    QCOMPARE(view.sliceIndex(), 2);
    // The world field of view, from the geometry: voxel centres' x run from 10 − 11 · 0.8 to 10 (axis j),
    // y from −4 to −4 + 19 · 0.5 (axis i); the cells reach half a voxel further.
    const double xLow = 10.0 - 11 * 0.8 - 0.4, xSize = 12 * 0.8, yLow = -4.0 - 0.25, ySize = 20 * 0.5;
    const QRectF r = view.sliceRect();
    QVERIFY(std::abs(r.width() / r.height() - xSize / ySize) < 0.01);
    const QPointF at(r.left() + (bright.x() - xLow) / xSize * r.width(), r.top() + (bright.y() - yLow) / ySize * r.height());
    const QImage frame = view.grabFrame();
    QCOMPARE(qRed(frame.pixel(at.toPoint())), 255);
    // Exactly one voxel's cell is bright: its area over the field of view's.
    long brightPixels = 0, total = 0;
    for (int y = int(std::ceil(r.top())); y < int(r.bottom()); ++y)
      for (int x = int(std::ceil(r.left())); x < int(r.right()); ++x, ++total) brightPixels += qRed(frame.pixel(x, y)) == 255;
    const double expected = (0.8 * 0.5) / (xSize * ySize);
    QVERIFY2(std::abs(double(brightPixels) / double(total) - expected) < 0.3 * expected,
             qPrintable(QString("%1 vs %2").arg(double(brightPixels) / double(total)).arg(expected)));
  }

  void controlPointsAreDragged() {
    const Volume& v = *data().volume;
    SliceView view(SliceOrientation::Axial);
    view.resize(560, 420);
    view.setVolume(data().volume);
    view.setPlacementEnabled(true);
    const Eigen::Vector3d point(40.0, 30.0, view.cursor().z());
    view.setControlPoints({Eigen::Vector3d(100, 10, point.z()), point}, 1);
    view.setTrajectory({Eigen::Vector3d(0, 30, 5), point, Eigen::Vector3d(100, 10, 5)});
    saveFrame(view.grabFrame(), QStringLiteral("slice_view_plan.png"));
    QSignalSpy dragged(&view, &SliceView::controlPointDragged);
    QSignalSpy clicked(&view, &SliceView::pointClicked);
    const QPoint start = expectedWidgetPosition(view, v, point).toPoint() + QPoint(2, -1);  // near, not on it
    const QPoint end = start + QPoint(40, 25);
    QTest::mousePress(&view, Qt::LeftButton, Qt::NoModifier, start);
    QMouseEvent move(QEvent::MouseMove, end, Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&view, &move);
    QTest::mouseRelease(&view, Qt::LeftButton, Qt::NoModifier, end);
    QCOMPARE(clicked.count(), 0);
    QCOMPARE(dragged.count(), 1);
    QCOMPARE(dragged.first().at(0).toInt(), 1);
    const auto got = dragged.first().at(1).value<Eigen::Vector3d>();
    const Eigen::Vector3d expected = expectedLps(view, v, end, point.z());
    QVERIFY2((got - expected).norm() < 1e-6, qPrintable(QString("%1 %2 %3").arg(got.x()).arg(got.y()).arg(got.z())));
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  SliceViewTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "slice_view_test.moc"
