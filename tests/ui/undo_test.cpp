// Trajectory editing: every command undone and redone restores the exact control points; drags of one point
// merge into one step; the curve's length against closed forms; the dirty flag follows the history; autosave
// writes a recovery case that opens to the same case.
#include <QCoreApplication>
#include <QDir>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/trajectory_commands.hpp"

using namespace needlesteer;
using namespace needlesteer::ui;
using io::PointMm;

class UndoTest : public QObject {
  Q_OBJECT
 private slots:
  void everyEditUndoesAndRedoesExactly() {
    CaseDocument doc;
    QUndoStack* stack = doc.undoStack();
    // Values with every bit of the mantissa used, so that any recomputation would show.
    const PointMm a{1.0 / 3.0, 30.0 + 1e-13, 5.0}, b{40.0, std::sqrt(2.0) * 20, 5.0}, c{80.0, 40.0, M_PI};
    const PointMm mid{20.0, 31.0, 5.0}, moved{79.5, 41.25, 5.0 - 1.0 / 7.0};
    std::vector<std::vector<PointMm>> states{{}};
    auto push = [&](QUndoCommand* cmd) {
      stack->push(cmd);
      states.push_back(doc.data().trajectory.controlPoints);
    };
    push(new AddControlPointCommand(&doc, a));
    push(new AddControlPointCommand(&doc, c));
    push(new InsertControlPointCommand(&doc, 1, b));
    push(new InsertControlPointCommand(&doc, 1, mid));
    push(new MoveControlPointCommand(&doc, 3, moved));
    push(new DeleteControlPointCommand(&doc, 1));
    push(new SetTrajectoryCommand(&doc, {c, a}, io::TrajectorySource::Thread, QStringLiteral("from thread")));
    QCOMPARE(stack->count(), 7);
    QCOMPARE(states[4], (std::vector<PointMm>{a, mid, b, c}));
    QCOMPARE(states[5], (std::vector<PointMm>{a, mid, b, moved}));
    QCOMPARE(states[6], (std::vector<PointMm>{a, b, moved}));
    QCOMPARE(doc.data().trajectory.source, io::TrajectorySource::Thread);
    for (int i = 6; i >= 0; --i) {
      stack->undo();
      QCOMPARE(doc.data().trajectory.controlPoints, states[static_cast<size_t>(i)]);
    }
    QCOMPARE(doc.data().trajectory.source, io::TrajectorySource::None);
    QVERIFY(doc.data().trajectory.curve.empty());
    for (int i = 1; i <= 7; ++i) {
      stack->redo();
      QCOMPARE(doc.data().trajectory.controlPoints, states[static_cast<size_t>(i)]);
    }
    // The curve passes through the control points exactly, first and last.
    QCOMPARE(doc.data().trajectory.curve.front(), c);
    QCOMPARE(doc.data().trajectory.curve.back(), a);
  }

  void dragsOfOnePointMergeIntoOneStep() {
    CaseDocument doc;
    QUndoStack* stack = doc.undoStack();
    stack->push(new AddControlPointCommand(&doc, {0, 0, 0}));
    stack->push(new AddControlPointCommand(&doc, {10, 0, 0}));
    for (int k = 1; k <= 20; ++k) stack->push(new MoveControlPointCommand(&doc, 1, {10.0, 0.25 * k, 0}));
    QCOMPARE(stack->count(), 3);
    QCOMPARE(doc.data().trajectory.controlPoints[1], (PointMm{10.0, 5.0, 0}));
    stack->push(new MoveControlPointCommand(&doc, 0, {0, 1, 0}));  // another point: a new step
    QCOMPARE(stack->count(), 4);
    stack->undo();
    stack->undo();
    QCOMPARE(doc.data().trajectory.controlPoints, (std::vector<PointMm>{{0, 0, 0}, {10, 0, 0}}));
  }

  void lengthAndCurvatureAgainstClosedForm() {
    CaseDocument doc;
    // A straight 3-4-5 polyline: length 25 mm, no curvature.
    doc.undoStack()->push(new SetTrajectoryCommand(&doc, {{0, 0, 0}, {15, 20, 0}}, io::TrajectorySource::Manual,
                                                   QStringLiteral("line")));
    QCOMPARE(doc.metrics().lengthMm, 25.0);
    QVERIFY(doc.metrics().maxCurvature < 1e-12);
    // Control points on a half circle of radius 30: the spline's length within 0.5 % of π·30 and its
    // curvature near 1/30.
    std::vector<PointMm> half;
    for (int i = 0; i <= 12; ++i) half.push_back({30 * std::cos(M_PI * i / 12), 30 * std::sin(M_PI * i / 12), 5});
    doc.undoStack()->push(new SetTrajectoryCommand(&doc, half, io::TrajectorySource::Manual, QStringLiteral("arc")));
    const double arc = M_PI * 30;
    QVERIFY2(std::abs(doc.metrics().lengthMm - arc) < 0.005 * arc, qPrintable(QString::number(doc.metrics().lengthMm)));
    QVERIFY2(std::abs(doc.metrics().maxCurvature - 1.0 / 30) < 0.1 / 30,
             qPrintable(QString::number(doc.metrics().maxCurvature)));
  }

  void centerlineControlPointsLieOnIt() {
    std::vector<PointMm> line;
    for (int i = 0; i <= 320; ++i) line.push_back({0.25 * i, 30, 5});  // 80 mm, a point every 0.25 mm
    const auto cps = controlPointsFromCenterline(line, 10.0);
    QCOMPARE(cps.size(), size_t(9));
    for (size_t i = 0; i < cps.size(); ++i) QCOMPARE(cps[i][0], 10.0 * double(i));
    // A click on the segment between points 2 and 3 is inserted at 3; far away, it is appended.
    QCOMPARE(insertionIndex(cps, {25.0, 31.0, 5}, 2.0), 3);
    QCOMPARE(insertionIndex(cps, {25.0, 40.0, 5}, 2.0), 9);
  }

  void dirtyFlagFollowsTheHistoryAndAutosaveRecovers() {
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    CaseDocument::setRecoveryPath(tmp.filePath(QStringLiteral("recovery.nscase")));
    CaseDocument doc;
    QVERIFY(!doc.isDirty());
    doc.undoStack()->push(new AddControlPointCommand(&doc, {1, 2, 3}));
    QVERIFY(doc.isDirty());
    doc.undoStack()->undo();
    QVERIFY(!doc.isDirty());
    doc.undoStack()->redo();
    doc.undoStack()->push(new AddControlPointCommand(&doc, {4, 5, 6}));
    QVERIFY(!CaseDocument::hasRecovery());
    // Autosave by its timer: one second, and the test waits for the file.
    doc.setAutosaveInterval(1);
    QTRY_VERIFY_WITH_TIMEOUT(CaseDocument::hasRecovery(), 10000);
    doc.setAutosaveInterval(0);
    CaseDocument restored;
    QCOMPARE(restored.open(CaseDocument::recoveryPath()), QString());
    QVERIFY(restored.data() == doc.data());
    QCOMPARE(CaseDocument::recoveryOrigin(), QString());
    // A restored case is unsaved and is not the recovery folder (which saving removes).
    QVERIFY(restored.isDirty());
    QCOMPARE(restored.filePath(), QString());
    // A real save clears the dirty flag and the recovery case.
    const QString file = tmp.filePath(QStringLiteral("plan.nscase"));
    QCOMPARE(doc.save(file), QString());
    QVERIFY(!doc.isDirty());
    QVERIFY(!CaseDocument::hasRecovery());
    CaseDocument reopened;
    QCOMPARE(reopened.open(file), QString());
    QVERIFY(reopened.data() == doc.data());
    QCOMPARE(reopened.metrics().lengthMm, doc.metrics().lengthMm);
    // An error opening names the file.
    const QString error = reopened.open(tmp.filePath(QStringLiteral("missing.nscase")));
    QVERIFY2(error.contains(QStringLiteral("missing.nscase")), qPrintable(error));
  }
};

QTEST_GUILESS_MAIN(UndoTest)

#include "undo_test.moc"
