#include "needlesteer/io/imaging/phantom.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "needlesteer/io/imaging/image_import.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io {

namespace {

using P3 = std::array<double, 3>;

constexpr double kFoamLength = 120.0;  // mm (engine::paper::kFoamSize, in mm)
constexpr double kFoamWidth = 60.0;
constexpr double kFoamThickness = 10.0;
constexpr double kThreadLength = 80.0;  // the paper's insertion depth (§VI-A)
constexpr double kThreadStep = 0.25;    // mm of arc length between centreline points
constexpr double kObstacleRadius = 3.0;  // the paper scenario's obstacle
constexpr double kObstacleAlong = 60.0;  // mm from the entry along the entry direction
constexpr int kMarkersPerSide = 5;

// The thread: the paper scenario's desired path (engine::paperTrajectory), y = 30 + 10 (x/80)² mm in the
// mid-plane, written exactly as a cubic Bézier (the degree elevation of the quadratic with control points
// (0,30), (40,30), (80,40)). Tangent to x at the entry (the needle enters straight); x grows monotonically
// along it (used to find nearby segments quickly). So the demo case plans the insertion the paper runs.
const std::array<P3, 4> kThreadControl = {P3{0.0, 30.0, 5.0}, P3{80.0 / 3.0, 30.0, 5.0},
                                          P3{160.0 / 3.0, 100.0 / 3.0, 5.0}, P3{80.0, 40.0, 5.0}};

P3 bezier(double t) {
  const double u = 1.0 - t;
  const double b[4] = {u * u * u, 3 * u * u * t, 3 * u * t * t, t * t * t};
  P3 p{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) p[c] += b[i] * kThreadControl[i][c];
  }
  return p;
}

double distance(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// Points every kThreadStep mm of arc length over the first kThreadLength mm of the curve.
std::vector<P3> threadCenterline() {
  constexpr int kDense = 200000;
  std::vector<P3> dense(kDense + 1);
  std::vector<double> arc(kDense + 1, 0.0);
  for (int i = 0; i <= kDense; ++i) {
    dense[i] = bezier(static_cast<double>(i) / kDense);
    if (i > 0) arc[i] = arc[i - 1] + distance(dense[i - 1], dense[i]);
  }
  std::vector<P3> points;
  const int n = static_cast<int>(std::lround(kThreadLength / kThreadStep));
  std::size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double s = k * kThreadStep;
    while (j + 1 < arc.size() && arc[j + 1] < s) ++j;
    const double f = arc[j + 1] > arc[j] ? std::clamp((s - arc[j]) / (arc[j + 1] - arc[j]), 0.0, 1.0) : 0.0;
    P3 p;
    for (int c = 0; c < 3; ++c) p[c] = dense[j][c] + f * (dense[j + 1][c] - dense[j][c]);
    points.push_back(p);
  }
  return points;
}

double segmentDistance(const P3& p, const P3& a, const P3& b) {
  P3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  P3 ap{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = len2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const P3 q{a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
  return distance(p, q);
}

struct Box {
  P3 lo{0, 0, 0};
  P3 hi{0, 0, 0};
};

constexpr double kEps = 1e-9;

bool overlaps(const Box& a, const Box& b) {
  for (int c = 0; c < 3; ++c) {
    if (a.lo[c] >= b.hi[c] - kEps || a.hi[c] <= b.lo[c] + kEps) return false;
  }
  return true;
}

bool within(const Box& a, const Box& b) {
  for (int c = 0; c < 3; ++c) {
    if (a.lo[c] < b.lo[c] - kEps || a.hi[c] > b.hi[c] + kEps) return false;
  }
  return true;
}

bool inside(const P3& p, const Box& b) {
  for (int c = 0; c < 3; ++c) {
    if (p[c] < b.lo[c] || p[c] > b.hi[c]) return false;
  }
  return true;
}

// Standard normal deviates from mt19937_64 (whose output the C++ standard fixes) by Box–Muller, so the
// noise does not depend on the standard library's distribution implementation.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  double next() {
    if (haveSpare_) {
      haveSpare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - static_cast<double>(engine_() >> 11) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    haveSpare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool haveSpare_ = false;
};

struct Scene {
  Box foam;
  std::vector<P3> thread;
  double threadRadius = 0.0;
  Box threadBox;
  std::vector<P3> markers;
  double markerRadius = 0.0;
  std::array<double, 2> markerPitch{1, 1};
  Box markerBox;
  std::optional<PhantomObstacle> obstacle;
  Box obstacleBox;
  const PhantomOptions* o = nullptr;

  bool inThread(const P3& p) const {
    if (p[0] < 0.0 || !inside(p, threadBox)) return false;  // the thread starts at the entry face
    // x grows along the centreline: only the segments near p's x can be within reach.
    const double reach = threadRadius + kThreadStep;
    auto it = std::lower_bound(thread.begin(), thread.end(), p[0] - reach,
                               [](const P3& q, double x) { return q[0] < x; });
    std::size_t i = it == thread.begin() ? 0 : static_cast<std::size_t>(it - thread.begin()) - 1;
    for (; i + 1 < thread.size() && thread[i][0] <= p[0] + reach; ++i) {
      if (segmentDistance(p, thread[i], thread[i + 1]) <= threadRadius) return true;
    }
    return false;
  }
  bool inMarker(const P3& p) const {
    if (!inside(p, markerBox)) return false;
    // A regular grid: only the nearest bead can contain p (beads are far smaller than their spacing).
    const double fx = (p[0] - markers.front()[0]) / markerPitch[0];
    const double fy = (p[1] - markers.front()[1]) / markerPitch[1];
    const int i = std::clamp(static_cast<int>(std::lround(fx)), 0, kMarkersPerSide - 1);
    const int j = std::clamp(static_cast<int>(std::lround(fy)), 0, kMarkersPerSide - 1);
    return distance(p, markers[static_cast<std::size_t>(j * kMarkersPerSide + i)]) <= markerRadius;
  }
  bool inObstacle(const P3& p) const {
    if (!obstacle || !inside(p, obstacleBox)) return false;
    const double dx = p[0] - obstacle->centre[0];
    const double dy = p[1] - obstacle->centre[1];
    return dx * dx + dy * dy <= obstacle->radius * obstacle->radius;
  }
  double huAt(const P3& p) const {
    if (inThread(p)) return o->threadHu;
    if (inMarker(p)) return o->markerHu;
    if (inside(p, foam)) return inObstacle(p) ? o->obstacleHu : o->foamHu;
    return o->airHu;
  }
};

nlohmann::json toJson(const P3& p) { return nlohmann::json::array({p[0], p[1], p[2]}); }

bool fromJson(const nlohmann::json& j, P3& p) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int c = 0; c < 3; ++c) {
    if (!j[c].is_number()) return false;
    p[c] = j[c].get<double>();
  }
  return true;
}

}  // namespace

Phantom makePhantom(const PhantomOptions& options) {
  Phantom phantom;
  PhantomTruth& truth = phantom.truth;
  truth.foamMin = {0.0, 0.0, 0.0};
  truth.foamMax = {kFoamLength, kFoamWidth, kFoamThickness};
  truth.threadCenterline = threadCenterline();
  truth.threadDiameter = 0.5;
  truth.threadLength = kThreadLength;
  truth.markerDiameter = 2.0;
  const double mr = truth.markerDiameter / 2;
  for (int j = 0; j < kMarkersPerSide; ++j) {
    for (int i = 0; i < kMarkersPerSide; ++i) {
      // Evenly over the top face, 10 mm (x) and 6 mm (y) from its edges; each bead rests on the face.
      truth.markerCentres.push_back({10.0 + i * (kFoamLength - 20.0) / (kMarkersPerSide - 1),
                                     6.0 + j * (kFoamWidth - 12.0) / (kMarkersPerSide - 1),
                                     kFoamThickness + mr});
    }
  }
  if (options.obstacle) {
    // Straight ahead of the entry, where a needle that does not bend would hit it; the thread passes it
    // with a clearance of 2.6 mm (the paper scenario's obstacle at (60, 30) mm).
    const P3& a = truth.threadCenterline.front();
    const P3 foot{a[0] + kObstacleAlong, a[1], kFoamThickness / 2};
    PhantomObstacle ob;
    ob.centre = foot;
    ob.radius = kObstacleRadius;
    // 1 mm of foam above and below it, so that the surface marker over it rests on foam, not on rubber.
    ob.height = kFoamThickness - 2.0;
    ob.hu = options.obstacleHu;
    truth.obstacle = ob;
  }
  truth.airHu = options.airHu;
  truth.foamHu = options.foamHu;
  truth.threadHu = options.threadHu;
  truth.markerHu = options.markerHu;
  truth.noiseSigma = options.noiseSigma;
  truth.minHu = options.minHu;
  truth.maxHu = options.maxHu;
  truth.seed = options.seed;

  // The grid: voxel faces on the foam's faces, `margin` of air around it.
  Volume& v = phantom.volume;
  const double h = options.voxelSize;
  const double m = std::round(options.margin / h) * h;
  v.size = {static_cast<int>(std::lround((kFoamLength + 2 * m) / h)),
            static_cast<int>(std::lround((kFoamWidth + 2 * m) / h)),
            static_cast<int>(std::lround((kFoamThickness + 2 * m) / h))};
  v.spacing = {h, h, h};
  v.origin = {-m + h / 2, -m + h / 2, -m + h / 2};
  v.direction = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  v.modality = "CT";
  v.metadata.patientName = "NeedleSteer^Phantom";
  v.metadata.patientId = "NS-PHANTOM-" + std::to_string(options.seed);
  v.metadata.studyDescription = "NeedleSteer demo phantom";
  v.metadata.seriesDescription =
      "Synthetic CT: foam, thread, markers (seed " + std::to_string(options.seed) + ")";
  v.metadata.manufacturer = "NeedleSteer";
  v.metadata.sourceFormat = "synthetic";
  v.voxels.assign(static_cast<std::size_t>(v.size[0]) * v.size[1] * v.size[2], 0);

  Scene scene;
  scene.o = &options;
  scene.foam = {truth.foamMin, truth.foamMax};
  scene.thread = truth.threadCenterline;
  scene.threadRadius = truth.threadDiameter / 2;
  scene.threadBox = {{1e9, 1e9, 1e9}, {-1e9, -1e9, -1e9}};
  for (const P3& p : scene.thread) {
    for (int c = 0; c < 3; ++c) {
      scene.threadBox.lo[c] = std::min(scene.threadBox.lo[c], p[c] - scene.threadRadius);
      scene.threadBox.hi[c] = std::max(scene.threadBox.hi[c], p[c] + scene.threadRadius);
    }
  }
  scene.markers = truth.markerCentres;
  scene.markerRadius = mr;
  scene.markerPitch = {(kFoamLength - 20.0) / (kMarkersPerSide - 1),
                       (kFoamWidth - 12.0) / (kMarkersPerSide - 1)};
  scene.markerBox = {{1e9, 1e9, 1e9}, {-1e9, -1e9, -1e9}};
  for (const P3& p : scene.markers) {
    for (int c = 0; c < 3; ++c) {
      scene.markerBox.lo[c] = std::min(scene.markerBox.lo[c], p[c] - mr);
      scene.markerBox.hi[c] = std::max(scene.markerBox.hi[c], p[c] + mr);
    }
  }
  scene.obstacle = truth.obstacle;
  if (truth.obstacle) {
    const auto& ob = *truth.obstacle;
    scene.obstacleBox = {{ob.centre[0] - ob.radius, ob.centre[1] - ob.radius, ob.centre[2] - ob.height / 2},
                         {ob.centre[0] + ob.radius, ob.centre[1] + ob.radius, ob.centre[2] + ob.height / 2}};
  }

  const int ss = std::max(1, options.supersampling);
  std::vector<double> offsets(ss);
  for (int s = 0; s < ss; ++s) offsets[s] = ((s + 0.5) / ss - 0.5) * h;
  GaussianNoise noise(options.seed);
  std::size_t index = 0;
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      for (int i = 0; i < v.size[0]; ++i, ++index) {
        const P3 c{v.origin[0] + i * h, v.origin[1] + j * h, v.origin[2] + k * h};
        const Box cell{{c[0] - h / 2, c[1] - h / 2, c[2] - h / 2},
                       {c[0] + h / 2, c[1] + h / 2, c[2] + h / 2}};
        const bool mixed = overlaps(cell, scene.threadBox) || overlaps(cell, scene.markerBox) ||
                           (scene.obstacle && overlaps(cell, scene.obstacleBox)) ||
                           (overlaps(cell, scene.foam) && !within(cell, scene.foam));
        double hu = 0.0;
        if (!mixed) {
          hu = within(cell, scene.foam) ? options.foamHu : options.airHu;
        } else {
          // Partial volume: the mean over ss³ sample points in the voxel.
          double sum = 0.0;
          for (double dz : offsets) {
            for (double dy : offsets) {
              for (double dx : offsets) sum += scene.huAt({c[0] + dx, c[1] + dy, c[2] + dz});
            }
          }
          hu = sum / (ss * ss * ss);
        }
        if (options.noiseSigma > 0) hu += options.noiseSigma * noise.next();
        const double lo = std::max(options.minHu, -32768.0);
        const double hi = std::min(options.maxHu, 32767.0);
        v.voxels[index] = static_cast<Voxel>(std::clamp(std::nearbyint(hu), lo, std::max(lo, hi)));
      }
    }
  }
  return phantom;
}

std::string phantomTruthJson(const Phantom& phantom) {
  const PhantomTruth& t = phantom.truth;
  const Volume& v = phantom.volume;
  nlohmann::json j;
  j["format"] = "needlesteer-phantom-ground-truth";
  j["version"] = 1;
  j["units"] = "mm";
  j["frame"] = "LPS";
  j["seed"] = t.seed;
  j["foam"] = {{"min", toJson(t.foamMin)}, {"max", toJson(t.foamMax)}, {"hu", t.foamHu}};
  nlohmann::json line = nlohmann::json::array();
  for (const auto& p : t.threadCenterline) line.push_back(toJson(p));
  j["thread"] = {{"diameter", t.threadDiameter},
                 {"length", t.threadLength},
                 {"hu", t.threadHu},
                 {"entry", toJson(t.threadCenterline.front())},
                 {"end", toJson(t.threadCenterline.back())},
                 {"centerline", line}};
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& p : t.markerCentres) markers.push_back(toJson(p));
  j["markers"] = {{"diameter", t.markerDiameter}, {"hu", t.markerHu}, {"centres", markers}};
  if (t.obstacle) {
    j["obstacle"] = {{"shape", "cylinder"},
                     {"centre", toJson(t.obstacle->centre)},
                     {"axis", toJson(t.obstacle->axis)},
                     {"radius", t.obstacle->radius},
                     {"height", t.obstacle->height},
                     {"hu", t.obstacle->hu}};
  } else {
    j["obstacle"] = nullptr;
  }
  j["air_hu"] = t.airHu;
  j["noise_sigma_hu"] = t.noiseSigma;
  j["scanner_range_hu"] = {t.minHu, t.maxHu};
  j["volume"] = {{"size", {v.size[0], v.size[1], v.size[2]}},
                 {"spacing", toJson(v.spacing)},
                 {"origin", toJson(v.origin)},
                 {"direction", v.direction}};
  return j.dump(2) + "\n";
}

engine::Result<PhantomTruth> readPhantomTruth(const std::string& path) {
  std::ifstream in(path);
  if (!in) return engine::makeError("cannot open '" + path + "': no such file, or it cannot be read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    return engine::makeError("cannot read '" + path + "': not valid JSON (" + e.what() + ")");
  }
  const auto bad = [&](const std::string& what) {
    return engine::makeError("cannot read '" + path + "': " + what + " is missing or malformed");
  };
  if (!j.is_object() || j.value("format", "") != "needlesteer-phantom-ground-truth") {
    return engine::makeError("cannot read '" + path + "': not a NeedleSteer phantom ground truth");
  }
  PhantomTruth t;
  try {
    if (!fromJson(j.at("foam").at("min"), t.foamMin) || !fromJson(j.at("foam").at("max"), t.foamMax)) {
      return bad("foam.min/max");
    }
    t.foamHu = j.at("foam").at("hu").get<double>();
    const auto& th = j.at("thread");
    t.threadDiameter = th.at("diameter").get<double>();
    t.threadLength = th.at("length").get<double>();
    t.threadHu = th.at("hu").get<double>();
    for (const auto& p : th.at("centerline")) {
      P3 q;
      if (!fromJson(p, q)) return bad("thread.centerline");
      t.threadCenterline.push_back(q);
    }
    const auto& mk = j.at("markers");
    t.markerDiameter = mk.at("diameter").get<double>();
    t.markerHu = mk.at("hu").get<double>();
    for (const auto& p : mk.at("centres")) {
      P3 q;
      if (!fromJson(p, q)) return bad("markers.centres");
      t.markerCentres.push_back(q);
    }
    if (!j.at("obstacle").is_null()) {
      const auto& ob = j.at("obstacle");
      PhantomObstacle o;
      if (!fromJson(ob.at("centre"), o.centre) || !fromJson(ob.at("axis"), o.axis)) return bad("obstacle");
      o.radius = ob.at("radius").get<double>();
      o.height = ob.at("height").get<double>();
      o.hu = ob.at("hu").get<double>();
      t.obstacle = o;
    }
    t.airHu = j.at("air_hu").get<double>();
    t.noiseSigma = j.at("noise_sigma_hu").get<double>();
    t.minHu = j.at("scanner_range_hu").at(0).get<double>();
    t.maxHu = j.at("scanner_range_hu").at(1).get<double>();
    t.seed = j.at("seed").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    return engine::makeError("cannot read '" + path + "': " + e.what());
  }
  if (t.threadCenterline.size() < 2) return bad("thread.centerline");
  return t;
}

engine::Result<PhantomFiles> writePhantom(const Phantom& phantom, const std::string& dir,
                                          PhantomFormat format) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return engine::makeError("cannot create folder '" + dir + "': " + ec.message());
  PhantomFiles files;
  if (format == PhantomFormat::Nrrd || format == PhantomFormat::Both) {
    files.nrrd = (fs::path(dir) / "phantom.nrrd").string();
    if (auto ok = writeVolume(phantom.volume, files.nrrd); !ok) return engine::makeError(ok.error());
  }
  if (format == PhantomFormat::Dicom || format == PhantomFormat::Both) {
    files.dicomFolder = (fs::path(dir) / "dicom").string();
    // Slices of an earlier, larger phantom would join the series: remove our own files first.
    if (fs::is_directory(files.dicomFolder, ec)) {
      for (const auto& entry : fs::directory_iterator(files.dicomFolder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("slice_", 0) == 0 && entry.path().extension() == ".dcm") fs::remove(entry.path(), ec);
      }
    }
    DicomWriteOptions d;
    d.uidSeed = phantom.truth.seed;
    d.modality = "CT";
    d.patientName = phantom.volume.metadata.patientName;
    d.patientId = phantom.volume.metadata.patientId;
    d.studyDescription = phantom.volume.metadata.studyDescription;
    d.seriesDescription = phantom.volume.metadata.seriesDescription;
    d.manufacturer = "NeedleSteer";
    d.studyDate = "20000101";  // fixed: the same seed gives the same files
    d.studyTime = "000000";
    d.filePrefix = "slice";
    if (auto ok = writeDicomSeries(phantom.volume, files.dicomFolder, d); !ok)
      return engine::makeError(ok.error());
    files.dicomFiles = phantom.volume.size[2];
  }
  files.groundTruth = (fs::path(dir) / "ground_truth.json").string();
  std::ofstream out(files.groundTruth, std::ios::binary | std::ios::trunc);
  out << phantomTruthJson(phantom);
  out.close();
  if (!out) return engine::makeError("cannot write '" + files.groundTruth + "'");
  return files;
}

}  // namespace needlesteer::io
