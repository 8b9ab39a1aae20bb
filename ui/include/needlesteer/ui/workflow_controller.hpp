#pragma once
// The workflow's background work, without any widget (the logic half of 3D Slicer's logic/widget split):
// importing an image or the demo phantom, scanning a DICOM folder, segmenting, meshing, the closed-loop dry
// run and reading a saved case's image again. Each builds the io/engine call, runs it on the TaskRunner and,
// back on the GUI thread, hands the result to the CaseDocument; what the window shows (summaries, errors,
// status messages, which step comes next) it learns from the signals.
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "needlesteer/engine/tet_mesh.hpp"

#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/imaging/image_import.hpp"

namespace needlesteer::ui {

class CaseDocument;
class TaskRunner;

// A frame of the dry run's plant, for the 3D view.
struct DryRunFrame {
  std::shared_ptr<const engine::TetMesh> mesh;  // the plant's rest mesh [m]
  Eigen::Matrix3Xd tissue;                      // its positions now [m]
  std::vector<double> vonMises;                 // per tetrahedron [Pa]
  std::vector<Eigen::Vector3d> needle, trajectory;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

class WorkflowController : public QObject {
  Q_OBJECT
 public:
  WorkflowController(CaseDocument* document, TaskRunner* tasks, QObject* parent = nullptr);

  // False (and nothing starts) while another task runs.
  bool importDemoPhantom();
  void importPath(const QString& path, const QString& seriesUid = {});
  void scanFolder(const QString& folder);
  void segment(const io::CaseParameters& parameters);
  void mesh(const io::CaseParameters& parameters);
  void dryRun();
  // The CT is referenced by the case, not copied: read it again (or generate the demo phantom again).
  void loadCaseImage();

 signals:
  // A task's result is about to be applied: the last error no longer holds.
  void succeeded();
  // An error on the user's input or from the work, as it is to be shown.
  void failed(const QString& message);
  // Segmentation or meshing failed (a chain of steps stops here); `message` as it is to be shown.
  void segmentationFailed(const QString& message);
  void meshingFailed(const QString& message);
  void statusMessage(const QString& message, int timeoutMs);
  // The document holds the demo phantom / the image imported from `path`; `summary` is rich text.
  void demoImported(const QString& summary);
  void imported(const QString& path, const QString& summary);
  // The DICOM series of `folder` (perhaps none: then failed() follows).
  void seriesFound(const QString& folder, const std::vector<io::DicomSeriesInfo>& series);
  void segmented();
  void meshed();
  // The dry run's state as rich text: running, its result, or empty after a failure.
  void dryRunResult(const QString& text);
  // A frame of the dry run's plant (its first step, then about 10 a second), for the 3D view.
  void dryRunFrame(std::shared_ptr<const DryRunFrame> frame);

 private:
  CaseDocument* document_;
  TaskRunner* tasks_;
};

}  // namespace needlesteer::ui
