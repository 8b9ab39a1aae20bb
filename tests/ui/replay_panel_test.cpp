// The Replay step's panel on recordings another program wrote: the sqlite3 command-line tool builds them
// from tests/data/recordings/hand_written_v1.sql (the CLI's replay test file) and
// replay_panel_additions_v1.sql, written by hand to docs/recording-format.md. Every expected number is
// one those files insert: the summary, the rows at or before a time, the times steps land on, the CSV's
// values in mm; the re-simulation runs the scenario the file holds and is compared with the engine's own
// run of that scenario.
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QProcess>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTextStream>
#include <cmath>
#include <set>

#include "needlesteer/io/recording/recording_writer.hpp"
#include "needlesteer/io/files/scenario_file.hpp"
#include "needlesteer/ui/replay_panel.hpp"
#include "needlesteer/ui/task_runner.hpp"

using namespace needlesteer;
using needlesteer::ui::ReplayPanel;
using needlesteer::ui::ResimulationParameters;

namespace {

// The data folder by the path CMake gives (__FILE__ may be relative, as ccache's base_dir makes it).
const QString kData = QStringLiteral(NEEDLESTEER_TEST_DATA_DIR "/recordings/");

QString outputDir() {
  QDir().mkpath(QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR));
  return QStringLiteral(NEEDLESTEER_TEST_OUTPUT_DIR);
}

// Runs the sqlite3 tool on `file` with the given dot-commands / SQL; returns its error output, empty on success.
QString runSqlite(const QString& file, const QStringList& commands) {
  QProcess p;
  p.start(QStringLiteral("sqlite3"), QStringList{QStringLiteral("-bail"), file} + commands);
  if (!p.waitForFinished(30000)) {
    p.kill();
    p.waitForFinished();
    return QStringLiteral("sqlite3 did not finish");
  }
  if (p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0)
    return QStringLiteral("sqlite3 failed: ") + QString::fromLocal8Bit(p.readAllStandardError());
  return {};
}

// The rows of a CSV file by its header's column names.
struct Csv {
  QStringList header;
  std::vector<QStringList> rows;
  double value(std::size_t row, const QString& column) const {
    return rows.at(row).at(header.indexOf(column)).toDouble();
  }
};

Csv readCsv(const QString& path) {
  Csv csv;
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return csv;
  QTextStream in(&f);
  csv.header = in.readLine().split(QLatin1Char(','));
  while (!in.atEnd()) {
    const QString line = in.readLine();
    if (!line.isEmpty()) csv.rows.push_back(line.split(QLatin1Char(',')));
  }
  return csv;
}

bool near(double a, double b, double tol = 1e-12) { return std::abs(a - b) <= tol; }

int distinctColours(const QImage& img) {
  std::set<QRgb> colours;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) colours.insert(img.pixel(x, y));
  return int(colours.size());
}

// What the simulationShown signal carried last.
struct Shown {
  int count = 0;
  std::vector<Eigen::Vector3d> needle;
  Eigen::Matrix3Xd tissue;
  engine::Scenario scenario;
};

void listen(ReplayPanel& panel, Shown& shown) {
  QObject::connect(&panel, &ReplayPanel::simulationShown, &panel,
                   [&shown](const std::vector<Eigen::Vector3d>& n, const Eigen::Matrix3Xd& t, const engine::Scenario& s) {
                     ++shown.count;
                     shown.needle = n;
                     shown.tissue = t;
                     shown.scenario = s;
                   });
}

}  // namespace

class ReplayPanelTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(tmp_.isValid());
    if (QStandardPaths::findExecutable(QStringLiteral("sqlite3")).isEmpty())
      QSKIP("the sqlite3 command-line tool (Debian package sqlite3) is needed to write the test recordings");
    recording_ = tmp_.filePath(QStringLiteral("hand_written.nsrec"));
    const QString err = runSqlite(recording_, {QStringLiteral(".read ") + kData + QStringLiteral("hand_written_v1.sql"),
                                               QStringLiteral(".read ") + kData + QStringLiteral("replay_panel_additions_v1.sql")});
    QVERIFY2(err.isEmpty(), qPrintable(err));
  }

  void summaryIsWhatTheFileHolds() {
    ReplayPanel panel;
    QVERIFY(!panel.hasRecording());
    QVERIFY(!panel.playButton()->isEnabled());
    QSignalSpy opened(&panel, &ReplayPanel::recordingOpened);
    QVERIFY2(panel.openRecording(recording_), qPrintable(panel.errorText()));
    QCOMPARE(opened.count(), 1);
    QVERIFY(panel.errorText().isEmpty());
    const io::RecordingSummary& s = panel.summary();
    QCOMPARE(s.duration, 0.040);  // the "reached" status event
    QCOMPARE(s.commands, std::size_t(3));
    QCOMPARE(s.frames, std::size_t(2));
    QCOMPARE(s.controllerStates, std::size_t(3));
    QCOMPARE(s.simulationStates, std::size_t(2));
    QVERIFY(s.finalError && near(*s.finalError, 0.00042));
    QCOMPARE(QString::fromStdString(s.status), QStringLiteral("reached"));
    QCOMPARE(s.dropped, std::size_t(5));
    const QString text = panel.summaryText();
    for (const QString& part : {QStringLiteral("0.040 s"), QStringLiteral("<b>3</b> commands"), QStringLiteral("<b>2</b> frames"),
                                QStringLiteral("0.42 mm"), QStringLiteral("<b>reached</b>"), QStringLiteral("5 samples dropped"),
                                QStringLiteral("2026-12-13T04:30:00.000Z")})
      QVERIFY2(text.contains(part), qPrintable(part + QStringLiteral(" not in: ") + text));
    // The slider counts milliseconds of the 40 ms.
    QCOMPARE(panel.timeSlider()->maximum(), 40);
    // The plot: (depth, tip error) of the three controller states, in mm.
    const auto pts = panel.errorDepthPoints();
    QCOMPARE(pts.size(), std::size_t(3));
    const double depth[] = {0.2, 0.4, 0.6}, error[] = {0.31, 0.38, 0.42};
    for (int i = 0; i < 3; ++i) {
      QVERIFY2(near(pts[i].x(), depth[i], 1e-9) && near(pts[i].y(), error[i], 1e-9), qPrintable(QString::number(i)));
    }
    // All three states have the needle in (depth > 0): the recorded mean is theirs.
    QVERIFY(panel.recordedMeanError() && near(*panel.recordedMeanError(), (0.00031 + 0.00038 + 0.00042) / 3));
  }

  void seekShowsTheRowsAtOrBeforeTheTime() {
    ReplayPanel panel;
    Shown shown;
    listen(panel, shown);
    QVERIFY(panel.openRecording(recording_));
    // The lead's views may sit behind a queued connection: the snapshot's type is registered.
    QSignalSpy snapshots(&panel, &ReplayPanel::snapshotChanged);
    QVERIFY(snapshots.isValid());
    int queued = 0;
    double queuedTime = -1;
    QObject receiver;
    connect(&panel, &ReplayPanel::snapshotChanged, &receiver,
            [&](const io::RecordingSnapshot& s) {
              ++queued;
              queuedTime = s.time;
            },
            Qt::QueuedConnection);

    // Through the slider (ms), as a user drags it.
    panel.timeSlider()->setValue(25);
    QCOMPARE(panel.currentTime(), 0.025);
    QCOMPARE(snapshots.count(), 1);
    const io::RecordingSnapshot& s = panel.currentSnapshot();
    QVERIFY(s.controllerState && s.command && s.pose && s.observation && s.simulationState && s.frame);
    QCOMPARE(s.controllerState->command, 1);  // t = 0.0212
    QVERIFY(near(s.controllerState->tipError, 0.00038));
    QVERIFY(near(s.controllerState->depth, 0.0004));
    QCOMPARE(s.controllerState->time, 0.0212);
    QCOMPARE(s.command->command, 1);
    QVERIFY(s.command->target && near(s.command->target->position.x(), 0.0002));
    QCOMPARE(s.pose->time, 0.015);
    QCOMPARE(s.observation->markers.size(), std::size_t(2));
    QCOMPARE(s.simulationState->command, 0);  // t = 0.0106; the next is at 0.0318
    QCOMPARE(s.frame->frameIndex, 0);
    QVERIFY2(panel.stateText().contains(QStringLiteral("0.38 mm")) && panel.stateText().contains(QStringLiteral("0.4 mm")),
             qPrintable(panel.stateText()));
    QVERIFY(near(panel.markerDepthMm(), 0.4, 1e-9));

    // The simulation state with its scenario, for the 3D view: the blobs' values.
    QCOMPARE(shown.count, 1);  // none at the open: the first state is at t = 0.0106
    QCOMPARE(shown.needle.size(), std::size_t(3));
    QCOMPARE(shown.needle[0], Eigen::Vector3d(-0.010, 0.030, 0.005));
    QCOMPARE(shown.needle[2], Eigen::Vector3d(0.0002, 0.030, 0.005));
    QCOMPARE(shown.tissue.cols(), Eigen::Index(135));
    QCOMPARE(shown.tissue.cols(), Eigen::Index(engine::sceneDescription(shown.scenario.plant).mesh.nodeCount()));
    QCOMPARE(shown.tissue(0, 134), 1 * 134 * 1e-6);
    QCOMPARE(shown.tissue(1, 7), -1 * 1e-5);
    QCOMPARE(shown.tissue(2, 7), 0.0);
    QCOMPARE(shown.scenario.name, std::string("replay-short"));

    // A time between rows, by the public call.
    QVERIFY(panel.seek(0.0318));
    QCOMPARE(panel.currentSnapshot().controllerState->command, 2);
    QCOMPARE(panel.currentSnapshot().simulationState->command, 2);
    QCOMPARE(shown.needle[2], Eigen::Vector3d(0.0006, 0.03002, 0.005));
    QCOMPARE(shown.tissue(0, 134), 2 * 134 * 1e-6);
    QTRY_COMPARE(queued, 2);
    QCOMPARE(queuedTime, 0.0318);
  }

  void stepsLandOnTheRecordedTimes() {
    ReplayPanel panel;
    QVERIFY(panel.openRecording(recording_));
    QCOMPARE(panel.currentTime(), 0.0);
    // Times with a row: 0 (event, frame), 0.0106, 0.015, 0.020, 0.0212, 0.0318, 0.0333, 0.035, 0.040.
    QVERIFY(panel.stepForward());
    QCOMPARE(panel.currentTime(), 0.0106);
    QCOMPARE(panel.currentSnapshot().controllerState->command, 0);
    QVERIFY(panel.stepForward());
    QCOMPARE(panel.currentTime(), 0.015);
    QCOMPARE(panel.currentSnapshot().pose->time, 0.015);
    QVERIFY(panel.seek(0.025));
    QVERIFY(panel.stepForward());
    QCOMPARE(panel.currentTime(), 0.0318);
    QCOMPARE(panel.currentSnapshot().command->command, 2);
    QVERIFY(!panel.currentSnapshot().command->target);  // the row with only dX
    QVERIFY(panel.stepBackward());
    QCOMPARE(panel.currentTime(), 0.0212);
    QCOMPARE(panel.currentSnapshot().controllerState->command, 1);
    // The button does the same.
    QTest::mouseClick(panel.stepBackButton(), Qt::LeftButton);
    QCOMPARE(panel.currentTime(), 0.020);
    QVERIFY(panel.seek(0.040));
    QVERIFY(!panel.stepForward());  // nothing after the end
    QCOMPARE(panel.currentTime(), 0.040);
  }

  void playsAtFourTimesTheSpeed() {
    ReplayPanel panel;
    QVERIFY(panel.openRecording(recording_));
    QVERIFY(panel.setSpeed(4.0));
    QVERIFY(!panel.setSpeed(3.0));
    QCOMPARE(panel.speed(), 4.0);
    panel.play();
    QVERIFY(panel.playing());
    QCOMPARE(panel.playButton()->text(), QStringLiteral("Pause"));
    // One tick of 5 ms of wall time is 20 ms of recording.
    QVERIFY(panel.advance(0.005));
    QCOMPARE(panel.currentTime(), 0.020);
    QCOMPARE(panel.currentSnapshot().controllerState->command, 0);
    QVERIFY(panel.currentSnapshot().observation.has_value());  // recorded at exactly 0.020
    // The timer plays it to the end and stops there.
    QTRY_VERIFY(panel.atEnd());
    QVERIFY(!panel.playing());
    QCOMPARE(panel.currentTime(), 0.040);
    QCOMPARE(panel.currentSnapshot().controllerState->command, 2);
    QCOMPARE(panel.timeSlider()->value(), 40);
    QCOMPARE(panel.playButton()->text(), QStringLiteral("Play"));
    // Play at the end starts again from the beginning.
    panel.play();
    QCOMPARE(panel.currentTime(), 0.0);
    panel.pause();
    QVERIFY(!panel.playing());
  }

  void exportsCsvInMillimetres() {
    ReplayPanel panel;
    QVERIFY(panel.openRecording(recording_));
    const QString folder = tmp_.filePath(QStringLiteral("csv"));
    QSignalSpy exported(&panel, &ReplayPanel::csvExported);
    const QStringList files = panel.exportCsv(folder);
    QVERIFY2(panel.errorText().isEmpty(), qPrintable(panel.errorText()));
    QCOMPARE(exported.count(), 1);
    QCOMPARE(files.size(), 7);
    for (const QString& f : files) QVERIFY2(QFileInfo::exists(f), qPrintable(f));
    const QString states = folder + QStringLiteral("/controller_states.csv");
    QVERIFY(files.contains(states));
    const Csv csv = readCsv(states);
    QCOMPARE(csv.rows.size(), std::size_t(3));
    QVERIFY(csv.header.contains(QStringLiteral("tip_error_mm")));
    QVERIFY(near(csv.value(2, QStringLiteral("tip_error_mm")), 0.42, 1e-12));
    QVERIFY(near(csv.value(1, QStringLiteral("depth_mm")), 0.4, 1e-12));
    QVERIFY(near(csv.value(0, QStringLiteral("t_s")), 0.0106, 1e-15));
    const Csv poses = readCsv(folder + QStringLiteral("/robot_poses.csv"));
    QVERIFY(near(poses.value(0, QStringLiteral("x_mm")), 0.1, 1e-12));
    // The panel says what it wrote.
    QVERIFY2(panel.exportText().contains(QStringLiteral("7 CSV files")) && panel.exportText().contains(QStringLiteral("controller_states.csv")),
             qPrintable(panel.exportText()));
    // A folder that cannot be made is an error, shown.
    QFile blocker(tmp_.filePath(QStringLiteral("a_file")));
    QVERIFY(blocker.open(QIODevice::WriteOnly));
    blocker.close();
    QVERIFY(panel.exportCsv(tmp_.filePath(QStringLiteral("a_file/csv"))).isEmpty());
    QVERIFY2(panel.errorText().contains(QStringLiteral("a_file")), qPrintable(panel.errorText()));
  }

  void badFilesShowAnErrorAndKeepTheRecording() {
    ReplayPanel panel;
    QSignalSpy errors(&panel, &ReplayPanel::errorShown);
    QVERIFY(!panel.openRecording(tmp_.filePath(QStringLiteral("missing.nsrec"))));
    QVERIFY2(panel.errorText().contains(QStringLiteral("missing.nsrec")), qPrintable(panel.errorText()));
    QVERIFY(!panel.hasRecording());
    QVERIFY(panel.openRecording(recording_));
    QVERIFY(panel.seek(0.025));

    // Text, not SQLite.
    const QString text = tmp_.filePath(QStringLiteral("notes.nsrec"));
    {
      QFile f(text);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("this is not a recording, only a text file that is long enough to have a header's worth of bytes "
              "in it, so SQLite reads it and says what it is not.\n");
    }
    QVERIFY(!panel.openRecording(text));
    QVERIFY2(panel.errorText().contains(text), qPrintable(panel.errorText()));
    QVERIFY2(panel.errorText().contains(QStringLiteral("not an SQLite file")), qPrintable(panel.errorText()));
    // SQLite, but another program's.
    const QString other = tmp_.filePath(QStringLiteral("other.db"));
    QVERIFY(runSqlite(other, {QStringLiteral("CREATE TABLE t (a INTEGER); INSERT INTO t VALUES (1);")}).isEmpty());
    QVERIFY(!panel.openRecording(other));
    QVERIFY2(panel.errorText().contains(QStringLiteral("not a NeedleSteer recording")), qPrintable(panel.errorText()));
    // Damaged: a simulation state whose node count is not its BLOB's size / 24.
    const QString damaged = tmp_.filePath(QStringLiteral("damaged.nsrec"));
    QVERIFY(QFile::copy(recording_, damaged));
    QVERIFY(runSqlite(damaged, {QStringLiteral("UPDATE simulation_states SET tissue_nodes = 1000000000 WHERE seq = 1;")}).isEmpty());
    QVERIFY(!panel.openRecording(damaged));
    QVERIFY2(panel.errorText().contains(QStringLiteral("damaged")) && panel.errorText().contains(damaged),
             qPrintable(panel.errorText()));
    QCOMPARE(errors.count(), 4);

    // Nothing lost: the recording open before is still shown, at its time, and still plays.
    QCOMPARE(panel.recordingPath(), recording_);
    QCOMPARE(panel.summary().commands, std::size_t(3));
    QCOMPARE(panel.currentTime(), 0.025);
    QCOMPARE(panel.currentSnapshot().controllerState->command, 1);
    QVERIFY(panel.stepForward());
    QCOMPARE(panel.currentTime(), 0.0318);
    // A good open clears the error.
    QVERIFY(panel.openRecording(recording_));
    QVERIFY(panel.errorText().isEmpty());
  }

  void resimulatesTheRecordedScenario() {
    ReplayPanel panel;
    QVERIFY(panel.openRecording(recording_));
    // The scenario the file holds: the paper's with 30 commands on an 8 x 4 x 2 cell foam.
    QVERIFY2(panel.scenario().has_value(), qPrintable(panel.scenarioError()));
    const engine::Scenario& s = *panel.scenario();
    QCOMPARE(s.name, std::string("replay-short"));
    QCOMPARE(s.maxCommands, 30);
    QCOMPARE(s.plant.cells, (std::array<int, 3>{8, 4, 2}));
    QCOMPARE(s.controller.cells, (std::array<int, 3>{8, 4, 2}));
    QCOMPARE(s.plant.tissueE, 1300.0);  // the paper's, docs/scenario-format.md
    // The boxes, prefilled from the controller of that scenario.
    const ResimulationParameters shown = panel.resimulationParameters();
    QCOMPARE(shown.tissueE, 1300.0);
    QCOMPARE(shown.muN, 0.1);
    QCOMPARE(shown.dN, 0.007);
    QCOMPARE(shown.eta, 0.2);
    QCOMPARE(shown.maxSpeed, 0.025);
    QCOMPARE(shown.maxCommands, 30);
    QVERIFY(panel.resimulateButton()->isEnabled());

    // A softer controller, 20 commands.
    ResimulationParameters p = shown;
    p.tissueE = 1040;
    p.maxCommands = 20;
    std::optional<engine::ClosedLoopReport> got;
    connect(&panel, &ReplayPanel::resimulated, &panel, [&got](const engine::ClosedLoopReport& r) { got = r; });
    QSignalSpy spy(&panel, &ReplayPanel::resimulated);
    QVERIFY(panel.resimulate(p));
    QVERIFY(!panel.resimulate(p));  // one at a time
    QVERIFY(panel.errorText().contains(QStringLiteral("already running")));
    panel.tasks()->waitForIdle();
    QCOMPARE(spy.count(), 1);
    QVERIFY(got.has_value());
    QCOMPARE(got->commands, 20);
    QCOMPARE(got->samples.size(), std::size_t(20));
    QCOMPARE(QString::fromStdString(got->status), QStringLiteral("progressing"));  // max_commands reached
    QVERIFY(got->finite);
    // The very run the engine makes of that scenario (synchronous mode is deterministic).
    engine::Scenario expected = s;
    expected.controller.tissueE = 1040;
    expected.maxCommands = 20;
    auto direct = engine::runClosedLoop(expected);
    QVERIFY(direct.ok());
    QCOMPARE(direct->samples.size(), got->samples.size());
    for (std::size_t i = 0; i < got->samples.size(); ++i) QCOMPARE(got->samples[i].tipError, direct->samples[i].tipError);
    QCOMPARE(got->meanError, direct->meanError);
    // Shown next to the recorded values.
    const QString table = panel.comparisonText();
    QVERIFY2(table.contains(QString::number(got->samples.back().tipError * 1e3, 'f', 3)), qPrintable(table));
    QVERIFY2(table.contains(QStringLiteral("0.420")), qPrintable(table));  // recorded final
    QVERIFY2(table.contains(QStringLiteral("0.370")), qPrintable(table));  // recorded mean of 0.31, 0.38, 0.42
    QVERIFY(table.contains(QStringLiteral(">20<")));
    // Drawn over the recorded curve, and the boxes show what ran.
    const auto resimPts = panel.resimulatedPoints();
    QCOMPARE(resimPts.size(), std::size_t(20));
    QCOMPARE(resimPts.back().y(), got->samples.back().tipError * 1e3);
    QCOMPARE(resimPts.back().x(), got->samples.back().depth * 1e3);
    QCOMPARE(panel.resimulationParameters().tissueE, 1040.0);
    QCOMPARE(panel.resimulationParameters().maxCommands, 20);

    // Cancelled: the observer stops the run; it reports "cancelled".
    p.maxCommands = 3000;
    QVERIFY(panel.resimulate(p));
    panel.cancelResimulation();
    panel.tasks()->waitForIdle();
    QCOMPARE(spy.count(), 2);
    QCOMPARE(QString::fromStdString(got->status), QStringLiteral("cancelled"));
    QVERIFY(got->commands < 3000);
    QVERIFY(panel.resimulateButton()->isEnabled());

    // Bad parameters are named, nothing starts.
    p.muN = 1.5;
    QVERIFY(!panel.resimulate(p));
    QVERIFY2(panel.errorText().contains(QStringLiteral("controller.mu_n")), qPrintable(panel.errorText()));
    QCOMPARE(spy.count(), 2);
  }

  void theScenarioALiveSessionRecordsIsTheOneReplayed() {
    // As the live guidance writes it: RecordingMetadata::scenarioJson = io::toScenarioJson(scenario).
    engine::Scenario s = engine::paperScenario();
    s.name = "live-session";
    s.maxCommands = 77;
    s.eta = 0.35;
    s.maxSpeed = 0.0125;
    s.trajectory = engine::paperTrajectory(0.06, 0.004 / 3, 9);
    s.obstacle.center = {0.05, 0.029, 0.005};
    s.obstacle.radius = 1.0 / 700;
    s.plant.cells = {12, 4, 2};
    s.plant.markerNoise = 1e-4 / 3;
    s.plant.markerSeed = 12345;
    s.plant.markerLatency = 2;
    s.controller.tissueE = 1234.5678;
    s.controller.muN = 0.123456789;
    s.controller.dN = 0.0123456789;
    s.controller.solver = engine::TissueSolverMode::exact;
    s.loop = engine::LoopMode::threaded;
    s.robotTicks = 3;
    io::RecordingMetadata meta;
    meta.scenarioJson = io::toScenarioJson(s);
    const std::string path = tmp_.filePath(QStringLiteral("live.nsrec")).toStdString();
    {
      auto writer = io::RecordingWriter::create(path, meta);
      QVERIFY2(writer.ok(), writer.ok() ? "" : writer.error().c_str());
      io::ControllerStateSample c;
      c.time = 0.01;
      c.tipError = 0.0005;
      c.depth = 0.001;
      (*writer)->add(c);
      QVERIFY((*writer)->close().ok());
    }
    ReplayPanel panel;
    QVERIFY2(panel.openRecording(QString::fromStdString(path)), qPrintable(panel.errorText()));
    QVERIFY2(panel.scenario().has_value(), qPrintable(panel.scenarioError()));
    const engine::Scenario& r = *panel.scenario();
    QCOMPARE(r.name, s.name);
    QCOMPARE(r.maxCommands, s.maxCommands);
    QCOMPARE(r.eta, s.eta);
    QCOMPARE(r.maxSpeed, s.maxSpeed);
    QCOMPARE(r.trajectory.size(), s.trajectory.size());
    for (std::size_t i = 0; i < s.trajectory.size(); ++i) QCOMPARE(r.trajectory[i], s.trajectory[i]);
    QCOMPARE(r.obstacle.center, s.obstacle.center);
    QCOMPARE(r.obstacle.radius, s.obstacle.radius);
    QCOMPARE(r.plant.cells, s.plant.cells);
    QCOMPARE(r.plant.markerNoise, s.plant.markerNoise);
    QCOMPARE(r.plant.markerSeed, s.plant.markerSeed);
    QCOMPARE(r.plant.markerLatency, s.plant.markerLatency);
    QCOMPARE(r.controller.tissueE, s.controller.tissueE);
    QCOMPARE(r.controller.muN, s.controller.muN);
    QCOMPARE(r.controller.dN, s.controller.dN);
    QVERIFY(r.controller.solver == s.controller.solver);
    QVERIFY(r.loop == s.loop);
    QCOMPARE(r.robotTicks, s.robotTicks);
    // Left alone, the boxes give back the exact values, not their rounded display.
    const ResimulationParameters p = panel.resimulationParameters();
    QCOMPARE(p.tissueE, 1234.5678);
    QCOMPARE(p.muN, 0.123456789);
    QCOMPARE(p.dN, 0.0123456789);
    QCOMPARE(p.maxCommands, 77);
  }

  void screenshot() {
    ReplayPanel panel;
    panel.resize(520, 900);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QVERIFY(panel.openRecording(recording_));
    QVERIFY(panel.seek(0.025));
    ResimulationParameters p = panel.resimulationParameters();
    p.maxCommands = 10;
    QVERIFY(panel.resimulate(p));
    panel.tasks()->waitForIdle();
    QTest::qWait(50);
    const QImage shot = panel.grab().toImage();
    QVERIFY(shot.save(outputDir() + QStringLiteral("/replay_panel.png")));
    QVERIFY2(distinctColours(shot) > 50, qPrintable(QString::number(distinctColours(shot))));
  }

 private:
  QTemporaryDir tmp_;
  QString recording_;
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  ReplayPanelTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "replay_panel_test.moc"
