// The Guide step through the main window: the demo case's path inserted live with the simulated robot
// (a real OpenIGTLink server on 127.0.0.1) following the commands, the 3D view and the plots updated,
// and the emergency stop (the toolbar button and Esc) stopping the robot and the session; the session's
// recording read back by the recording reader.
#include <algorithm>
#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QCheckBox>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QStatusBar>
#include <QTableWidget>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTest>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtCharts/QLineSeries>

#include "needlesteer/io/devices/igtl_channel.hpp"
#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"
#include "needlesteer/io/files/scenario_file.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"
#include "needlesteer/io/devices/robot_simulated_link.hpp"
#include "needlesteer/ui/ar_camera_pane.hpp"
#include "needlesteer/ui/ar_view.hpp"
#include "needlesteer/ui/guide_panel.hpp"
#include "needlesteer/ui/replay_panel.hpp"
#include "needlesteer/ui/guide_plots.hpp"
#include "needlesteer/ui/main_window.hpp"
#include "needlesteer/ui/robot_panel.hpp"
#include "needlesteer/ui/scene_view.hpp"

using namespace needlesteer;
using ui::MainWindow;
using ui::Step;

namespace {

// Pixels of the stress scale's colours: saturated blue … red, unlike the grey-blue background.
int stressPixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.hsvSaturation() > 140 && c.value() > 120) ++n;
    }
  return n;
}

// Pixels of the AR path's colour (io::OverlayStyle::trajectory, BGR 0, 200, 255).
int pathPixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > 225 && c.green() > 170 && c.green() < 230 && c.blue() < 40) ++n;
    }
  return n;
}

// Shows the window, opens the demo case (planned along its thread) and goes to its Guide step.
bool openDemoAtGuide(MainWindow& w) {
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  w.openDemoCase();
  w.waitForIdle();
  return w.goToStep(Step::Guide);
}

// Connects, initialises and starts the robot behind the robot panel.
bool startRobot(ui::RobotPanel* panel) {
  for (auto [action, state] : {std::pair{io::RobotAction::connect, io::RobotState::connected},
                               std::pair{io::RobotAction::initialize, io::RobotState::ready},
                               std::pair{io::RobotAction::start, io::RobotState::inserting}}) {
    if (!panel->link()->request(action)) return false;
    if (!QTest::qWaitFor([&] { return panel->state() == state; }, 5000)) return false;
  }
  return true;
}

}  // namespace

class GuideStepTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(tmp_.isValid());
    QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  }

  void liveInsertionWithTheRobotAndTheEmergencyStop() {
    MainWindow w;
    w.resize(1500, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.emergencyStopButton()->isVisible());  // in every step
    w.openDemoCase();
    w.waitForIdle();
    QVERIFY2(w.lastError().isEmpty(), qPrintable(w.lastError()));
    QVERIFY(w.goToStep(Step::Guide));
    QVERIFY(w.emergencyStopButton()->isVisible());

    // The robot panel's simulated robot: a real OpenIGTLink server on 127.0.0.1, at the needle base.
    QVERIFY(w.robotPanel()->useSimulatedRobot());
    auto* simulated = dynamic_cast<io::SimulatedRobotLink*>(w.robotPanel()->link());
    QVERIFY(simulated != nullptr);
    QVERIFY(startRobot(w.robotPanel()));
    // The tracker: a second client of the simulated robot, which streams its plant's markers.
    QVERIFY(w.robotPanel()->connectTracker(simulated->robot().port()));
    QVERIFY(QTest::qWaitFor([&] { return !w.robotPanel()->trackerReceiver()->health().stale; }, 5000));
    // Hand–eye calibration from the holder's four markers: the simulated robot's tracker frame is its
    // own (identity), which Umeyama must find, with residuals at the wire's float32 precision.
    QVERIFY(QTest::qWaitFor([&] { return w.robotPanel()->trackerReceiver()->marker("HolderMarker4").has_value(); }, 5000));
    QVERIFY(w.robotPanel()->addCalibrationPose());
    QVERIFY(w.robotPanel()->calibrateHandEye());
    const auto& handEye = *w.robotPanel()->handEye();
    QCOMPARE(handEye.residuals.size(), std::size_t(4));
    QCOMPARE(w.robotPanel()->handEyeTable()->rowCount(), 4);
    QVERIFY2(handEye.max < 1e-6, qPrintable(QString::number(handEye.max)));
    QVERIFY(handEye.robotToImage.translation().norm() < 1e-6);
    QVERIFY((handEye.robotToImage.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6);
    QVERIFY((w.guidePanel()->robotFromModel().matrix() - handEye.robotToImage.inverse().matrix()).norm() < 1e-12);
    // The top camera: a real video file (Debian's opencv-doc), calibrated, looking down on the foam.
    const QString video = QStringLiteral("/usr/share/doc/opencv-doc/examples/data/vtest.avi");
    const bool withVideo = QFileInfo::exists(video);
    if (withVideo) {
      ui::ArCameraPane* top = w.arView()->top();
      QVERIFY(top->openFile(video));
      io::CameraIntrinsics k;
      k.width = 768;
      k.height = 576;
      k.fx = k.fy = 1500;
      k.cx = 384;
      k.cy = 288;
      top->setIntrinsics(k);
      io::CameraPose pose;  // the camera 300 mm above (50, 30) mm, looking down (−z)
      pose.rotation = engine::Vec3(1, -1, -1).asDiagonal();
      pose.translation = -(pose.rotation * engine::Vec3(0.05, 0.03, 0.3));
      top->setPose(pose);
      top->play();  // its frames are recorded with the session
    } else {
      std::printf("SKIP part: %s is missing (Debian package opencv-doc); the AR overlay is not checked\n", qPrintable(video));
    }

    w.guidePanel()->setRecordingFolder(tmp_.path());
    QVERIFY(w.guidePanel()->startButton()->isEnabled());
    QTest::mouseClick(w.guidePanel()->startButton(), Qt::LeftButton);
    QVERIFY(w.guidePanel()->session() != nullptr);
    QVERIFY(!w.guidePanel()->startButton()->isEnabled());
    QVERIFY(w.guidePanel()->stopButton()->isEnabled());
    // The views follow: plots fill, the foam is drawn coloured by stress, the robot receives targets.
    QVERIFY(QTest::qWaitFor([&] { return w.guidePlots()->pointCount() >= 30; }, 60000));
    QVERIFY(w.sceneView()->liveFramesRendered() > 0);
    // Pause holds: no new plot point, no new target while paused.
    QTest::mouseClick(w.guidePanel()->pauseButton(), Qt::LeftButton);
    QVERIFY2(QTest::qWaitFor([&] { return w.guidePanel()->session()->state() == io::GuidanceState::paused; }, 2000),
             qPrintable(w.guidePanel()->statusLabel()->text()));
    QCOMPARE(w.guidePanel()->pauseButton()->text(), QStringLiteral("Resume"));
    QTest::qWait(250);  // the plots take what came before the pause (they are fed at 10 Hz)
    const int before = w.guidePlots()->pointCount();
    const auto targets = simulated->robot().targetsReceived();
    QTest::qWait(300);
    QCOMPARE(w.guidePlots()->pointCount(), before);
    QCOMPARE(simulated->robot().targetsReceived(), targets);
    QVERIFY(w.sceneView()->hasLiveState());
    QVERIFY(targets > 10);
    QVERIFY(w.guidePlots()->series(1)->count() > 0);
    const QImage frame = w.sceneView()->grabFrame();
    frame.save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/guide_step_3d.png"));
    w.grab().save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/guide_step.png"));
    QVERIFY2(stressPixels(frame) > 500, qPrintable(QString::number(stressPixels(frame))));
    // The session holds the robot link: the panel may not replace it now.
    QVERIFY(!w.robotPanel()->setLink(nullptr));
    QVERIFY(w.robotPanel()->link() == simulated);
    if (withVideo) {
      // The path is drawn over the video where the camera sees it (orange-yellow), and only with its layer.
      ui::ArCameraPane* top = w.arView()->top();
      QVERIFY(top->overlayDrawn());
      const int withPath = pathPixels(top->composedImage());
      top->setLayerVisible(ui::ArLayer::Trajectory, false);
      const int withoutPath = pathPixels(top->composedImage());
      top->setLayerVisible(ui::ArLayer::Trajectory, true);
      QVERIFY2(withPath > withoutPath + 100, qPrintable(QStringLiteral("%1 / %2").arg(withPath).arg(withoutPath)));
      top->composedImage().save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/guide_step_ar_top.png"));
    }

    // Esc: the emergency stop, whatever has the focus (here while paused: the session is surely not over).
    QSignalSpy finished(w.guidePanel(), &ui::GuidePanel::finished);
    // Shortcuts go to the active window (xvfb has no window manager to activate it).
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(w.guidePanel()->stopButton(), Qt::Key_Escape);
    QVERIFY2(QTest::qWaitFor([&] { return simulated->robot().phase() == "EMERGENCY"; }, 2000),
             qPrintable(QString::fromStdString(simulated->robot().phase()) + " / " + w.statusBar()->currentMessage()));
    QVERIFY(finished.wait(10000) || finished.count() == 1);
    QCOMPARE(finished.at(0).at(0).toString(), QStringLiteral("cancelled"));
    QCOMPARE(QString::fromStdString(w.guidePanel()->session()->reason()), QStringLiteral("emergency stop"));
    QVERIFY(w.guidePanel()->startButton()->isEnabled());

    // Everything was recorded.
    const QString path = w.guidePanel()->lastRecording();
    auto reader = io::RecordingReader::open(path.toStdString());
    QVERIFY2(reader, reader ? "" : reader.error().c_str());
    auto summary = reader->summary();
    QVERIFY(summary);
    QVERIFY(summary->commands >= 10);
    QVERIFY(summary->poses >= 30);  // one per plant step, as the plot points
    QCOMPARE(QString::fromStdString(summary->status), QStringLiteral("cancelled"));
    auto samples = reader->samples();
    QVERIFY(samples);
    bool emergency = false;
    for (const auto& e : samples->events) emergency = emergency || e.kind == "emergency_stop";
    QVERIFY(emergency);
    QVERIFY(!w.robotPanel()->linkLocked());  // the session is over
    if (withVideo) {
      QVERIFY2(summary->frames >= 2, qPrintable(QString::number(summary->frames)));
      QCOMPARE(QString::fromStdString(samples->frames.back().videoPath), video);
      QCOMPARE(QString::fromStdString(samples->frames.back().camera), QStringLiteral("top"));
    }

    // Replay: the recording in the same views, its last simulated state in 3D.
    QVERIFY(w.goToStep(Step::Replay));
    QVERIFY(w.replayPanel()->openRecording(path));
    w.sceneView()->clearLiveState();
    QVERIFY(w.replayPanel()->seek(summary->duration));
    QVERIFY(w.sceneView()->hasLiveState());
    if (withVideo) {
      // The camera shows the frame that was on screen at that time.
      QVERIFY(!w.arView()->top()->isPlaying());
      QCOMPARE(w.arView()->top()->frameIndex(), samples->frames.back().frameIndex);
    }
    QTest::qWait(50);  // the layout settles: the 3D view takes the row
    const QImage replayed = w.sceneView()->grabFrame();
    w.grab().save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/replay_step.png"));
    QVERIFY2(stressPixels(replayed) > 500, qPrintable(QString::number(stressPixels(replayed))));
  }

  // A real foam: the simulated robot's own plant, seen through the tracker; the session simulates none.
  void realFoamSeenByTheTracker() {
    MainWindow w;
    QVERIFY(openDemoAtGuide(w));
    QVERIFY(w.robotPanel()->useSimulatedRobot());
    auto* simulated = dynamic_cast<io::SimulatedRobotLink*>(w.robotPanel()->link());
    QVERIFY(simulated != nullptr);
    QVERIFY(startRobot(w.robotPanel()));
    QVERIFY(w.robotPanel()->connectTracker(simulated->robot().port()));
    QVERIFY(QTest::qWaitFor([&] { return w.robotPanel()->trackerReceiver()->marker("M24").has_value(); }, 5000));
    w.guidePanel()->setRecordingFolder(tmp_.path());
    w.guidePanel()->realFoamBox()->setChecked(true);
    // Not before the foam is registered to the tracker: its frame is not known to be the model's.
    QVERIFY(!w.guidePanel()->startSession());
    QVERIFY(w.guidePanel()->session() == nullptr);
    QVERIFY2(w.lastError().contains(QStringLiteral("Register the foam")), qPrintable(w.lastError()));
    // The simulated robot's tracker frame is its plant's, the model's: the fit is the identity, to the
    // wire's float32 millimetres.
    QTest::mouseClick(w.guidePanel()->registerFoamButton(), Qt::LeftButton);
    const auto& reg = w.guidePanel()->foamRegistration();
    QVERIFY2(reg.has_value(), qPrintable(w.guidePanel()->foamRegistrationLabel()->text()));
    QVERIFY2(reg->max < 1e-6, qPrintable(QString::number(reg->max)));
    QVERIFY(reg->modelFromTracker.isApprox(Eigen::Isometry3d::Identity(), 1e-6));
    QVERIFY(w.guidePanel()->foamRegistrationLabel()->text().startsWith(QStringLiteral("Foam registered on 25 markers")));
    QVERIFY(w.guidePanel()->startSession());
    // The robot pushes the plant's needle into its foam: 10 mm in, about half a second at 25 mm/s.
    QVERIFY(QTest::qWaitFor([&] {
      const auto tip = simulated->robot().plantTip();
      return tip && tip->x() > 0.010;
    }, 30000));
    QVERIFY(w.sceneView()->hasLiveState());
    QTest::mouseClick(w.guidePanel()->stopButton(), Qt::LeftButton);
    QVERIFY(w.guidePanel()->session()->wait(std::chrono::seconds(30)));
    QCOMPARE(QString::fromStdString(w.guidePanel()->session()->result()->value().status), QStringLiteral("cancelled"));
    auto reader = io::RecordingReader::open(w.guidePanel()->session()->recordingPath());
    QVERIFY(reader);
    auto samples = reader->samples();
    QVERIFY(samples && !samples->poses.empty());
    // The registered model stands for the plant (no simulated plant), and the real robot's own poses.
    const auto count = [&](const char* source) {
      return std::count_if(samples->poses.begin(), samples->poses.end(), [&](const auto& p) { return p.source == source; });
    };
    QVERIFY(count("model") > 0);
    QVERIFY(count("robot") > 0);
    QCOMPARE(count("plant"), std::ptrdiff_t(0));
  }

  // A live camera's frames are kept as pixels (JPEG): Replay shows them in that camera's pane.
  void replayShowsRecordedCameraPixels() {
    const std::string path = QDir(tmp_.path()).filePath(QStringLiteral("camera.nsrec")).toStdString();
    {
      io::RecordingMetadata meta;
      meta.scenarioJson = io::toScenarioJson(engine::paperScenario());
      auto writer = io::RecordingWriter::create(path, meta);
      QVERIFY2(writer, writer ? "" : writer.error().c_str());
      io::VideoFrameSample f;
      f.time = 0.010;
      f.camera = "front";
      f.frameIndex = 7;
      f.image = io::CameraFrame(320, 240);
      for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x) {
          std::uint8_t* p = f.image.pixel(x, y);
          p[0] = 30;  // B
          p[1] = 160;  // G
          p[2] = 220;  // R
        }
      (*writer)->add(std::move(f));
      QVERIFY((*writer)->close());
    }
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.goToStep(Step::Replay));
    QVERIFY(w.replayPanel()->openRecording(QString::fromStdString(path)));
    QVERIFY(w.replayPanel()->seek(0.010));
    ui::ArCameraPane* front = w.arView()->front();
    QCOMPARE(front->frameIndex(), 7);
    const QImage shown = front->composedImage();
    QCOMPARE(shown.size(), QSize(320, 240));
    const QColor c = shown.pixelColor(160, 120);
    QVERIFY2(std::abs(c.red() - 220) <= 6 && std::abs(c.green() - 160) <= 6 && std::abs(c.blue() - 30) <= 6,
             qPrintable(c.name()));
  }

  // A tracker whose data never arrives pauses the insertion before anything moves.
  void staleTrackingPausesTheInsertion() {
    MainWindow w;
    QVERIFY(openDemoAtGuide(w));
    auto silent = io::IgtlListener::listen(0);  // accepts the connection, never sends
    QVERIFY(silent);
    QVERIFY(w.robotPanel()->connectTracker((*silent)->port()));
    w.guidePanel()->setRecordingFolder(tmp_.path());
    QVERIFY(w.guidePanel()->startSession());
    QVERIFY(QTest::qWaitFor([&] { return w.guidePanel()->session()->state() == io::GuidanceState::paused; }, 10000));
    QCOMPARE(QString::fromStdString(w.guidePanel()->session()->reason()), QStringLiteral("tracking data stale"));
    QVERIFY(QTest::qWaitFor([&] { return w.guidePanel()->statusLabel()->text().contains(QStringLiteral("stale")); }, 2000));
    QTest::mouseClick(w.guidePanel()->stopButton(), Qt::LeftButton);
    QVERIFY(w.guidePanel()->session()->wait(std::chrono::seconds(30)));
  }

  void emergencyButtonWorksWithoutASession() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    io::RobotSimOptions sim;
    auto robot = io::SimulatedRobotLink::create(sim);
    QVERIFY(robot);
    io::SimulatedRobotLink* simulated = robot->get();
    w.robotPanel()->setLink(std::move(robot).value());
    QVERIFY(startRobot(w.robotPanel()));
    QTest::mouseClick(w.emergencyStopButton(), Qt::LeftButton);
    QVERIFY(QTest::qWaitFor([&] { return simulated->robot().phase() == "EMERGENCY"; }, 2000));
  }

  // The Guide step's controls are all in view without scrolling sideways: Stop and the robot's
  // buttons lie inside the left column's viewport, at the window's default size.
  void guideControlsNeedNoSidewaysScrolling() {
    MainWindow w;
    QVERIFY(openDemoAtGuide(w));
    QTest::qWait(50);
    auto* scroll = w.findChild<QScrollArea*>(QStringLiteral("guidePage"));
    QVERIFY(scroll != nullptr);
    QCOMPARE(scroll->horizontalScrollBar()->maximum(), 0);
    QWidget* viewport = scroll->viewport();
    for (QWidget* b : std::initializer_list<QWidget*>{w.guidePanel()->startButton(), w.guidePanel()->pauseButton(),
                                                      w.guidePanel()->stopButton(), w.guidePanel()->registerFoamButton()}) {
      const QRect r(b->mapTo(viewport, QPoint(0, 0)), b->size());
      QVERIFY2(r.left() >= 0 && r.right() < viewport->width(),
               qPrintable(QStringLiteral("%1 at x %2..%3, viewport width %4")
                              .arg(qobject_cast<QPushButton*>(b)->text())
                              .arg(r.left())
                              .arg(r.right())
                              .arg(viewport->width())));
    }
    w.grab().save(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR "/guide_step_layout.png"));
  }

 private:
  QTemporaryDir tmp_;
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  GuideStepTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "guide_step_test.moc"
