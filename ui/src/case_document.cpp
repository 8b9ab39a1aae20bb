#include "needlesteer/ui/case_document.hpp"

#include <QDir>
#include <QFileInfo>
#include <QSaveFile>
#include <QStandardPaths>

namespace needlesteer::ui {

namespace {

QString& recoveryOverride() {
  static QString path;
  return path;
}

QString originFile() { return CaseDocument::recoveryPath() + QStringLiteral(".origin"); }

}  // namespace

CaseDocument::CaseDocument(QObject* parent) : QObject(parent) {
  connect(&undo_, &QUndoStack::cleanChanged, this, [this] {
    if (isDirty() != lastDirty_) emit dirtyChanged(lastDirty_ = isDirty());
  });
  connect(&autosave_, &QTimer::timeout, this, [this] {
    if (isDirty()) autosaveNow();
  });
}

CaseDocument::~CaseDocument() = default;

// A new or reopened case: everything changed, the file name too.
void CaseDocument::announceWholeCase() {
  updateMetrics();
  emit fileChanged(filePath_);
  emit imageChanged();
  emit segmentationChanged();
  emit meshChanged();
  emit trajectoryChanged();
}

void CaseDocument::setContentDirty(bool dirty) {
  contentDirty_ = dirty;
  if (isDirty() != lastDirty_) emit dirtyChanged(lastDirty_ = isDirty());
}

void CaseDocument::setImage(std::shared_ptr<const io::Volume> volume, const io::CaseImage& reference, const QString& name) {
  undo_.clear();
  const io::CaseParameters parameters = case_.parameters;
  case_ = io::Case{};
  case_.parameters = parameters;
  case_.name = name.toStdString();
  case_.image = reference;
  volume_ = std::move(volume);
  labels_.reset();
  segmentation_.reset();
  meshQuality_.reset();
  filePath_.clear();
  announceWholeCase();
  setContentDirty(true);
}

void CaseDocument::attachImage(std::shared_ptr<const io::Volume> volume) {
  volume_ = std::move(volume);
  emit imageChanged();
}

void CaseDocument::setSegmentation(io::Segmentation s, const io::CaseParameters& parameters) {
  case_.parameters.foamThresholdHu = parameters.foamThresholdHu;
  case_.parameters.brightThresholdHu = parameters.brightThresholdHu;
  case_.parameters.obstacleMinHu = parameters.obstacleMinHu;
  case_.labels = s.labels;
  case_.threadCenterline = s.centerline;
  case_.markers.clear();
  for (const auto& m : s.markers) case_.markers.push_back(m.centroid);
  case_.obstacles.clear();
  for (const auto& o : s.obstacles) case_.obstacles.push_back(io::obstacleCylinder(o));
  // The mesh was made from the previous labels: it goes, the trajectory stays (it is not embedded now).
  case_.mesh.reset();
  case_.surface.reset();
  meshQuality_.reset();
  labels_ = std::make_shared<const io::LabelImage>(s.labels);
  segmentation_ = std::move(s);
  io::embedTrajectory(case_);
  updateMetrics();
  emit segmentationChanged();
  emit meshChanged();
  emit trajectoryChanged();
  setContentDirty(true);
}

void CaseDocument::setMesh(engine::TetMesh mesh, std::optional<io::SurfaceMesh> surface,
                           const io::CaseParameters& parameters) {
  case_.parameters.cgalMesher = parameters.cgalMesher;
  case_.parameters.targetTets = parameters.targetTets;
  case_.parameters.boxCells = parameters.boxCells;
  meshQuality_ = io::meshQuality(mesh);
  case_.mesh = std::move(mesh);
  case_.surface = std::move(surface);
  io::embedTrajectory(case_);
  emit meshChanged();
  emit trajectoryChanged();
  setContentDirty(true);
}

void CaseDocument::setParameters(const io::CaseParameters& parameters) {
  if (parameters == case_.parameters) return;
  const bool resample = parameters.curveStep != case_.parameters.curveStep;
  case_.parameters = parameters;
  if (resample) applyControlPoints(case_.trajectory.controlPoints, case_.trajectory.source);
  setContentDirty(true);
}

void CaseDocument::setModel(const io::CaseModel& model) {
  if (model == case_.model) return;
  case_.model = model;
  setContentDirty(true);
  emit modelChanged();
}

void CaseDocument::applyControlPoints(const std::vector<io::PointMm>& points, io::TrajectorySource source) {
  case_.trajectory.controlPoints = points;
  case_.trajectory.source = points.empty() ? io::TrajectorySource::None : source;
  case_.trajectory.curve = io::sampleTrajectory(points, case_.parameters.curveStep);
  io::embedTrajectory(case_);
  updateMetrics();
  emit trajectoryChanged();
}

void CaseDocument::updateMetrics() { metrics_ = io::measureTrajectory(case_.trajectory.curve, case_.obstacles); }

QString CaseDocument::save(const QString& folder) {
  if (const auto st = io::saveCase(case_, folder.toStdString()); !st) return QString::fromStdString(st.error());
  filePath_ = folder;
  undo_.setClean();
  setContentDirty(false);
  discardRecovery();
  emit fileChanged(filePath_);
  return {};
}

QString CaseDocument::open(const QString& folder) {
  auto opened = io::openCase(folder.toStdString());
  if (!opened) return QString::fromStdString(opened.error());
  undo_.clear();
  case_ = std::move(opened).value();
  volume_.reset();
  labels_ = case_.labels ? std::make_shared<const io::LabelImage>(*case_.labels) : nullptr;
  segmentation_.reset();
  meshQuality_ = case_.mesh ? std::optional<io::MeshQuality>(io::meshQuality(*case_.mesh)) : std::nullopt;
  // A restored autosave belongs to the case it was made from (or to none): saving it must not write into
  // the recovery folder, which a save removes.
  const bool recovered = QFileInfo(folder).absoluteFilePath() == QFileInfo(recoveryPath()).absoluteFilePath();
  filePath_ = recovered ? recoveryOrigin() : folder;
  announceWholeCase();
  setContentDirty(recovered);
  return {};
}

void CaseDocument::setAutosaveInterval(int seconds) {
  autosaveSeconds_ = std::max(0, seconds);
  if (autosaveSeconds_ == 0) autosave_.stop();
  else autosave_.start(autosaveSeconds_ * 1000);
}

bool CaseDocument::autosaveNow() {
  const QString path = recoveryPath();
  QDir().mkpath(QFileInfo(path).absolutePath());
  if (!io::saveCase(case_, path.toStdString()).ok()) return false;
  // Beside it, which file it recovers (QSaveFile: never a half-written name).
  QSaveFile origin(originFile());
  if (!origin.open(QIODevice::WriteOnly)) return false;
  origin.write(filePath_.toUtf8());
  return origin.commit();
}

QString CaseDocument::recoveryPath() {
  if (!recoveryOverride().isEmpty()) return recoveryOverride();
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery.nscase");
}

void CaseDocument::setRecoveryPath(const QString& path) { recoveryOverride() = path; }

bool CaseDocument::hasRecovery() { return QFileInfo::exists(recoveryPath() + QStringLiteral("/case.json")); }

void CaseDocument::discardRecovery() {
  QDir(recoveryPath()).removeRecursively();
  QFile::remove(originFile());
}

QString CaseDocument::recoveryOrigin() {
  QFile f(originFile());
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll());
}

}  // namespace needlesteer::ui
