// The robot panel against the bundled simulated robot on 127.0.0.1, driven as a user drives it: settings
// typed into its fields, its buttons clicked. The buttons enabled in each state are the ones
// docs/robot-protocol.md ("States") allows, written out here from the document; the speed limit typed in
// reaches the wire (the document's clamp: at most 0.1 s credited, at 0.995 of the limit); a link lost while
// inserting shows FAULT with its reason and signals it; the emergency stop stops an inserting robot; the
// hand–eye residuals match a closed form; the tracker's health comes from a real receiver.
#include <QApplication>
#include <QDir>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>
#include <QTextBlock>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "needlesteer/io/camera/hand_eye_calibration.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"
#include "needlesteer/io/devices/robot_simulated_link.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"
#include "needlesteer/ui/robot_panel.hpp"

using namespace needlesteer;
using needlesteer::ui::RobotPanel;
using A = io::RobotAction;
using S = io::RobotState;

namespace {

constexpr int kWaitMs = 5000;  // every wait is bounded; the simulated robot answers in milliseconds

// docs/robot-protocol.md, "States": connect from disconnected; initialize from connected and stopped;
// start from ready; pause from inserting; resume from paused; stop from ready, inserting and paused;
// emergency stop from every connected state (fault included: it stays fault); reset from fault;
// disconnect from connected, ready, stopped and fault ("Disconnecting while inserting or paused is
// refused: stop first").
const std::map<S, std::set<A>>& documentedActions() {
  static const std::map<S, std::set<A>> table{
      {S::disconnected, {A::connect}},
      {S::connected, {A::initialize, A::disconnect, A::emergencyStop}},
      {S::ready, {A::start, A::stop, A::disconnect, A::emergencyStop}},
      {S::inserting, {A::pause, A::stop, A::emergencyStop}},
      {S::paused, {A::resume, A::stop, A::emergencyStop}},
      {S::stopped, {A::initialize, A::disconnect, A::emergencyStop}},
      {S::fault, {A::reset, A::disconnect, A::emergencyStop}},
  };
  return table;
}

// The buttons whose enabled state differs from the document's table, or empty.
QString buttonMismatches(const RobotPanel& p, S s) {
  QStringList wrong;
  const auto& expected = documentedActions().at(s);
  for (int i = 0; i < io::kRobotActionCount; ++i) {
    const auto a = static_cast<A>(i);
    const bool want = expected.count(a) > 0;
    if (p.actionButton(a)->isEnabled() != want)
      wrong << QStringLiteral("%1 is %2").arg(RobotPanel::actionText(a), want ? "disabled" : "enabled");
  }
  return wrong.isEmpty() ? QString()
                         : QStringLiteral("in state %1: %2").arg(RobotPanel::stateText(s), wrong.join(QStringLiteral(", ")));
}

QString describe(const RobotPanel& p, S want) {
  return QStringLiteral("waiting for %1, panel shows %2; log:\n%3")
      .arg(RobotPanel::stateText(want), RobotPanel::stateText(p.state()), p.eventLog()->toPlainText().right(1500));
}

QString outputDir() {
  QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  return QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR);
}

}  // namespace

// Waits (bounded) for the panel to show a state, then checks its buttons against the document.
#define EXPECT_STATE(panel, s)                                                               \
  do {                                                                                       \
    QTRY_VERIFY2_WITH_TIMEOUT((panel).state() == (s), qPrintable(describe((panel), (s))), kWaitMs); \
    const QString wrong_ = buttonMismatches((panel), (s));                                   \
    QVERIFY2(wrong_.isEmpty(), qPrintable(wrong_));                                          \
    QVERIFY((panel).stateLabel()->text().contains(RobotPanel::stateText(s)));                \
  } while (false)

#define CLICK(panel, a)                                                               \
  do {                                                                                \
    QVERIFY2((panel).actionButton(a)->isEnabled(), qPrintable(RobotPanel::actionText(a))); \
    QTest::mouseClick((panel).actionButton(a), Qt::LeftButton);                       \
  } while (false)

class RobotPanelTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    qRegisterMetaType<io::RobotState>();
    qRegisterMetaType<engine::Pose>();
  }

  void settingsHaveTheDocumentedDefaultsAndClearMessages() {
    RobotPanel p;
    // Defaults: the robot on this computer, OpenIGTLink's port, the document's device names, 25 mm/s
    // (issue 7), a ±250 mm workspace and a 100 ms watchdog (docs/robot-protocol.md).
    QCOMPARE(p.hostEdit()->text(), QStringLiteral("127.0.0.1"));
    QCOMPARE(p.portSpin()->value(), 18944);
    QCOMPARE(p.targetDeviceEdit()->text(), QStringLiteral("TargetToRobot"));
    QCOMPARE(p.poseDeviceEdit()->text(), QStringLiteral("EndEffectorToRobot"));
    QCOMPARE(p.statusDeviceEdit()->text(), QStringLiteral("RobotStatus"));
    QCOMPARE(p.speedSpin()->value(), 25.0);
    for (int a = 0; a < 3; ++a) {
      QCOMPARE(p.workspaceMinSpin(a)->value(), -250.0);
      QCOMPARE(p.workspaceMaxSpin(a)->value(), 250.0);
    }
    QCOMPARE(p.watchdogSpin()->value(), 100);
    QVERIFY(p.settingsMessage()->text().isEmpty());
    QCOMPARE(buttonMismatches(p, S::disconnected), QString());

    // The values reach the configuration in SI units.
    p.speedSpin()->setValue(12.5);
    p.workspaceMinSpin(2)->setValue(-40);
    p.watchdogSpin()->setValue(150);
    auto c = p.config();
    QVERIFY2(c.ok(), c.ok() ? "" : c.error().c_str());
    QVERIFY(std::abs(c->limits.maxSpeed - 0.0125) < 1e-12);
    QVERIFY(std::abs(c->limits.workspaceMin.z() + 0.040) < 1e-12);
    QVERIFY(std::abs(c->watchdogTimeout - 0.150) < 1e-12);

    // Wrong input: the message names the field and why, and Connect is disabled until it is fixed.
    p.hostEdit()->clear();
    QVERIFY2(p.settingsMessage()->text().startsWith(QStringLiteral("Host")), qPrintable(p.settingsMessage()->text()));
    QVERIFY(!p.actionButton(A::connect)->isEnabled());
    QTest::keyClicks(p.hostEdit(), QStringLiteral("127.0.0.1"));
    QVERIFY(p.settingsMessage()->text().isEmpty());
    QVERIFY(p.actionButton(A::connect)->isEnabled());

    // OpenIGTLink device names have at most 20 characters (the header's char[20]).
    p.targetDeviceEdit()->setText(QStringLiteral("ABCDEFGHIJKLMNOPQRST"));  // 20: fine
    QVERIFY2(p.settingsMessage()->text().isEmpty(), qPrintable(p.settingsMessage()->text()));
    p.targetDeviceEdit()->setText(QStringLiteral("ABCDEFGHIJKLMNOPQRSTU"));  // 21
    QVERIFY2(p.settingsMessage()->text().contains(QStringLiteral("Target device")) &&
                 p.settingsMessage()->text().contains(QStringLiteral("21 characters")),
             qPrintable(p.settingsMessage()->text()));
    QVERIFY(!p.actionButton(A::connect)->isEnabled());
    p.targetDeviceEdit()->setText(QStringLiteral("TargetToRobot"));
    p.statusDeviceEdit()->clear();
    QVERIFY2(p.settingsMessage()->text().startsWith(QStringLiteral("Status device")), qPrintable(p.settingsMessage()->text()));
    p.statusDeviceEdit()->setText(QStringLiteral("RobotStatus"));

    p.workspaceMinSpin(0)->setValue(100);
    p.workspaceMaxSpin(0)->setValue(50);
    QVERIFY2(p.settingsMessage()->text().contains(QStringLiteral("x minimum (100.0 mm)")), qPrintable(p.settingsMessage()->text()));
    QVERIFY(!p.actionButton(A::connect)->isEnabled());
    QVERIFY(!p.config().ok());
    p.workspaceMinSpin(0)->setValue(-100);
    QVERIFY(p.settingsMessage()->text().isEmpty());
    QVERIFY(p.actionButton(A::connect)->isEnabled());

    // Nothing to stop and nothing to send without a link, said rather than crashed on.
    p.emergencyStop();
    QVERIFY(p.eventLog()->toPlainText().contains(QStringLiteral("no robot link")));
    QVERIFY(!p.sendTarget(engine::Pose{}).ok());
  }

  // Nobody listens on the port (a robot server that was stopped): the failure is logged and Connect can be
  // tried again.
  void aFailedConnectionIsReportedAndCanBeRetried() {
    std::uint16_t port = 0;
    {
      auto server = io::RobotSimServer::start(io::RobotSimOptions{});
      QVERIFY2(server.ok(), server.ok() ? "" : server.error().c_str());
      port = (*server)->port();
    }
    RobotPanel p;
    p.portSpin()->setValue(port);
    p.actionButton(A::connect)->click();
    QVERIFY(!p.actionButton(A::connect)->isEnabled());  // while the attempt is in flight
    QTRY_VERIFY_WITH_TIMEOUT(p.actionButton(A::connect)->isEnabled(), kWaitMs);
    QCOMPARE(p.state(), S::disconnected);
    const QString log = p.eventLog()->toPlainText();
    QVERIFY2(log.contains(QStringLiteral("Connecting to 127.0.0.1:%1").arg(port)) && log.contains(QStringLiteral("robot: ")),
             qPrintable(log));
    QCOMPARE(buttonMismatches(p, S::disconnected), QString());
  }

  // connect → initialize → start → pause → resume → stop, link lost while inserting → fault → reset,
  // and the emergency stop, with the buttons checked in every state.
  void buttonsFollowTheStateMachineThroughAnInsertion() {
    auto server = io::RobotSimServer::start(io::RobotSimOptions{});
    QVERIFY2(server.ok(), server.ok() ? "" : server.error().c_str());
    io::RobotSimServer& robot = **server;

    RobotPanel p;
    p.resize(520, 1000);
    p.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p));
    QSignalSpy states(&p, &RobotPanel::stateChanged);
    QSignalSpy faults(&p, &RobotPanel::faulted);
    QSignalSpy poses(&p, &RobotPanel::poseChanged);
    EXPECT_STATE(p, S::disconnected);

    p.hostEdit()->selectAll();
    QTest::keyClicks(p.hostEdit(), QStringLiteral("127.0.0.1"));
    p.portSpin()->setValue(robot.port());
    p.speedSpin()->setValue(12.0);  // mm/s: the clamp below shows that this, not the default, went to the link
    CLICK(p, A::connect);
    EXPECT_STATE(p, S::connected);
    QVERIFY(p.link() != nullptr);
    QVERIFY(!p.hostEdit()->isEnabled());  // the settings are those of the open connection
    QVERIFY(p.eventLog()->toPlainText().contains(QStringLiteral("connected to 127.0.0.1:%1").arg(robot.port())));
    QTRY_VERIFY_WITH_TIMEOUT(robot.clientConnected(), kWaitMs);

    CLICK(p, A::initialize);
    EXPECT_STATE(p, S::ready);
    QCOMPARE(QString::fromStdString(robot.phase()), QStringLiteral("READY"));
    QTRY_VERIFY_WITH_TIMEOUT(p.statusLabel()->text().contains(QStringLiteral("READY")), kWaitMs);
    QTRY_VERIFY_WITH_TIMEOUT(poses.count() > 0, kWaitMs);
    QTRY_VERIFY_WITH_TIMEOUT(p.poseLabel()->text().contains(QStringLiteral("x 0.00, y 0.00, z 0.00 mm; no rotation")), kWaitMs);

    CLICK(p, A::start);
    EXPECT_STATE(p, S::inserting);
    QCOMPARE(QString::fromStdString(robot.phase()), QStringLiteral("INSERTING"));
    // A target 50 mm away, more than 0.1 s after the start: the document's clamp credits at most 0.1 s at
    // 0.995 of the limit (less 0.1 µm), so the one setpoint sent lies 12 mm/s × 0.1 s × 0.995 = 1.194 mm
    // along x from the robot's home (the default 25 mm/s would give 2.4875 mm).
    QTest::qWait(200);
    engine::Pose far;
    far.position = engine::Vec3(0.050, 0, 0);
    QVERIFY(p.sendTarget(far).ok());
    QTRY_COMPARE_WITH_TIMEOUT(robot.targetsReceived(), std::uint64_t{1}, kWaitMs);
    const auto received = robot.receivedTargets();
    QVERIFY2(std::abs(received.front().pose.position.x() * 1e3 - 1.194) < 1e-3,
             qPrintable(QString::number(received.front().pose.position.x() * 1e3, 'g', 10)));
    QTRY_VERIFY_WITH_TIMEOUT(p.targetsLabel()->text().contains(QStringLiteral("Targets sent: 1 (clamped to the speed limit: 1)")),
                             kWaitMs);
    // The robot moves there and the panel shows its pose in millimetres.
    QTRY_VERIFY2_WITH_TIMEOUT(p.poseLabel()->text().contains(QStringLiteral("x 1.19, y 0.00, z 0.00 mm")),
                              qPrintable(p.poseLabel()->text()), kWaitMs);
    QVERIFY(p.pose().has_value());

    CLICK(p, A::pause);
    EXPECT_STATE(p, S::paused);
    QTRY_COMPARE_WITH_TIMEOUT(QString::fromStdString(robot.phase()), QStringLiteral("PAUSED"), kWaitMs);
    CLICK(p, A::resume);
    EXPECT_STATE(p, S::inserting);
    QCOMPARE(QString::fromStdString(robot.phase()), QStringLiteral("INSERTING"));
    CLICK(p, A::stop);
    EXPECT_STATE(p, S::stopped);
    QTRY_COMPARE_WITH_TIMEOUT(QString::fromStdString(robot.phase()), QStringLiteral("STOPPED"), kWaitMs);
    QCOMPARE(faults.count(), 0);

    // The robot's controller crashes while inserting: FAULT, with the reason and the detection latency.
    CLICK(p, A::initialize);
    EXPECT_STATE(p, S::ready);
    CLICK(p, A::start);
    EXPECT_STATE(p, S::inserting);
    robot.dropClient();
    EXPECT_STATE(p, S::fault);
    QCOMPARE(faults.count(), 1);
    const QString why = faults.front().front().toString();
    QVERIFY2(why.contains(QStringLiteral("link lost")), qPrintable(why));
    const QString log = p.eventLog()->toPlainText();
    QVERIFY2(log.contains(QStringLiteral("FAULT: ") + why) && log.contains(QStringLiteral("ms after the last pose")), qPrintable(log));
    QCOMPARE(states.back().front().value<io::RobotState>(), S::fault);
    QVERIFY(p.stateLabel()->styleSheet().contains(QStringLiteral("#c62828")));  // red
    // The fault's line is red in the log.
    QVERIFY(p.eventLog()->document()->toHtml().contains(QStringLiteral("#c62828")));
    QVERIFY(p.grab().save(outputDir() + QStringLiteral("/robot_panel_fault.png")));

    // Reset: the link is gone, so back to disconnected; connect again to the robot, which listens on.
    CLICK(p, A::reset);
    EXPECT_STATE(p, S::disconnected);
    QVERIFY(p.hostEdit()->isEnabled());
    QTRY_VERIFY_WITH_TIMEOUT(!robot.clientConnected(), kWaitMs);
    CLICK(p, A::connect);
    EXPECT_STATE(p, S::connected);
    CLICK(p, A::initialize);
    EXPECT_STATE(p, S::ready);
    CLICK(p, A::start);
    EXPECT_STATE(p, S::inserting);

    // The emergency stop, as the main window calls it: the robot gets EMERGENCY and stops.
    p.emergencyStop();
    EXPECT_STATE(p, S::stopped);
    QTRY_COMPARE_WITH_TIMEOUT(QString::fromStdString(robot.phase()), QStringLiteral("EMERGENCY"), kWaitMs);
    const auto commands = robot.commands();
    QVERIFY(!commands.empty());
    QCOMPARE(QString::fromStdString(commands.back()), QStringLiteral("EMERGENCY"));
    QCOMPARE(faults.count(), 1);

    // The screenshot shows the whole panel: the settings, the stopped robot, the log with the fault.
    io::HandEyeResult handEye;
    handEye.residuals = {0.00021, 0.00034, 0.00102, 0.00018};
    handEye.rms = 0.00056;
    handEye.max = 0.00102;
    handEye.worst = 2;
    p.showHandEye(handEye);
    io::TrackerHealth health;
    health.connected = true;
    health.stale = false;
    health.age = 0.012;
    health.messages = 1234;
    p.showTrackerHealth(health);
    QTest::qWait(100);
    const QString shot = outputDir() + QStringLiteral("/robot_panel.png");
    QVERIFY(p.grab().save(shot));

    CLICK(p, A::disconnect);
    EXPECT_STATE(p, S::disconnected);
    QTRY_VERIFY_WITH_TIMEOUT(!robot.clientConnected(), kWaitMs);
    QCOMPARE(faults.count(), 1);
  }

  // A link the application injects (the simulated robot in-process) is used as it is: the settings do
  // not apply to it, Connect connects it, and its pose shows in millimetres and degrees.
  void anInjectedLinkIsUsedAsItIs() {
    io::RobotSimOptions options;
    options.home.position = engine::Vec3(0.010, -0.020, 0.005);
    options.home.orientation = engine::Quat(Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
    auto link = io::SimulatedRobotLink::create(options);
    QVERIFY2(link.ok(), link.ok() ? "" : link.error().c_str());
    RobotPanel p;
    p.setLink(std::move(link).value());
    QVERIFY(!p.hostEdit()->isEnabled());
    QCOMPARE(p.settingsMessage()->text(), QString());
    EXPECT_STATE(p, S::disconnected);
    // The log keeps the newest lines only: the panel logs that there is nothing to stop.
    for (int i = 0; i < RobotPanel::kLogLines + 100; ++i) p.emergencyStop();
    QCOMPARE(p.eventLog()->document()->blockCount(), RobotPanel::kLogLines);
    QVERIFY(p.eventLog()->document()->lastBlock().text().contains(QStringLiteral("disconnected, nothing to stop")));

    p.actionButton(A::connect)->click();
    EXPECT_STATE(p, S::connected);
    p.actionButton(A::initialize)->click();
    EXPECT_STATE(p, S::ready);
    QTRY_VERIFY2_WITH_TIMEOUT(
        p.poseLabel()->text().contains(QStringLiteral("x 10.00, y -20.00, z 5.00 mm; rotated 30.00° about (0.000, 0.000, 1.000)")),
        qPrintable(p.poseLabel()->text()), kWaitMs);
    p.setLink(nullptr);  // destroys the link (it stops the robot first) and frees the settings
    QCOMPARE(p.state(), S::disconnected);
    QVERIFY(p.hostEdit()->isEnabled());
    QCOMPARE(buttonMismatches(p, S::disconnected), QString());
  }

  // Residuals of a closed form: image points = robot points scaled by (1 + e) about their centroid, then
  // moved rigidly. The best rigid fit keeps the centroid and the orientation, so marker i is off by
  // e · |p_i − centroid|.
  void handEyeResidualsArePerMarker() {
    const std::vector<engine::Vec3> robotPoints{{0, 0, 0}, {0.040, 0, 0}, {0, 0.060, 0}, {0, 0, 0.080}, {0.030, 0.030, 0.030}};
    const double e = 0.002;
    engine::Vec3 centroid = engine::Vec3::Zero();
    for (const auto& q : robotPoints) centroid += q / static_cast<double>(robotPoints.size());
    const Eigen::Isometry3d move = Eigen::Translation3d(0.1, -0.05, 0.2) * Eigen::AngleAxisd(0.7, engine::Vec3(1, 2, 3).normalized());
    std::vector<engine::Vec3> imagePoints;
    std::vector<double> expectedMm;
    for (const auto& q : robotPoints) {
      imagePoints.push_back(move * (centroid + (1 + e) * (q - centroid)));
      expectedMm.push_back(e * (q - centroid).norm() * 1e3);
    }
    const auto result = io::calibrateHandEye(robotPoints, imagePoints);
    QVERIFY2(result.ok(), result.ok() ? "" : result.error().c_str());
    RobotPanel p;
    const QStringList names{QStringLiteral("HolderMarker1"), QStringLiteral("HolderMarker2"), QStringLiteral("HolderMarker3"),
                            QStringLiteral("HolderMarker4"), QStringLiteral("HolderMarker5")};
    p.showHandEye(*result, names);
    QTableWidget* t = p.handEyeTable();
    QCOMPARE(t->rowCount(), 5);
    const int worst = static_cast<int>(std::max_element(expectedMm.begin(), expectedMm.end()) - expectedMm.begin());
    double sumSq = 0;
    for (int i = 0; i < 5; ++i) {
      QCOMPARE(t->item(i, 0)->text(), names[i]);
      const double shown = t->item(i, 1)->text().toDouble();
      QVERIFY2(std::abs(shown - expectedMm[static_cast<std::size_t>(i)]) <= 0.0006,
               qPrintable(QStringLiteral("%1: %2 vs %3").arg(names[i]).arg(shown).arg(expectedMm[static_cast<std::size_t>(i)])));
      QCOMPARE(t->item(i, 1)->font().bold(), i == worst);
      sumSq += expectedMm[static_cast<std::size_t>(i)] * expectedMm[static_cast<std::size_t>(i)];
    }
    const double rms = std::sqrt(sumSq / 5);
    QVERIFY2(p.handEyeLabel()->text().contains(QStringLiteral("RMS %1 mm").arg(rms, 0, 'f', 3)) &&
                 p.handEyeLabel()->text().contains(names[worst]),
             qPrintable(p.handEyeLabel()->text()));
    p.clearHandEye();
    QCOMPARE(t->rowCount(), 0);
  }

  // The tracker group follows a real receiver: the simulated robot streams its holder's markers as POINT.
  void trackerHealthComesFromTheReceiver() {
    io::RobotSimOptions options;
    options.holderMarkers = {{0.01, 0, 0}, {0, 0.01, 0}, {0, 0, 0.01}};
    auto server = io::RobotSimServer::start(options);
    QVERIFY2(server.ok(), server.ok() ? "" : server.error().c_str());
    RobotPanel p;
    QVERIFY(p.trackerLabel()->text().contains(QStringLiteral("none")));
    io::TrackerConfig config;
    config.port = (*server)->port();
    auto tracker = io::TrackerReceiver::start(config);
    QVERIFY2(tracker.ok(), tracker.ok() ? "" : tracker.error().c_str());
    p.setTracker(tracker->get());
    QTRY_VERIFY2_WITH_TIMEOUT(p.trackerLabel()->text().contains(QStringLiteral("Tracker: connected; fresh")),
                              qPrintable(p.trackerLabel()->text()), kWaitMs);
    (*server)->stop();  // no more data: stale
    QTRY_VERIFY2_WITH_TIMEOUT(p.trackerLabel()->text().contains(QStringLiteral("STALE")), qPrintable(p.trackerLabel()->text()),
                              kWaitMs);
    p.setTracker(nullptr);
    QVERIFY(p.trackerLabel()->text().contains(QStringLiteral("none")));
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  RobotPanelTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "robot_panel_test.moc"
