// ResliceView on the demo phantom, under Xvfb: the needle's-eye plane across a straight path through the foam
// shows the foam's 10 mm thickness around its centre; the in-plane view lies in the thread's plane.
#include <Eigen/Geometry>
#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>
#include <cmath>
#include <memory>

#include "needlesteer/ui/reslice_view.hpp"
#include "phantom_fixture.hpp"

using needlesteer::io::Phantom;
using needlesteer::io::Volume;
using needlesteer::ui::ResliceMode;
using needlesteer::ui::ResliceView;
using needlesteer::ui::test::phantom;
using needlesteer::ui::test::saveFrame;
using needlesteer::ui::test::vec;

namespace {

int grey(double hu, double window, double level) {
  return int(std::lround(255 * std::clamp((hu - (level - window / 2)) / window, 0.0, 1.0)));
}

// Mean red channel over a small square of the frame.
double meanGrey(const QImage& img, const QPointF& centre, int half) {
  double sum = 0;
  int n = 0;
  for (int dy = -half; dy <= half; ++dy)
    for (int dx = -half; dx <= half; ++dx, ++n) sum += qRed(img.pixel(centre.toPoint() + QPoint(dx, dy)));
  return sum / n;
}

}  // namespace

class ResliceViewTest : public QObject {
  Q_OBJECT
 private slots:
  void needlesEyeShowsFoamAroundTheCentre() {
    const Phantom& ph = phantom();
    const auto& t = ph.truth;
    const double zMid = (t.foamMin[2] + t.foamMax[2]) / 2;
    // A straight path along x through the foam's mid-plane, at a y far from the thread and the obstacle
    // (both from the ground truth), so only foam surrounds it.
    double y0 = 0, bestClearance = -1;
    for (double y = t.foamMin[1] + 12; y <= t.foamMax[1] - 12; y += 0.5) {
      double clearance = 1e9;
      for (const auto& p : t.threadCenterline) clearance = std::min(clearance, std::abs(p[1] - y));
      if (t.obstacle) clearance = std::min(clearance, std::abs(t.obstacle->centre[1] - y) - t.obstacle->radius);
      if (clearance > bestClearance) bestClearance = clearance, y0 = y;
    }
    QVERIFY2(bestClearance > 4, qPrintable(QString::number(bestClearance)));
    const Eigen::Vector3d entry(t.foamMin[0], y0, zMid), end(t.foamMax[0], y0, zMid);

    ResliceView view(ResliceMode::NeedlesEye);
    view.resize(500, 520);
    view.setVolume(std::make_shared<Volume>(ph.volume));
    view.setTrajectory({entry, end});
    QCOMPARE(view.trajectoryLength(), (end - entry).norm());
    view.setArcPosition(view.trajectoryLength() / 2);
    QVERIFY(view.plane().has_value());
    // Perpendicular to the path, centred on its middle.
    QVERIFY((view.plane()->normal() - Eigen::Vector3d::UnitX()).norm() < 1e-9);
    QVERIFY((view.pointAt(view.arcPosition()) - (entry + end) / 2).norm() < 1e-9);
    const QImage frame = view.grabFrame();
    saveFrame(frame, QStringLiteral("reslice_view_needles_eye.png"));

    // 60 mm square field of view, the path's point at its centre, superior up.
    const QRectF r = view.sliceRect();
    QVERIFY(std::abs(r.width() - r.height()) < 1.0);
    const double pxPerMm = r.width() / 60.0;
    const QPointF c = r.center();
    const double window = view.window(), level = view.level();
    const int foamGrey = grey(t.foamHu, window, level), airGrey = grey(t.airHu, window, level);
    QVERIFY(foamGrey - airGrey > 40);
    // Foam 3 mm above, below, left and right of the centre (the foam is 10 mm thick, 60 mm wide)...
    for (const QPointF d : {QPointF(0, -3), QPointF(0, 3), QPointF(-8, 0), QPointF(8, 0)}) {
      const double g = meanGrey(frame, c + d * pxPerMm, int(pxPerMm));  // 2 × 2 mm: noise averaged
      QVERIFY2(std::abs(g - foamGrey) < 8, qPrintable(QString("at (%1, %2) mm: %3 vs foam %4").arg(d.x()).arg(d.y()).arg(g).arg(foamGrey)));
    }
    // ...air 9 mm above (beyond the markers on the top face) and 8 mm below.
    for (const QPointF d : {QPointF(0, -9), QPointF(0, 8)}) {
      const double g = meanGrey(frame, c + d * pxPerMm, int(pxPerMm));  // 2 × 2 mm: noise averaged
      QVERIFY2(std::abs(g - airGrey) < 8, qPrintable(QString("at (%1, %2) mm: %3 vs air %4").arg(d.x()).arg(d.y()).arg(g).arg(airGrey)));
    }
    // Orientation: the markers the plane cuts (those at its x) show bright where the truth puts them —
    // superior up, and posterior (+y) to the left as seen looking down the needle along +x.
    int markersSeen = 0;
    for (const auto& m : t.markerCentres) {
      if (std::abs(m[0] - (entry.x() + end.x()) / 2) > 0.25 || std::abs(m[1] - y0) > 25) continue;
      const QPointF at = c + QPointF(-(m[1] - y0), -(m[2] - zMid)) * pxPerMm;
      QVERIFY2(qRed(frame.pixel(at.toPoint())) > foamGrey + 100, qPrintable(QString("marker at y %1").arg(m[1])));
      ++markersSeen;
    }
    QVERIFY(markersSeen >= 2);
    // The foam band's height, measured down the centre column: the foam's thickness.
    int foamRows = 0;
    for (int y = int(r.top()) + 1; y < int(r.bottom()) - 1; ++y) foamRows += qRed(frame.pixel(int(c.x()) + 6, y)) > (foamGrey + airGrey) / 2;
    const double thickness = foamRows / pxPerMm;
    qInfo("foam thickness in the needle's-eye view %.2f mm (truth %.2f mm)", thickness, t.foamMax[2] - t.foamMin[2]);
    QVERIFY2(std::abs(thickness - (t.foamMax[2] - t.foamMin[2])) < 0.6, qPrintable(QString::number(thickness)));

    // The in-plane view of a straight path has no best-fit plane: it takes the one through the path
    // closest to axial, here z = zMid itself.
    ResliceView inPlane(ResliceMode::InPlane);
    inPlane.resize(400, 300);
    inPlane.setVolume(std::make_shared<Volume>(ph.volume));
    inPlane.setTrajectory({entry, end});
    QVERIFY(inPlane.plane().has_value());
    QVERIFY((inPlane.plane()->normal() - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
    QVERIFY(std::abs(inPlane.plane()->distance(entry)) < 1e-9);
  }

  void inPlaneHoldsTheThread() {
    const Phantom& ph = phantom();
    std::vector<Eigen::Vector3d> thread;
    for (const auto& p : ph.truth.threadCenterline) thread.push_back(vec(p));
    ResliceView view(ResliceMode::InPlane);
    view.resize(640, 420);
    view.setVolume(std::make_shared<Volume>(ph.volume));
    view.setTrajectory(thread);
    QVERIFY(std::abs(view.trajectoryLength() - ph.truth.threadLength) < 0.05);
    view.setArcPosition(30.0);
    QVERIFY(view.plane().has_value());
    const auto& plane = *view.plane();
    // The thread lies in the foam's mid-plane z = 5: so does the view, its normal +z.
    QVERIFY((plane.normal() - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
    for (const auto& p : thread) QVERIFY(std::abs(plane.distance(p)) < 1e-6);
    const QImage frame = view.grabFrame();
    saveFrame(frame, QStringLiteral("reslice_view_in_plane.png"));
    {
      // The wheel walks along the path, one millimetre per notch, within its length.
      ResliceView eye(ResliceMode::NeedlesEye);
      eye.resize(300, 300);
      eye.setVolume(std::make_shared<Volume>(ph.volume));
      eye.setTrajectory(thread);
      eye.setArcPosition(10.0);
      QSignalSpy moved(&eye, &ResliceView::arcPositionChanged);
      const auto wheel = [&](int notches) {
        QWheelEvent event(QPointF(150, 150), QPointF(150, 150), QPoint(), QPoint(0, 120 * notches), Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(&eye, &event);
      };
      wheel(3);
      QCOMPARE(eye.arcPosition(), 10.0 + 3 * ResliceView::kWheelStepMm);
      QCOMPARE(moved.count(), 1);
      wheel(-1000);
      QCOMPARE(eye.arcPosition(), 0.0);
      wheel(1000);
      QCOMPARE(eye.arcPosition(), eye.trajectoryLength());
      // At the end the plane is perpendicular to the last segment, through the last point.
      QVERIFY((eye.plane()->normal() - (thread.back() - thread[thread.size() - 2]).normalized()).norm() < 1e-9);
      QVERIFY(std::abs(eye.plane()->distance(thread.back())) < 1e-9);
    }
    // Bright metal under the drawn path: sample the image between the drawn points, just beside the line.
    const QRectF r = view.sliceRect();
    const auto toWidget = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector2d cr = plane.sampleCoordinates(p);
      return QPointF(r.left() + (cr.x() + 0.5) / plane.width * r.width(), r.top() + (cr.y() + 0.5) / plane.height * r.height());
    };
    // The marker (yellow) at 30 mm along the path.
    const QPointF marker = toWidget(view.pointAt(30.0));
    int yellow = 0;
    for (int dy = -7; dy <= 7; ++dy)
      for (int dx = -7; dx <= 7; ++dx) {
        const QRgb px = frame.pixel(marker.toPoint() + QPoint(dx, dy));
        yellow += qRed(px) > 200 && qGreen(px) > 180 && qBlue(px) < 80;
      }
    QVERIFY(yellow > 5);
    // Foam beside the path, 4 mm to the side away from the obstacle; air 8 mm beyond the entry face.
    const Eigen::Vector3d at = view.pointAt(30.0);
    Eigen::Vector3d side = plane.normal().cross(view.tangentAt(30.0)).normalized();
    if (ph.truth.obstacle && (at + side - vec(ph.truth.obstacle->centre)).norm() < (at - side - vec(ph.truth.obstacle->centre)).norm())
      side = -side;
    const int foamGrey = grey(ph.truth.foamHu, view.window(), view.level());
    const int airGrey = grey(ph.truth.airHu, view.window(), view.level());
    const double besidePath = meanGrey(frame, toWidget(at + 4.0 * side), 1);
    QVERIFY2(std::abs(besidePath - foamGrey) < 8, qPrintable(QString::number(besidePath)));
    const double outside = meanGrey(frame, toWidget(thread.front() - 8.0 * view.tangentAt(0.0)), 1);
    QVERIFY2(std::abs(outside - airGrey) < 8, qPrintable(QString::number(outside)));
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  ResliceViewTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "reslice_view_test.moc"
