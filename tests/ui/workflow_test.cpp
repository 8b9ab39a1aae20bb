// The planning workflow end to end on the demo phantom, as a user drives it: import → segment → mesh →
// trajectory from the thread → save → reopen → the same case; the steps' gating; a screenshot of the
// planning step that shows the trajectory. Expected values come from the phantom's ground truth (its thread
// is 80 mm long, 25 markers, one obstacle) and from the paper's mesh (24 × 6 × 3 × 6 = 2592 tetrahedra).
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSlider>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "needlesteer/io/imaging/phantom.hpp"
#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/import_panel.hpp"
#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/mesh_panel.hpp"
#include "needlesteer/ui/plan_panel.hpp"
#include "needlesteer/ui/reslice_view.hpp"
#include "needlesteer/ui/scene_view.hpp"
#include "needlesteer/ui/segment_panel.hpp"
#include "needlesteer/ui/slice_view.hpp"
#include "needlesteer/ui/task_runner.hpp"
#include "phantom_fixture.hpp"

using namespace needlesteer;
using namespace needlesteer::ui;
using needlesteer::ui::test::countPixels;
using needlesteer::ui::test::distinctColours;

namespace {

// The trajectory's magenta (kTrajectoryColour 255, 60, 255), also when seen through the foam's surface.
bool supportPixel(const QColor& c) { return c.red() > 200 && c.green() > 60 && c.green() < 170 && c.blue() < 70; }
bool trajectoryPixel(const QColor& c) { return c.red() > 200 && c.blue() > 150 && c.green() < 140 && c.red() - c.green() > 80; }

QString outputDir() {
  QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  return QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR);
}

}  // namespace

class WorkflowTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // settings and recent files away from the user's
    QVERIFY(tmp_.isValid());
    CaseDocument::setRecoveryPath(tmp_.filePath(QStringLiteral("recovery.nscase")));
  }

  void stepsAreGatedByTheirInputs() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.stepEnabled(Step::Import));
    for (Step s : {Step::Segment, Step::Mesh, Step::Plan, Step::Guide}) QVERIFY(!w.stepEnabled(s));
    QVERIFY(w.stepEnabled(Step::Replay));  // opens a recording: needs no case
    QVERIFY2(w.stepToolTip(Step::Plan).contains(QStringLiteral("mesh")), qPrintable(w.stepToolTip(Step::Plan)));
    QVERIFY2(w.stepToolTip(Step::Guide).contains(QStringLiteral("mesh")), qPrintable(w.stepToolTip(Step::Guide)));
    QVERIFY(!w.goToStep(Step::Plan));
    QCOMPARE(w.currentStep(), Step::Import);
    // The step list's item is disabled too, so a click cannot enter it.
    auto* list = w.findChild<QListWidget*>(QStringLiteral("steps"));
    QVERIFY(list != nullptr);
    QVERIFY(!(list->item(int(Step::Plan))->flags() & Qt::ItemIsEnabled));
  }

  void importSegmentMeshPlanSaveReopen() {
    MainWindow w;
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const io::PhantomTruth truth = io::makePhantom().truth;  // what the phantom was made of

    // Import.
    w.importDemoPhantom();
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QVERIFY(w.document()->hasImage());
    QCOMPARE(w.currentStep(), Step::Segment);
    QVERIFY(w.stepEnabled(Step::Segment));
    QVERIFY(!w.stepEnabled(Step::Mesh));
    QVERIFY(!w.stepEnabled(Step::Plan));

    // Segment: the sliders' live preview changes the overlay, then one click segments.
    w.segmentPanel()->foamSlider()->setValue(-900);
    QTest::qWait(150);
    w.segmentPanel()->foamSlider()->setValue(-925);
    QTest::mouseClick(w.segmentPanel()->segmentButton(), Qt::LeftButton);
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    const io::Case& c = w.document()->data();
    QVERIFY(w.document()->hasSegmentation());
    QCOMPARE(c.markers.size(), truth.markerCentres.size());
    QCOMPARE(c.obstacles.size(), size_t(1));
    QVERIFY(c.threadCenterline.size() > 50);
    QVERIFY(w.stepEnabled(Step::Mesh));
    QVERIFY(!w.stepEnabled(Step::Plan));  // Plan needs the mesh
    QVERIFY(!w.goToStep(Step::Plan));

    // Mesh: the paper's box mesh, and its quality histogram counts every element's six angles.
    QVERIFY(w.goToStep(Step::Mesh));
    // CGAL, cancelled at once: nothing changes and no error is shown.
    w.meshPanel()->mesherBox()->setCurrentIndex(1);
    QTest::mouseClick(w.meshPanel()->meshButton(), Qt::LeftButton);
    QVERIFY(w.tasks()->busy());
    w.tasks()->cancel();
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QVERIFY(!w.document()->hasMesh());
    QVERIFY(!w.stepEnabled(Step::Plan));
    w.meshPanel()->mesherBox()->setCurrentIndex(0);
    QTest::mouseClick(w.meshPanel()->meshButton(), Qt::LeftButton);
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QVERIFY(w.document()->hasMesh());
    QCOMPARE(c.mesh->tetCount(), 24 * 6 * 3 * 6);
    const auto bins = w.meshPanel()->histogramValues();
    QCOMPARE(std::accumulate(bins.begin(), bins.end(), 0.0), 6.0 * 2592);
    QVERIFY(!c.surface->triangles.empty());
    // The 3D colouring's per-element angles agree with io's quality report.
    const auto perTet = minDihedralPerTet(*c.mesh);
    QVERIFY(std::abs(*std::min_element(perTet.begin(), perTet.end()) - w.document()->meshQuality()->minDihedralDeg) < 1e-9);
    w.sceneView()->grabFrame().save(outputDir() + QStringLiteral("/workflow_mesh_3d.png"));

    // Plan: the trajectory from the thread, as long as the thread (80 mm), clear of the obstacle.
    QVERIFY(w.stepEnabled(Step::Plan));
    QVERIFY(w.goToStep(Step::Plan));
    QTest::mouseClick(w.planPanel()->fromThreadButton(), Qt::LeftButton);
    QVERIFY(w.document()->hasTrajectory());
    QCOMPARE(c.trajectory.source, io::TrajectorySource::Thread);
    QCOMPARE(c.trajectory.controlPoints.size(), size_t(9));
    const io::TrajectoryMetrics m = w.document()->metrics();
    QVERIFY2(std::abs(m.lengthMm - truth.threadLength) < 1.5, qPrintable(QString::number(m.lengthMm)));
    QVERIFY2(m.minClearanceMm > 0.5, qPrintable(QString::number(m.minClearanceMm)));
    QVERIFY(m.maxCurvature > 0 && m.maxCurvature < 0.1);
    QCOMPARE(c.trajectory.embedding.size(), c.trajectory.curve.size());
    QCOMPARE(c.trajectory.pointsOutsideMesh, 0);
    QVERIFY(w.planPanel()->metricsLabel()->text().contains(QStringLiteral("mm")));

    // A point placed by clicking in the axial slice (placement mode), then undone with the Edit action.
    const auto before = c.trajectory.controlPoints;
    QTest::mouseClick(w.planPanel()->placeButton(), Qt::LeftButton);
    QVERIFY(w.sliceView(0)->placementEnabled());
    const Eigen::Vector3d target(100.0, 45.0, w.sliceView(0)->cursor().z());
    const auto at = w.sliceView(0)->lpsToWidget(target);
    QVERIFY(at.has_value());
    QTest::mouseClick(w.sliceView(0), Qt::LeftButton, Qt::NoModifier, at->toPoint());
    QCOMPARE(c.trajectory.controlPoints.size(), before.size() + 1);
    QVERIFY(std::abs(c.trajectory.controlPoints.back()[0] - 100.0) < 0.5);
    w.undoAction()->trigger();
    QCOMPARE(c.trajectory.controlPoints, before);
    QTest::mouseClick(w.planPanel()->placeButton(), Qt::LeftButton);
    QVERIFY(!w.sliceView(0)->placementEnabled());

    // The screenshot of the planning step: not blank, and the trajectory's colour in the slices and in 3D.
    w.planPanel()->pointTable()->selectRow(4);
    w.planPanel()->findChild<QSlider*>()->setValue(440);  // 35 mm along: beside the obstacle
    QCOMPARE(w.resliceView(1)->arcPosition(), 0.44 * m.lengthMm);
    QTest::qWait(100);
    const QImage shot = w.grab().toImage();
    QVERIFY(shot.save(outputDir() + QStringLiteral("/planning-step.png")));
    QVERIFY2(distinctColours(shot) > 500, qPrintable(QString::number(distinctColours(shot))));
    const int inSlices = countPixels(w.sliceView(0)->grabFrame(), trajectoryPixel);
    QVERIFY2(inSlices > 100, qPrintable(QString::number(inSlices)));
    const QImage scene = w.sceneView()->grabFrame();
    scene.save(outputDir() + QStringLiteral("/workflow_plan_3d.png"));
    QVERIFY2(countPixels(scene, trajectoryPixel) > 50, qPrintable(QString::number(countPixels(scene, trajectoryPixel))));
    QVERIFY2(distinctColours(scene) > 200, qPrintable(QString::number(distinctColours(scene))));
    const QImage inPlane = w.resliceView(0)->grabFrame();
    inPlane.save(outputDir() + QStringLiteral("/workflow_plan_inplane.png"));
    QVERIFY(countPixels(inPlane, trajectoryPixel) > 50);

    // The supports: the paper's clamping by default, the 4 corner edges of the 24 x 6 x 3-cell box, 4 nodes
    // each; then the foam held on its underside, the (24 + 1) x (6 + 1) nodes of that face, shown in orange.
    QVERIFY2(w.planPanel()->supportsLabel()->text().contains(QStringLiteral("16 nodes fixed")),
             qPrintable(w.planPanel()->supportsLabel()->text()));
    QVERIFY(countPixels(w.sceneView()->grabFrame(), supportPixel) > 20);
    QComboBox* supports = w.planPanel()->supportsBox();
    const int underside = supports->findData(QStringLiteral("thickness-"));
    QVERIFY(underside > 0);
    supports->setCurrentIndex(underside);
    emit supports->activated(underside);
    QVERIFY(w.document()->data().model.supports.kind == engine::SupportSelector::Kind::faces);
    QVERIFY(w.document()->data().model.supports.faces == std::vector<std::string>{"thickness-"});
    QVERIFY2(w.planPanel()->supportsLabel()->text().contains(QStringLiteral("175 nodes fixed")),
             qPrintable(w.planPanel()->supportsLabel()->text()));
    const QImage held = w.sceneView()->grabFrame();
    held.save(outputDir() + QStringLiteral("/workflow_plan_supports_underside.png"));
    QVERIFY2(countPixels(held, supportPixel) > 200, qPrintable(QString::number(countPixels(held, supportPixel))));

    // The dry run of the plan (a few commands: the closed loop's set-up and first steps), in the background.
    io::CaseParameters shortRun = c.parameters;
    shortRun.maxCommands = 5;
    w.document()->setParameters(shortRun);
    QVERIFY(w.planPanel()->dryRunButton()->isEnabled());
    QTest::mouseClick(w.planPanel()->dryRunButton(), Qt::LeftButton);
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    const QString dry = w.planPanel()->dryRunLabel()->text();
    QVERIFY2(dry.contains(QStringLiteral("after 5 commands")) && dry.contains(QStringLiteral("tip error")), qPrintable(dry));
    QVERIFY(!w.planPanel()->dryRunOutOfDate());
    // The dry run's plant was shown deforming in 3D: the case's own mesh (the box of the phantom, 2592
    // tetrahedra on 700 nodes) with the needle and the path.
    QTest::qWait(50);  // the queued frames
    QVERIFY(w.sceneView()->hasLiveState());
    QVERIFY(w.sceneView()->liveFramesRendered() > 0);
    const QImage live = w.sceneView()->grabFrame();
    live.save(outputDir() + QStringLiteral("/workflow_dry_run_3d.png"));
    QVERIFY2(distinctColours(live) > 50, qPrintable(QString::number(distinctColours(live))));

    // Save, reopen in another window: the same case, field by field.
    QVERIFY(w.document()->isDirty());
    const QString file = tmp_.filePath(QStringLiteral("demo.nscase"));
    QVERIFY2(w.saveCaseTo(file), qPrintable(w.lastError()));
    QVERIFY(!w.document()->isDirty());
    MainWindow w2;
    w2.show();
    QVERIFY(w2.openCaseFrom(file));
    w2.waitForIdle();  // the demo phantom, generated again for the slice views
    QVERIFY2(w2.lastError().isEmpty(), qPrintable(w2.lastError()));
    const std::string diff = io::firstDifference(w.document()->data(), w2.document()->data());
    QVERIFY2(diff.empty(), diff.c_str());
    QCOMPARE(w2.currentStep(), Step::Plan);
    QVERIFY(w2.document()->hasImage());
    QVERIFY(!w2.document()->isDirty());
    QCOMPARE(w2.document()->metrics().lengthMm, m.lengthMm);

    // A case that is not there: an error in the window, and the open case untouched.
    QVERIFY(!w2.openCaseFrom(tmp_.filePath(QStringLiteral("nowhere.nscase"))));
    QVERIFY2(w2.lastError().contains(QStringLiteral("nowhere.nscase")), qPrintable(w2.lastError()));
    QVERIFY(w2.document()->data() == w.document()->data());

    // The trajectory changed after the dry run: its result is marked out of date, and kept.
    std::vector<io::PointMm> moved = w.document()->data().trajectory.controlPoints;
    moved.back()[1] += 1.0;
    w.document()->applyControlPoints(moved, io::TrajectorySource::Manual);
    QVERIFY(w.planPanel()->dryRunOutOfDate());
    const QString stale = w.planPanel()->dryRunLabel()->text();
    QVERIFY2(stale.contains(QStringLiteral("Out of date")) && stale.contains(QStringLiteral("trajectory changed")) &&
                 stale.contains(QStringLiteral("after 5 commands")),
             qPrintable(stale));
    QVERIFY(w.planPanel()->grab().toImage().save(outputDir() + QStringLiteral("/plan-dry-run-out-of-date.png")));
  }

  void dicomFolderListsItsSeriesAndImportsOne() {
    // The phantom written as a DICOM CT series (as needlesteer-cli phantom does), then opened as a folder.
    const io::Phantom phantom = io::makePhantom();
    const QString dir = tmp_.filePath(QStringLiteral("dicom-phantom"));
    auto files = io::writePhantom(phantom, dir.toStdString(), io::PhantomFormat::Dicom);
    QVERIFY2(files.ok(), files.ok() ? "" : files.error().c_str());
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.scanFolder(QString::fromStdString(files->dicomFolder));
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QTableWidget* table = w.importPanel()->seriesTable();
    QCOMPARE(table->rowCount(), 1);
    QCOMPARE(table->item(0, 4)->text(), QString::number(phantom.volume.size[2]));  // slices
    QVERIFY(!w.importPanel()->selectedSeriesUid().isEmpty());
    QTest::mouseClick(w.importPanel()->importSeriesButton(), Qt::LeftButton);
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QVERIFY(w.document()->hasImage());
    QCOMPARE(w.document()->volume()->size, phantom.volume.size);
    QCOMPARE(w.document()->data().image.seriesUid, w.importPanel()->selectedSeriesUid().toStdString());
    QCOMPARE(w.currentStep(), Step::Segment);
    // A folder that does not exist: an error in the window, the image kept.
    w.scanFolder(tmp_.filePath(QStringLiteral("no-such-folder")));
    w.waitForIdle();
    QVERIFY2(w.lastError().contains(QStringLiteral("no-such-folder")), qPrintable(w.lastError()));
    QVERIFY(w.document()->hasImage());
  }

  void demoCaseOpensInOneClick() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openDemoCase();
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QCOMPARE(w.currentStep(), Step::Plan);
    QVERIFY(w.document()->hasTrajectory());
    QCOMPARE(w.document()->data().trajectory.source, io::TrajectorySource::Thread);
    // One undo step: the trajectory; undoing it leaves the mesh.
    QCOMPARE(w.document()->undoStack()->count(), 1);
  }

 private:
  QTemporaryDir tmp_;
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("NeedleSteerTest"));
  QApplication::setApplicationName(QStringLiteral("workflow_test"));
  WorkflowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "workflow_test.moc"
