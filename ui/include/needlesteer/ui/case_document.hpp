#pragma once
// The open case: the io::Case (what is saved), the image it was planned on (not saved: referenced), the
// segmentation and mesh statistics shown in the panels, the undo history of the trajectory edits, the
// dirty flag, and autosave to a recovery case every N seconds.
#include <QObject>
#include <QString>
#include <QTimer>
#include <QUndoStack>
#include <memory>
#include <optional>

#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::ui {

class CaseDocument : public QObject {
  Q_OBJECT
 public:
  explicit CaseDocument(QObject* parent = nullptr);
  ~CaseDocument() override;

  const io::Case& data() const { return case_; }
  std::shared_ptr<const io::Volume> volume() const { return volume_; }
  std::shared_ptr<const io::LabelImage> labels() const { return labels_; }
  // The statistics of the last segmentation run here (not saved; a reopened case has only its labels).
  const std::optional<io::Segmentation>& segmentation() const { return segmentation_; }
  const std::optional<io::MeshQuality>& meshQuality() const { return meshQuality_; }
  const io::TrajectoryMetrics& metrics() const { return metrics_; }
  QUndoStack* undoStack() { return &undo_; }

  bool hasImage() const { return volume_ != nullptr; }
  bool hasSegmentation() const { return case_.labels.has_value(); }
  bool hasMesh() const { return case_.mesh.has_value(); }
  bool hasTrajectory() const { return case_.trajectory.curve.size() >= 2; }

  // A new image: starts a new case on it (the previous one's labels, meshes, trajectory and history go).
  void setImage(std::shared_ptr<const io::Volume> volume, const io::CaseImage& reference, const QString& name);
  // The image of an opened case, found again: keeps the case.
  void attachImage(std::shared_ptr<const io::Volume> volume);
  void setSegmentation(io::Segmentation segmentation, const io::CaseParameters& parameters);
  void setMesh(engine::TetMesh mesh, std::optional<io::SurfaceMesh> surface, const io::CaseParameters& parameters);
  // The parameters of the steps (thresholds, mesher, curve step, dry run); resamples the curve when its step changes.
  void setParameters(const io::CaseParameters& parameters);
  // What the case's simulations are built from beside its mesh (supports, needle): emits modelChanged.
  void setModel(const io::CaseModel& model);
  // What the trajectory commands call: new control points, the curve resampled, embedded in the mesh.
  void applyControlPoints(const std::vector<io::PointMm>& points, io::TrajectorySource source);

  // Files. Saving clears the dirty flag and the recovery case; opening replaces everything and clears
  // the history. Both return an error message, empty on success.
  QString save(const QString& folder);
  QString open(const QString& folder);
  QString filePath() const { return filePath_; }
  bool isDirty() const { return contentDirty_ || !undo_.isClean(); }

  // Autosave: every `seconds` (0: off) while dirty, the case is saved to recoveryPath().
  void setAutosaveInterval(int seconds);
  int autosaveInterval() const { return autosaveSeconds_; }
  bool autosaveNow();
  // The recovery case (in the application's data folder, or set here for tests) and whether one exists.
  static QString recoveryPath();
  static void setRecoveryPath(const QString& path);
  static bool hasRecovery();
  static void discardRecovery();
  // The case file the recovery was made from (empty when never saved), as written beside it.
  static QString recoveryOrigin();

 signals:
  void imageChanged();
  void segmentationChanged();
  void meshChanged();
  void trajectoryChanged();
  void modelChanged();
  void dirtyChanged(bool dirty);
  void fileChanged(const QString& path);

 private:
  void announceWholeCase();
  void setContentDirty(bool dirty);
  void updateMetrics();

  io::Case case_;
  std::shared_ptr<const io::Volume> volume_;
  std::shared_ptr<const io::LabelImage> labels_;
  std::optional<io::Segmentation> segmentation_;
  std::optional<io::MeshQuality> meshQuality_;
  io::TrajectoryMetrics metrics_;
  QUndoStack undo_;
  bool contentDirty_ = false;
  bool lastDirty_ = false;
  QString filePath_;
  QTimer autosave_;
  int autosaveSeconds_ = 0;
};

}  // namespace needlesteer::ui
