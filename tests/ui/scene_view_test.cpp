// SceneView (3D) on the demo phantom under Xvfb (Mesa llvmpipe): volume rendering, markers, trajectory,
// crosshair and the tet mesh coloured by a per-element value, each checked in the rendered frame; and
// placement by a click on the foam in 3D.
#include <QApplication>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>
#include <cmath>
#include <memory>
#include <vtkCamera.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartVolumeMapper.h>
#include <vtkVolume.h>

#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/ui/scene_view.hpp"
#include "needlesteer/ui/view_sampling.hpp"
#include "phantom_fixture.hpp"

Q_DECLARE_METATYPE(Eigen::Vector3d)

using needlesteer::io::Phantom;
using needlesteer::io::Volume;
using needlesteer::ui::SceneView;
using needlesteer::ui::test::countPixels;
using needlesteer::ui::test::distinctColours;
using needlesteer::ui::test::phantom;
using needlesteer::ui::test::saveFrame;
using needlesteer::ui::test::vec;

namespace {

// Pixels whose colour is close to `colour` (each channel within `tolerance`).
int countNear(const QImage& img, const QColor& colour, int tolerance) {
  return countPixels(img, [&](const QColor& c) {
    return std::abs(c.red() - colour.red()) <= tolerance && std::abs(c.green() - colour.green()) <= tolerance &&
           std::abs(c.blue() - colour.blue()) <= tolerance;
  });
}

// Magenta: red and blue high, green well below both (the trajectory's hue, whatever its shading).
int magentaPixels(const QImage& img) {
  return countPixels(img, [](const QColor& c) {
    return c.red() > 120 && c.blue() > 120 && c.green() < std::min(c.red(), c.blue()) - 80;
  });
}

int differingPixels(const QImage& a, const QImage& b) {
  int n = 0;
  for (int y = 0; y < std::min(a.height(), b.height()); ++y)
    for (int x = 0; x < std::min(a.width(), b.width()); ++x) n += a.pixel(x, y) != b.pixel(x, y);
  return n;
}

}  // namespace

class SceneViewTest : public QObject {
  Q_OBJECT
 private slots:
  void volumeMarkersAndTrajectoryAreRendered() {
    const Phantom& ph = phantom();
    SceneView view;
    view.resize(640, 480);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const QImage empty = view.grabFrame();

    auto volume = std::make_shared<Volume>(ph.volume);
    view.showVolume(volume);
    // The volume sits where its voxel centres are (LPS mm), from the geometry.
    double bounds[6];
    view.volumeProp()->GetBounds(bounds);
    for (int a = 0; a < 3; ++a) {
      QVERIFY(std::abs(bounds[2 * a] - ph.volume.origin[a]) < 1e-6);
      QVERIFY(std::abs(bounds[2 * a + 1] - (ph.volume.origin[a] + (ph.volume.size[a] - 1) * ph.volume.spacing[a])) < 1e-6);
    }
    const QImage volumeOnly = view.grabFrame();
    if (auto* smart = vtkSmartVolumeMapper::SafeDownCast(view.volumeProp()->GetMapper()))
      qInfo("volume render mode used: %d (1 = ray cast on the CPU, 2 = GPU)", smart->GetLastUsedRenderMode());
    saveFrame(volumeOnly, QStringLiteral("scene_view_volume.png"));
    QVERIFY2(differingPixels(empty, volumeOnly) > volumeOnly.width() * volumeOnly.height() / 20,
             "the volume rendering changed almost nothing");
    QCOMPARE(magentaPixels(volumeOnly), 0);

    std::vector<Eigen::Vector3d> markers, thread;
    for (const auto& m : ph.truth.markerCentres) markers.push_back(vec(m));
    for (const auto& p : ph.truth.threadCenterline) thread.push_back(vec(p));
    view.showMarkers(markers);
    view.showTrajectory(thread, {thread.front(), thread[thread.size() / 2], thread.back()});
    const QImage frame = view.grabFrame();
    saveFrame(frame, QStringLiteral("scene_view_plan.png"));
    QVERIFY2(distinctColours(frame) > 200, qPrintable(QString::number(distinctColours(frame))));
    const int magenta = magentaPixels(frame);
    QVERIFY2(magenta > 100, qPrintable(QString::number(magenta)));
    // Markers: green-dominant pixels that the volume alone did not have.
    const auto greenDominant = [](const QImage& img) {
      int n = 0;
      for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
          const QColor c = img.pixelColor(x, y);
          n += c.green() > c.red() + 60 && c.green() > c.blue() + 40;
        }
      return n;
    };
    QVERIFY2(greenDominant(frame) > 50 + greenDominant(volumeOnly), qPrintable(QString::number(greenDominant(frame))));

    view.setCrosshair(vec(ph.truth.threadCenterline.front()));
    const QImage withCrosshair = view.grabFrame();
    QVERIFY(countNear(withCrosshair, needlesteer::ui::kCrosshairColour, 40) > 50);

    // Clearing the case brings back the empty view.
    view.clearCase();
    QCOMPARE(magentaPixels(view.grabFrame()), 0);
    QVERIFY(differingPixels(empty, view.grabFrame()) < empty.width() * empty.height() / 100);
  }

  void tetMeshIsDrawnInMillimetresAndColouredByValue() {
    const Phantom& ph = phantom();
    auto mesh = needlesteer::io::boxTetMesh(ph.truth.foamMin, ph.truth.foamMax);
    QVERIFY(mesh);
    // The value: each element's centroid x (mm). The lookup table runs red (lowest) to green (highest), and
    // the camera looks from the front (−y), +x to the right: the left of the block red, its right green.
    std::vector<double> values;
    for (int e = 0; e < mesh.value().tetCount(); ++e) {
      double x = 0;
      for (int n : mesh.value().tets[static_cast<size_t>(e)]) x += mesh.value().nodes[static_cast<size_t>(n)].x() / 4;
      values.push_back(x * 1000.0);
    }
    SceneView view;
    view.resize(640, 480);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.showTetMesh(mesh.value(), &values);
    double bounds[6];
    view.renderer()->ComputeVisiblePropBounds(bounds);
    for (int a = 0; a < 3; ++a) {
      QVERIFY2(std::abs(bounds[2 * a] - ph.truth.foamMin[a]) < 1e-6, qPrintable(QString::number(bounds[2 * a])));
      QVERIFY2(std::abs(bounds[2 * a + 1] - ph.truth.foamMax[a]) < 1e-6, qPrintable(QString::number(bounds[2 * a + 1])));
    }
    const QImage frame = view.grabFrame();
    saveFrame(frame, QStringLiteral("scene_view_tet_mesh.png"));
    double redX = 0, greenX = 0;
    int red = 0, green = 0;
    // Left of the scalar bar (the right 15 % of the frame).
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width() * 85 / 100; ++x) {
        const QColor c = frame.pixelColor(x, y);
        if (c.red() > 150 && c.green() < 90 && c.blue() < 90) redX += x, ++red;
        if (c.green() > 150 && c.red() < 90 && c.blue() < 90) greenX += x, ++green;
      }
    QVERIFY2(red > 200 && green > 200, qPrintable(QString("%1 red, %2 green").arg(red).arg(green)));
    QVERIFY2(redX / red + 100 < greenX / green, qPrintable(QString("red at x %1, green at %2").arg(redX / red).arg(greenX / green)));
  }

  void surfaceIsShownAndReplacedByName() {
    const Phantom& ph = phantom();
    needlesteer::io::SurfaceMesh box;
    const auto& lo = ph.truth.foamMin;
    const auto& hi = ph.truth.foamMax;
    for (int c = 0; c < 8; ++c) box.points.push_back({(c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]});
    box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    SceneView view;
    view.resize(640, 480);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.showSurface(box, QColor(40, 90, 250), 1.0);
    const QImage blue = view.grabFrame();
    int bluePixels = 0;
    for (int y = 0; y < blue.height(); ++y)
      for (int x = 0; x < blue.width(); ++x) {
        const QColor c = blue.pixelColor(x, y);
        bluePixels += c.blue() > c.red() + 80 && c.blue() > c.green() + 40;
      }
    QVERIFY2(bluePixels > blue.width() * blue.height() / 20, qPrintable(QString::number(bluePixels)));
    view.showSurface(box, QColor(250, 200, 60), 1.0);  // same name: replaces
    const QImage amber = view.grabFrame();
    int stillBlue = 0;
    for (int y = 0; y < amber.height(); ++y)
      for (int x = 0; x < amber.width(); ++x) {
        const QColor c = amber.pixelColor(x, y);
        stillBlue += c.blue() > c.red() + 80 && c.blue() > c.green() + 40;
      }
    QVERIFY2(stillBlue < bluePixels / 20, qPrintable(QString::number(stillBlue)));
  }

  // A click on the top face of the box mesh, where VTK's own world → display conversion puts a point of that
  // face, gives back that point (LPS mm), on the face of the phantom's ground truth.
  void clickOnTheFoamPlacesAPointOnItsTopFace() {
    const Phantom& ph = phantom();
    auto mesh = needlesteer::io::boxTetMesh(ph.truth.foamMin, ph.truth.foamMax);
    QVERIFY(mesh);
    SceneView view;
    view.resize(640, 480);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    view.showTetMesh(mesh.value());
    view.showMarkers({Eigen::Vector3d(100, 50, ph.truth.foamMax[2] + 1.0)});  // not pickable, elsewhere
    view.resetCamera();
    view.grabFrame();  // renders: the camera and window size are current

    const double top = ph.truth.foamMax[2];
    vtkRenderer* renderer = view.renderer();
    QWidget* widget = view.renderWidget();
    qRegisterMetaType<Eigen::Vector3d>();
    QSignalSpy spy(&view, &SceneView::pointClicked);
    // The middle of the top face and two points near its corners (left/right, front/back in the frame).
    const auto onTop = [&](double fx, double fy) {
      return Eigen::Vector3d(ph.truth.foamMin[0] + fx * (ph.truth.foamMax[0] - ph.truth.foamMin[0]),
                             ph.truth.foamMin[1] + fy * (ph.truth.foamMax[1] - ph.truth.foamMin[1]), top);
    };
    const std::vector<Eigen::Vector3d> targets{{60, 30, top}, onTop(0.1, 0.15), onTop(0.9, 0.85)};
    for (const Eigen::Vector3d& target : targets) {
      QVERIFY(target.x() > ph.truth.foamMin[0] && target.x() < ph.truth.foamMax[0]);
      QVERIFY(target.y() > ph.truth.foamMin[1] && target.y() < ph.truth.foamMax[1]);
      renderer->SetWorldPoint(target.x(), target.y(), target.z(), 1.0);
      renderer->WorldToDisplay();
      double display[3];
      renderer->GetDisplayPoint(display);
      // VTK's display y runs up from the bottom row in device pixels; Qt's runs down in logical pixels.
      const double ratio = widget->devicePixelRatioF();
      const int heightPx = renderer->GetRenderWindow()->GetSize()[1];
      const QPoint qtPos(qRound(display[0] / ratio), qRound((heightPx - 1 - display[1]) / ratio));
      QVERIFY(widget->rect().contains(qtPos));

      view.setPlacementEnabled(false);
      QTest::mouseClick(widget, Qt::LeftButton, {}, qtPos);
      QCOMPARE(spy.count(), 0);  // placement off: the click is the camera's

      view.setPlacementEnabled(true);
      QTest::mouseClick(widget, Qt::LeftButton, {}, qtPos);
      QCOMPARE(spy.count(), 1);
      const auto p = spy.takeFirst().at(0).value<Eigen::Vector3d>();
      qInfo("clicked at Qt (%d, %d), display (%.2f, %.2f); picked (%.3f, %.3f, %.3f) mm for (%.0f, %.0f, %.0f)",
            qtPos.x(), qtPos.y(), display[0], display[1], p.x(), p.y(), p.z(), target.x(), target.y(), target.z());
      QVERIFY2((p - target).norm() < 0.5, qPrintable(QString::number((p - target).norm())));
      QVERIFY2(std::abs(p.z() - top) < 0.1, qPrintable(QString::number(p.z())));
    }

    // Beside the block there is nothing to pick: no point.
    QTest::mouseClick(widget, Qt::LeftButton, {}, QPoint(2, 2));
    QCOMPARE(spy.count(), 0);
    // A drag across the block turns the camera; it places nothing.
    const QPoint middle = widget->rect().center();
    double before[3], after[3];
    renderer->GetActiveCamera()->GetPosition(before);
    QTest::mousePress(widget, Qt::LeftButton, {}, middle);
    QTest::mouseMove(widget, middle + QPoint(40, 10));
    QTest::mouseRelease(widget, Qt::LeftButton, {}, middle + QPoint(40, 10));
    QCOMPARE(spy.count(), 0);
    renderer->GetActiveCamera()->GetPosition(after);
    QVERIFY2(std::hypot(after[0] - before[0], after[1] - before[1], after[2] - before[2]) > 1.0,
             "the drag did not reach VTK's camera interaction");
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  SceneViewTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "scene_view_test.moc"
