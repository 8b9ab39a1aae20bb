// A 512 × 512 × 600 DICOM series (315 MB of int16) must import with about one volume's worth of memory:
// slices go straight into the Volume's buffer, never through a float or second copy.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "needlesteer/io/imaging/image_import.hpp"

namespace fs = std::filesystem;
using namespace needlesteer::io;

namespace {

long peakRssKiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

}  // namespace

TEST(ImportLarge, SeriesOf600SlicesNeedsOneVolumeOfMemory) {
  const fs::path dir = fs::temp_directory_path() / ("needlesteer_large_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::array<int, 3> size{512, 512, 600};
  // Written by a child process, so that this process never holds the source volume.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    Volume v;
    v.size = size;
    v.spacing = {0.7, 0.7, 0.8};
    v.origin = {-180, -180, -240};
    v.voxels.resize(static_cast<std::size_t>(size[0]) * size[1] * size[2]);
    for (std::size_t i = 0; i < v.voxels.size(); ++i) v.voxels[i] = static_cast<Voxel>(-1000 + (i % 3000));
    _exit(writeDicomSeries(v, dir.string()).ok() ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "could not write the series into " << dir;

  const long before = peakRssKiB();
  auto result = importImage(dir.string());
  const long after = peakRssKiB();
  fs::remove_all(dir);
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result.value();
  EXPECT_EQ(v.size, size);
  EXPECT_NEAR(v.spacing[2], 0.8, 1e-9);
  EXPECT_EQ(v.at(0, 0, 0), -1000);
  const std::size_t last = v.voxels.size() - 1;
  EXPECT_EQ(v.voxels[last], static_cast<Voxel>(-1000 + (last % 3000)));
  const double volumeMiB = static_cast<double>(v.voxels.size() * sizeof(Voxel)) / 1048576.0;
  const double grewMiB = static_cast<double>(after - before) / 1024.0;
  RecordProperty("volume_MiB", std::to_string(volumeMiB));
  RecordProperty("peak_growth_MiB", std::to_string(grewMiB));
  EXPECT_LT(grewMiB, 1.15 * volumeMiB + 32)
      << "the import's peak memory grew by " << grewMiB << " MiB for a " << volumeMiB << " MiB volume";
}
