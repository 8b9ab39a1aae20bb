#include "needlesteer/ui/workflow_controller.hpp"

#include <QFileInfo>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/scene.hpp"
#include "needlesteer/engine/trajectory.hpp"
#include "needlesteer/io/files/case_planning.hpp"
#include "needlesteer/io/files/case_scenario.hpp"
#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/imaging/phantom.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/ui/case_document.hpp"
#include "needlesteer/ui/task_runner.hpp"

namespace needlesteer::ui {

namespace {

const char* kDemoFormat = "synthetic";
const char* kDemoDescription = "demo phantom (seed 1)";

bool sameGeometry(const io::CaseImage& a, const io::CaseImage& b) {
  return a.size == b.size && a.spacing == b.spacing && a.origin == b.origin && a.direction == b.direction;
}

// The axis-aligned bounds (mm) of the foam's voxel faces, with everything inside it (thread, obstacles).
bool foamBounds(const io::LabelImage& l, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  std::array<int, 3> imin{l.size[0], l.size[1], l.size[2]}, imax{-1, -1, -1};
  for (int k = 0; k < l.size[2]; ++k)
    for (int j = 0; j < l.size[1]; ++j)
      for (int i = 0; i < l.size[0]; ++i) {
        const auto v = l.labels[static_cast<size_t>(i + l.size[0] * (j + l.size[1] * k))];
        if (v != io::kLabelFoam && v != io::kLabelThread && v != io::kLabelObstacle) continue;
        const std::array<int, 3> ijk{i, j, k};
        for (int a = 0; a < 3; ++a) {
          imin[static_cast<size_t>(a)] = std::min(imin[static_cast<size_t>(a)], ijk[static_cast<size_t>(a)]);
          imax[static_cast<size_t>(a)] = std::max(imax[static_cast<size_t>(a)], ijk[static_cast<size_t>(a)]);
        }
      }
  if (imax[0] < 0) return false;
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (int corner = 0; corner < 8; ++corner) {
    std::array<double, 3> idx{};
    for (int a = 0; a < 3; ++a)
      idx[static_cast<size_t>(a)] = ((corner >> a) & 1) ? imax[static_cast<size_t>(a)] + 0.5 : imin[static_cast<size_t>(a)] - 0.5;
    for (int r = 0; r < 3; ++r) {
      double x = l.origin[static_cast<size_t>(r)];
      for (int c = 0; c < 3; ++c)
        x += l.direction[static_cast<size_t>(r * 3 + c)] * l.spacing[static_cast<size_t>(c)] * idx[static_cast<size_t>(c)];
      lo[static_cast<size_t>(r)] = std::min(lo[static_cast<size_t>(r)], x);
      hi[static_cast<size_t>(r)] = std::max(hi[static_cast<size_t>(r)], x);
    }
  }
  return true;
}

}  // namespace

WorkflowController::WorkflowController(CaseDocument* document, TaskRunner* tasks, QObject* parent)
    : QObject(parent), document_(document), tasks_(tasks) {}

bool WorkflowController::importDemoPhantom() {
  return tasks_->start(tr("Generating the demo phantom…"), [this](const io::ProgressCallback& progress,
                                                                  const std::atomic<bool>&) -> TaskRunner::Finish {
    io::PhantomOptions options;  // the defaults: seed 1, what needlesteer-cli phantom writes
    auto phantom = std::make_shared<io::Phantom>(io::makePhantom(options));
    progress(1.0);
    return [this, phantom] {
      auto volume = std::make_shared<io::Volume>(std::move(phantom->volume));
      io::CaseImage ref = io::caseImageReference(*volume);
      ref.path.clear();
      ref.format = kDemoFormat;
      ref.description = kDemoDescription;
      emit succeeded();
      document_->setImage(volume, ref, tr("Demo phantom"));
      emit demoImported(tr("<b>Demo phantom</b>: %1 × %2 × %3 voxels of %4 mm, generated.")
                            .arg(volume->size[0])
                            .arg(volume->size[1])
                            .arg(volume->size[2])
                            .arg(volume->spacing[0]));
    };
  });
}

void WorkflowController::importPath(const QString& path, const QString& seriesUid) {
  const std::string p = path.toStdString(), uid = seriesUid.toStdString();
  tasks_->start(tr("Importing %1…").arg(QFileInfo(path).fileName()),
                [this, p, uid, path](const io::ProgressCallback& progress, const std::atomic<bool>& cancel) -> TaskRunner::Finish {
                  io::ImportOptions options;
                  options.seriesUid = uid;
                  options.progress = progress;
                  options.cancel = &cancel;
                  auto result = io::importImageWithReport(p, options);
                  if (cancel) return {};
                  if (!result) {
                    const QString error = QString::fromStdString(result.error());
                    return [this, error] { emit failed(error); };
                  }
                  auto shared = std::make_shared<io::ImportResult>(std::move(result).value());
                  return [this, shared, path] {
                    auto volume = std::make_shared<io::Volume>(std::move(shared->volume));
                    emit succeeded();
                    document_->setImage(volume, io::caseImageReference(*volume), QFileInfo(path).completeBaseName());
                    QString warnings;
                    for (const auto& w : shared->report.warnings) warnings += QStringLiteral("<li>%1</li>").arg(QString::fromStdString(w).toHtmlEscaped());
                    emit imported(path, tr("<b>%1</b> (%2): %3 × %4 × %5 voxels, spacing %6 × %7 × %8 mm%9")
                                            .arg(path.toHtmlEscaped(), QString::fromStdString(shared->report.format))
                                            .arg(volume->size[0])
                                            .arg(volume->size[1])
                                            .arg(volume->size[2])
                                            .arg(volume->spacing[0], 0, 'g', 4)
                                            .arg(volume->spacing[1], 0, 'g', 4)
                                            .arg(volume->spacing[2], 0, 'g', 4)
                                            .arg(warnings.isEmpty() ? QString() : tr("<br>Warnings:<ul>%1</ul>").arg(warnings)));
                  };
                });
}

void WorkflowController::scanFolder(const QString& folder) {
  const std::string f = folder.toStdString();
  tasks_->start(tr("Looking for DICOM series in %1…").arg(QFileInfo(folder).fileName()),
                [this, f, folder](const io::ProgressCallback& progress, const std::atomic<bool>& cancel) -> TaskRunner::Finish {
                  io::ScanOptions options;
                  options.progress = progress;
                  options.cancel = &cancel;
                  auto scan = io::scanDicomFolder(f, options);
                  if (cancel) return {};
                  if (!scan) {
                    const QString error = QString::fromStdString(scan.error());
                    return [this, error] { emit failed(error); };
                  }
                  auto shared = std::make_shared<io::DicomFolderScan>(std::move(scan).value());
                  return [this, shared, folder] {
                    emit seriesFound(folder, shared->series);
                    if (shared->series.empty()) {
                      emit failed(tr("%1: no DICOM image series (%2 files examined, %3 not DICOM).")
                                      .arg(folder)
                                      .arg(shared->filesExamined)
                                      .arg(shared->filesNotDicom));
                      return;
                    }
                    emit succeeded();
                    emit statusMessage(tr("%n series found: choose one and import it.", nullptr,
                                          static_cast<int>(shared->series.size())),
                                       8000);
                  };
                });
}

void WorkflowController::segment(const io::CaseParameters& parameters) {
  auto volume = document_->volume();
  if (!volume) {
    emit failed(tr("Segmentation needs the CT image: import one first."));
    return;
  }
  tasks_->start(tr("Segmenting…"), [this, volume, parameters](const io::ProgressCallback& progress,
                                                                const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    io::SegmentationOptions options;
    options.foamThresholdHu = parameters.foamThresholdHu;
    options.brightThresholdHu = parameters.brightThresholdHu;
    options.obstacleMinHu = parameters.obstacleMinHu;
    options.progress = progress;
    options.cancel = &cancel;
    auto seg = io::segment(*volume, options);
    if (cancel) return {};
    if (!seg) {
      const QString error = QString::fromStdString(seg.error());
      return [this, error] { emit segmentationFailed(tr("Segmentation failed: %1").arg(error)); };
    }
    auto shared = std::make_shared<io::Segmentation>(std::move(seg).value());
    return [this, shared, parameters] {
      emit succeeded();
      document_->setSegmentation(std::move(*shared), parameters);
      emit statusMessage(tr("Segmented: %1 markers, thread %2, %3 obstacle(s).")
                             .arg(document_->data().markers.size())
                             .arg(document_->data().threadCenterline.empty() ? tr("not found") : tr("found"))
                             .arg(document_->data().obstacles.size()),
                         8000);
      emit segmented();
    };
  });
}

void WorkflowController::mesh(const io::CaseParameters& parameters) {
  if (!document_->data().labels) {
    emit failed(tr("Meshing needs a segmentation: segment the image first."));
    return;
  }
  auto labels = document_->labels();
  tasks_->start(tr("Meshing…"), [this, labels, parameters](const io::ProgressCallback& progress,
                                                           const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    auto fail = [this](const QString& error) -> TaskRunner::Finish {
      return [this, error] { emit meshingFailed(tr("Meshing failed: %1").arg(error)); };
    };
    engine::TetMesh mesh;
    if (parameters.cgalMesher) {
      io::TetMeshingOptions options;
      options.targetTets = parameters.targetTets;
      options.cancel = &cancel;
      options.progress = progress;
      auto m = io::meshLabelImage(*labels, options);
      if (cancel) return {};
      if (!m) return fail(QString::fromStdString(m.error()));
      mesh = std::move(m->mesh);
    } else {
      std::array<double, 3> lo{}, hi{};
      if (!foamBounds(*labels, lo, hi)) return fail(tr("the labels hold no foam"));
      auto m = io::boxTetMesh(lo, hi, parameters.boxCells);
      if (!m) return fail(QString::fromStdString(m.error()));
      mesh = std::move(m).value();
    }
    if (cancel) return {};
    io::SurfaceOptions surfaceOptions;
    surfaceOptions.targetReduction = 0.9;  // a 0.5 mm CT gives ~10⁵ triangles before decimation
    auto surface = io::extractSurface(*labels, surfaceOptions);
    if (!surface) return fail(QString::fromStdString(surface.error()));
    auto shared = std::make_shared<std::pair<engine::TetMesh, io::SurfaceMesh>>(std::move(mesh), std::move(surface).value());
    return [this, shared, parameters] {
      emit succeeded();
      document_->setMesh(std::move(shared->first), std::move(shared->second), parameters);
      emit meshed();
    };
  });
}

void WorkflowController::dryRun() {
  const io::Case& c = document_->data();
  if (c.trajectory.curve.size() < 2) return;
  auto built = io::caseScenario(c);
  if (!built) {
    emit failed(tr("Dry run: %1").arg(QString::fromStdString(built.error())));
    return;
  }
  const engine::Scenario scenario = std::move(*built);
  if (const auto st = engine::validate(scenario); !st) {
    emit failed(tr("Dry run: %1").arg(QString::fromStdString(st.error())));
    return;
  }
  emit dryRunResult(tr("Running the closed loop…"));
  double pathLength = 0;  // the rest path: progress is the plant tip's depth along it
  for (size_t i = 1; i < scenario.trajectory.size(); ++i) pathLength += (scenario.trajectory[i] - scenario.trajectory[i - 1]).norm();
  auto mesh = std::make_shared<const engine::TetMesh>(engine::sceneDescription(scenario.plant).mesh);
  tasks_->start(tr("Dry run: closed-loop insertion…"), [this, scenario, pathLength, mesh](const io::ProgressCallback& progress,
                                                                                          const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    engine::ClosedLoopHooks hooks;
    hooks.sample = [&](const engine::ClosedLoopSample& s) {
      const double byDepth = pathLength > 0 ? s.depth / pathLength : 0.0;
      const double byCommands = double(s.command + 1) / scenario.maxCommands;
      return progress(std::clamp(std::max(byDepth, byCommands), 0.0, 1.0)) && !cancel;
    };
    // The plant's foam deforming, for the 3D view: its first step, then every 100 ms.
    auto lastFrame = std::chrono::steady_clock::now();
    bool first = true;
    hooks.plant = [&](const engine::ClosedLoopSample&, const engine::Scene& plant, const engine::Trajectory& path) {
      const auto now = std::chrono::steady_clock::now();
      if (!first && now - lastFrame < std::chrono::milliseconds(100)) return;
      first = false;
      lastFrame = now;
      auto f = std::make_shared<DryRunFrame>();
      f->mesh = mesh;
      f->tissue = plant.tissue().positions();
      f->vonMises = plant.tissue().field().vonMisesStress(f->tissue);
      for (int i = 0; i < plant.needle().nodeCount(); ++i) f->needle.push_back(plant.needle().position(i));
      for (int j = 0; j < path.size(); ++j) f->trajectory.push_back(path.vertex(j, f->tissue));
      if (!f->trajectory.empty()) f->target = f->trajectory.back();
      QMetaObject::invokeMethod(this, [this, frame = std::shared_ptr<const DryRunFrame>(std::move(f))] { emit dryRunFrame(frame); },
                                Qt::QueuedConnection);
    };
    auto report = engine::runClosedLoop(scenario, engine::JacobianSpace::constraint, hooks);
    if (!report) {
      const QString error = QString::fromStdString(report.error());
      return [this, error] {
        emit dryRunResult({});
        emit failed(tr("Dry run failed: %1").arg(error));
      };
    }
    auto r = std::make_shared<engine::ClosedLoopReport>(std::move(report).value());
    return [this, r] {
      emit succeeded();
      if (r->status == "cancelled") {
        emit dryRunResult(tr("Dry run cancelled after %1 commands.").arg(r->commands));
        return;
      }
      const bool reached = r->status == "reached";
      emit dryRunResult(
          tr("<b>%1</b> after %2 commands. Predicted tip error: mean %3 mm, max %4 mm; depth %5 mm; "
             "closest approach to the obstacle %6 mm.")
              .arg(reached ? tr("Target reachable") : tr("Target not reached (%1)").arg(QString::fromStdString(r->status)))
              .arg(r->commands)
              .arg(r->meanError * 1e3, 0, 'f', 2)
              .arg(r->maxError * 1e3, 0, 'f', 2)
              .arg(r->finalDepth * 1e3, 0, 'f', 1)
              .arg(r->obstacleClearance * 1e3, 0, 'f', 2));
    };
  });
}

// Checks that the image found is the same grid the case was planned on.
void WorkflowController::loadCaseImage() {
  const io::CaseImage ref = document_->data().image;
  const bool demo = ref.format == kDemoFormat;
  if (!demo && (ref.path.empty() || !QFileInfo::exists(QString::fromStdString(ref.path)))) {
    if (!ref.path.empty())
      emit failed(tr("The case's image %1 was not found: the slice views show the labels only.").arg(QString::fromStdString(ref.path)));
    return;
  }
  const QString caseFile = document_->filePath();
  tasks_->start(tr("Loading the case's image…"), [this, ref, demo, caseFile](const io::ProgressCallback& progress,
                                                                          const std::atomic<bool>& cancel) -> TaskRunner::Finish {
    std::shared_ptr<io::Volume> volume;
    if (demo) {
      volume = std::make_shared<io::Volume>(io::makePhantom(io::PhantomOptions{}).volume);
    } else {
      io::ImportOptions options;
      options.seriesUid = ref.seriesUid;
      options.progress = progress;
      options.cancel = &cancel;
      auto v = io::importImage(ref.path, options);
      if (cancel) return {};
      if (!v) {
        const QString error = QString::fromStdString(v.error());
        return [this, error] { emit failed(tr("The case's image could not be read: %1").arg(error)); };
      }
      volume = std::make_shared<io::Volume>(std::move(v).value());
    }
    return [this, volume, ref, caseFile] {
      if (document_->filePath() != caseFile) return;  // another case was opened meanwhile
      if (!sameGeometry(io::caseImageReference(*volume), ref)) {
        emit failed(tr("The image found for this case has another geometry than the one it was planned on; not used."));
        return;
      }
      document_->attachImage(volume);
    };
  });
}

}  // namespace needlesteer::ui
