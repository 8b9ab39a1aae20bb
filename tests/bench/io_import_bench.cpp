// Import speed on a 512 × 512 × 300 synthetic CT (issue 5's target: ≤ 5 s), as a DICOM series (300 files)
// and as one NRRD; and the demo phantom's generation. The data are generated once into the temporary
// directory and kept for later runs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "needlesteer/io/imaging/image_import.hpp"
#include "needlesteer/io/imaging/phantom.hpp"

namespace fs = std::filesystem;
using namespace needlesteer::io;

namespace {

const fs::path kDir = fs::temp_directory_path() / "needlesteer_bench_512x512x300";

// A body-like CT: an elliptic water cylinder with a bone ring in air, plus a deterministic texture.
Volume syntheticCt() {
  Volume v;
  v.size = {512, 512, 300};
  v.spacing = {0.7, 0.7, 1.0};
  v.origin = {-179.0, -179.0, -150.0};
  v.modality = "CT";
  v.voxels.resize(static_cast<std::size_t>(512) * 512 * 300);
  std::size_t n = 0;
  for (int k = 0; k < 300; ++k) {
    for (int j = 0; j < 512; ++j) {
      for (int i = 0; i < 512; ++i, ++n) {
        const double x = (i - 256) / 230.0;
        const double y = (j - 256) / 170.0;
        const double r = std::sqrt(x * x + y * y);
        const int texture = static_cast<int>((n * 2654435761u) >> 27) - 16;  // ±16 HU
        v.voxels[n] = static_cast<Voxel>(r > 1.0 ? -1000 : (r > 0.9 ? 900 : 40) + texture);
      }
    }
  }
  return v;
}

const std::string& seriesFolder() {
  static const std::string folder = [] {
    const fs::path done = kDir / "complete";
    if (!fs::exists(done)) {
      fs::remove_all(kDir);
      const Volume v = syntheticCt();
      DicomWriteOptions o;
      o.uidSeed = 512300;
      o.studyDate = "20000101";
      if (!writeDicomSeries(v, (kDir / "dicom").string(), o).ok() ||
          !writeVolume(v, (kDir / "ct.nrrd").string()).ok()) {
        return std::string();
      }
      std::ofstream(done) << "ok\n";
    }
    return (kDir / "dicom").string();
  }();
  return folder;
}

void BM_ImportDicomSeries512x512x300(benchmark::State& state) {
  const std::string folder = seriesFolder();
  if (folder.empty()) {
    state.SkipWithError("could not write the benchmark series");
    return;
  }
  for (auto _ : state) {
    auto v = importImage(folder);
    if (!v.ok()) {
      state.SkipWithError(v.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(v->voxels.data());
  }
  state.counters["slices"] = 300;
  state.counters["MB"] = 512.0 * 512 * 300 * 2 / 1e6;
}
BENCHMARK(BM_ImportDicomSeries512x512x300)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ImportNrrd512x512x300(benchmark::State& state) {
  if (seriesFolder().empty()) {
    state.SkipWithError("could not write the benchmark volume");
    return;
  }
  const std::string file = (kDir / "ct.nrrd").string();
  for (auto _ : state) {
    auto v = importImage(file);
    if (!v.ok()) {
      state.SkipWithError(v.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(v->voxels.data());
  }
}
BENCHMARK(BM_ImportNrrd512x512x300)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ScanDicomFolder512x512x300(benchmark::State& state) {
  const std::string folder = seriesFolder();
  for (auto _ : state) {
    auto scan = scanDicomFolder(folder);
    benchmark::DoNotOptimize(scan.ok());
  }
}
BENCHMARK(BM_ScanDicomFolder512x512x300)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MakePhantom(benchmark::State& state) {
  for (auto _ : state) {
    const Phantom p = makePhantom();
    benchmark::DoNotOptimize(p.volume.voxels.data());
  }
}
BENCHMARK(BM_MakePhantom)->Unit(benchmark::kMillisecond);

}  // namespace
