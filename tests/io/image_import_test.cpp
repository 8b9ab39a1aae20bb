// Import of files nobody in this project wrote: pydicom's DICOM test files (python3-pydicom) and ITK's
// example images (insighttoolkit5-examples). Expected numbers come from those packages: their README, the
// DICOM tags as gdcmdump prints them, the raw pixel bytes (gdcmraw, or the .raw files beside the headers),
// and the NRRD/MetaImage/NIfTI headers.
#include "needlesteer/io/imaging/image_import.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace needlesteer::io;

namespace {

const fs::path kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
const fs::path kItkData = "/usr/share/doc/insighttoolkit5-examples/examples/Data";

#define REQUIRE_PYDICOM()                     \
  if (!fs::exists(kPydicom / "CT_small.dcm")) \
  GTEST_SKIP() << "python3-pydicom's test files are missing (" << kPydicom << "): install python3-pydicom"
#define REQUIRE_ITK_EXAMPLES()                                              \
  if (!fs::exists(kItkData / "BrainProtonDensity3Slices.mha"))              \
  GTEST_SKIP() << "insighttoolkit5-examples' data is missing (" << kItkData \
               << "): install insighttoolkit5-examples"

using needlesteer::test::TempDir;

std::vector<unsigned char> readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Volume smallVolume(std::array<int, 3> size) {
  Volume v;
  v.size = size;
  v.spacing = {0.75, 0.8, 1.25};
  v.origin = {-12.5, 30.25, 101.0};
  const double a = 0.3;  // a rotation about z: the geometry must survive the round trip exactly
  v.direction = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  v.modality = "CT";
  v.voxels.resize(static_cast<std::size_t>(size[0]) * size[1] * size[2]);
  for (std::size_t i = 0; i < v.voxels.size(); ++i) v.voxels[i] = static_cast<Voxel>(-1000 + (i * 37) % 4000);
  return v;
}

}  // namespace

// ---- DICOM files -------------------------------------------------------------------------------------

TEST(ImportDicom, CtSmallGeometryAndHounsfieldUnits) {
  REQUIRE_PYDICOM();
  const fs::path file = kPydicom / "CT_small.dcm";
  auto result = importImageWithReport(file.string());
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result->volume;
  // gdcmdump: (0028,0010) Rows 128, (0028,0011) Columns 128, (0028,0030) PixelSpacing 0.661468\0.661468,
  // (0020,0032) ImagePositionPatient -158.135803\-179.035797\-75.699997, (0020,0037) 1\0\0\0\1\0,
  // (0018,0050) SliceThickness 5, (0028,1052) RescaleIntercept -1024, (0028,1053) RescaleSlope 1.
  EXPECT_EQ(v.size, (std::array<int, 3>{128, 128, 1}));
  EXPECT_NEAR(v.spacing[0], 0.661468, 1e-9);
  EXPECT_NEAR(v.spacing[1], 0.661468, 1e-9);
  EXPECT_NEAR(v.spacing[2], 5.0, 1e-9);
  EXPECT_NEAR(v.origin[0], -158.135803, 1e-9);
  EXPECT_NEAR(v.origin[1], -179.035797, 1e-9);
  EXPECT_NEAR(v.origin[2], -75.699997, 1e-9);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(v.direction[i], i % 4 == 0 ? 1.0 : 0.0, 1e-12);
  EXPECT_EQ(v.modality, "CT");
  EXPECT_EQ(v.metadata.patientName, "CompressedSamples^CT1");
  EXPECT_EQ(v.metadata.seriesUid, "1.3.6.1.4.1.5962.1.3.1.1.20040119072730.12322");
  EXPECT_EQ(result->report.format, "DICOM");
  // Stored values from `gdcmraw -i CT_small.dcm` (int16, row-major): [row 0, col 0] = 175,
  // [64, 64] = 1928, [10, 20] = 185; smallest 128, largest 2191. HU = stored − 1024.
  EXPECT_EQ(v.at(0, 0, 0), 175 - 1024);
  EXPECT_EQ(v.at(64, 64, 0), 1928 - 1024);
  EXPECT_EQ(v.at(20, 10, 0), 185 - 1024);
  EXPECT_EQ(v.valueRange(), (std::pair<Voxel, Voxel>{128 - 1024, 2191 - 1024}));
  EXPECT_TRUE(result->report.warnings.empty()) << result->report.warnings.front();
  // Index ↔ LPS point: the centre of voxel (i, j) is origin + (i·Δx, j·Δy, 0).
  const auto p = v.indexToPhysical({10, 20, 0});
  EXPECT_NEAR(p[0], -158.135803 + 10 * 0.661468, 1e-9);
  EXPECT_NEAR(p[1], -179.035797 + 20 * 0.661468, 1e-9);
  const auto back = v.physicalToIndex(p);
  EXPECT_NEAR(back[0], 10, 1e-9);
  EXPECT_NEAR(back[1], 20, 1e-9);
}

TEST(ImportDicom, TruncatedFileIsAClearError) {
  REQUIRE_PYDICOM();
  const std::string file = (kPydicom / "MR_truncated.dcm").string();
  auto result = importImage(file);
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(contains(result.error(), file)) << result.error();
  EXPECT_TRUE(contains(result.error(), "truncated")) << result.error();
}

// Debian's GDCM is built with assertions on and aborts on this file; the import must survive it.
TEST(ImportDicom, FileThatAbortsGdcmIsAnErrorNotACrash) {
  REQUIRE_PYDICOM();
  const std::string file = (kPydicom / "rtdose_1frame.dcm").string();
  auto result = importImage(file);
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(contains(result.error(), file)) << result.error();
  EXPECT_TRUE(contains(result.error(), "GDCM aborted")) << result.error();
  // And the next import works: the abort happened in another process.
  EXPECT_TRUE(importImage((kPydicom / "CT_small.dcm").string()).ok());
}

TEST(ImportDicom, DicomWithoutImageIsAClearError) {
  REQUIRE_PYDICOM();
  for (const char* name : {"rtplan.dcm", "test-SR.dcm"}) {
    const std::string file = (kPydicom / name).string();
    auto result = importImage(file);
    ASSERT_FALSE(result.ok()) << name;
    EXPECT_TRUE(contains(result.error(), file)) << result.error();
    EXPECT_TRUE(contains(result.error(), "without an image")) << result.error();
  }
  EXPECT_TRUE(contains(importImage((kPydicom / "rtplan.dcm").string()).error(), "RT Plan Storage"));
}

// ---- DICOM series ------------------------------------------------------------------------------------

// pydicom's dicomdirtests/77654033/CT2: 4 slices at z = −99.48, 103.02, 104.27, 105.52
// (ImagePositionPatient), 1.25 mm apart but for a 202.5 mm gap after the first: the gap must be reported,
// with its positions.
TEST(ImportDicomSeries, GapIsReportedWithItsPositions) {
  REQUIRE_PYDICOM();
  const fs::path folder = kPydicom / "dicomdirtests" / "77654033" / "CT2";
  auto result = importImageWithReport(folder.string());
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result->volume;
  EXPECT_EQ(v.size, (std::array<int, 3>{16, 16, 4}));
  EXPECT_NEAR(v.spacing[0], 0.488281, 1e-9);
  EXPECT_NEAR(v.spacing[2], 1.25, 1e-6);
  EXPECT_NEAR(v.origin[0], -125.0, 1e-9);
  EXPECT_NEAR(v.origin[1], -128.100006, 1e-9);
  EXPECT_NEAR(v.origin[2], -99.480003, 1e-9);
  const ImportReport& r = result->report;
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].sliceBefore, 0);
  EXPECT_NEAR(r.gaps[0].positionBefore, -99.480003, 1e-6);
  EXPECT_NEAR(r.gaps[0].positionAfter, 103.019997, 1e-6);
  EXPECT_NEAR(r.gaps[0].distance, 202.5, 1e-5);
  EXPECT_EQ(r.gaps[0].missingSlices, 161);  // 202.5 / 1.25 − 1
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_TRUE(contains(r.warnings[0], "missing slices")) << r.warnings[0];
  EXPECT_TRUE(contains(r.warnings[0], "-99.48")) << r.warnings[0];
  EXPECT_TRUE(contains(r.warnings[0], "103.02")) << r.warnings[0];
  EXPECT_EQ(v.metadata.warnings, r.warnings);  // the warnings travel with the volume
  // A caller that wants no approximation gets an error instead.
  ImportOptions strict;
  strict.rejectUnevenSpacing = true;
  auto rejected = importImage(folder.string(), strict);
  ASSERT_FALSE(rejected.ok());
  EXPECT_TRUE(contains(rejected.error(), "missing")) << rejected.error();
}

// CT5N: InstanceNumber 6…10 runs against the position (z = 8.7625 down to −1.2375): slices are ordered by
// position along the normal, not by file name or instance number.
TEST(ImportDicomSeries, SlicesAreOrderedByPosition) {
  REQUIRE_PYDICOM();
  const fs::path folder = kPydicom / "dicomdirtests" / "98892001" / "CT5N";
  auto result = importImageWithReport(folder.string());
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result->volume;
  EXPECT_EQ(v.size, (std::array<int, 3>{16, 16, 5}));
  EXPECT_NEAR(v.spacing[2], 2.5, 1e-9);
  EXPECT_NEAR(v.origin[0], -72.199997, 1e-9);
  EXPECT_NEAR(v.origin[1], -143.0, 1e-9);
  EXPECT_NEAR(v.origin[2], -1.2375, 1e-9);
  const ImportReport& r = result->report;
  ASSERT_EQ(r.files.size(), 5u);
  EXPECT_EQ(fs::path(r.files.front()).filename(), "3353");
  EXPECT_EQ(fs::path(r.files.back()).filename(), "2062");
  ASSERT_EQ(r.slicePositions.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(r.slicePositions[k], -1.2375 + 2.5 * k, 1e-9);
  EXPECT_TRUE(r.gaps.empty());
  EXPECT_EQ(v.metadata.seriesDescription, "SmartScore - Gated 0.5 sec");
}

// The same real files with the middle one removed: one missing slice between z = 1.2625 and 6.2625.
TEST(ImportDicomSeries, MissingSliceIsReported) {
  REQUIRE_PYDICOM();
  TempDir dir("missing_slice");
  for (const char* name : {"2062", "2392", "3023", "3353"}) {  // 2693 (z = 3.7625) left out
    fs::copy_file(kPydicom / "dicomdirtests" / "98892001" / "CT5N" / name, dir / name);
  }
  auto result = importImageWithReport(dir.path().string());
  ASSERT_TRUE(result.ok()) << result.error();
  EXPECT_EQ(result->volume.size[2], 4);
  EXPECT_NEAR(result->volume.spacing[2], 2.5, 1e-9);
  const ImportReport& r = result->report;
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].sliceBefore, 1);
  EXPECT_NEAR(r.gaps[0].positionBefore, 1.2625, 1e-9);
  EXPECT_NEAR(r.gaps[0].positionAfter, 6.2625, 1e-9);
  EXPECT_EQ(r.gaps[0].missingSlices, 1);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_TRUE(contains(r.warnings[0], "1.2625") && contains(r.warnings[0], "6.2625")) << r.warnings[0];
}

// CT2N holds two scouts of one series in different orientations: stacking them would be a wrong volume.
TEST(ImportDicomSeries, MixedOrientationsAreAnError) {
  REQUIRE_PYDICOM();
  const fs::path folder = kPydicom / "dicomdirtests" / "98892001" / "CT2N";
  auto result = importImage(folder.string());
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(contains(result.error(), "different orientations")) << result.error();
  EXPECT_TRUE(contains(result.error(), folder.string())) << result.error();
}

TEST(ImportDicomSeries, SeveralSeriesNeedAChoice) {
  REQUIRE_PYDICOM();
  const fs::path folder = kPydicom / "dicomdirtests" / "98892001";
  const std::string scout = "1.3.6.1.4.1.5962.1.1.0.0.0.1194734704.16302.0.2";
  const std::string gated = "1.3.6.1.4.1.5962.1.1.0.0.0.1194734704.16302.0.6";
  ImportOptions options;
  options.recursive = true;
  auto ambiguous = importImage(folder.string(), options);
  ASSERT_FALSE(ambiguous.ok());
  EXPECT_TRUE(contains(ambiguous.error(), scout)) << ambiguous.error();
  EXPECT_TRUE(contains(ambiguous.error(), gated)) << ambiguous.error();
  options.seriesUid = gated;
  auto chosen = importImageWithReport(folder.string(), options);
  ASSERT_TRUE(chosen.ok()) << chosen.error();
  EXPECT_EQ(chosen->volume.size[2], 5);
  EXPECT_EQ(chosen->volume.metadata.seriesUid, gated);
  EXPECT_EQ(chosen->report.seriesFound.size(), 2u);
  options.seriesUid = "1.2.3.4";
  auto unknown = importImage(folder.string(), options);
  ASSERT_FALSE(unknown.ok());
  EXPECT_TRUE(contains(unknown.error(), "1.2.3.4") && contains(unknown.error(), gated)) << unknown.error();
  // Without `recursive` the folder itself holds no DICOM file.
  EXPECT_FALSE(importImage(folder.string()).ok());
}

// pydicom's README lists patient 77654033 (Doe^Archibald): three CR series of one image and a CT of four.
TEST(ImportDicomSeries, FindSeriesListsWhatTheReadmeDescribes) {
  REQUIRE_PYDICOM();
  auto series = findDicomSeries((kPydicom / "dicomdirtests" / "77654033").string(), true);
  ASSERT_TRUE(series.ok()) << series.error();
  ASSERT_EQ(series->size(), 4u);
  int cr = 0;
  int ct = 0;
  for (const auto& s : *series) {
    EXPECT_EQ(s.patientName, "Doe^Archibald");
    EXPECT_EQ(static_cast<int>(s.files.size()), s.sliceCount);
    if (s.modality == "CR") {
      ++cr;
      EXPECT_EQ(s.sliceCount, 1);
    }
    if (s.modality == "CT") {
      ++ct;
      EXPECT_EQ(s.sliceCount, 4);
      EXPECT_EQ(s.rows, 16);
      EXPECT_EQ(fs::path(s.files.front()).filename(), "17106");  // the lowest z
    }
  }
  EXPECT_EQ(cr, 3);
  EXPECT_EQ(ct, 1);
}

// dicomdirtests/ holds only DICOMDIRs, one of which (DICOMDIR-nooffset) makes GDCM abort.
TEST(ImportDicomSeries, FolderWithoutImagesIsAnErrorEvenWhenGdcmAborts) {
  REQUIRE_PYDICOM();
  const fs::path folder = kPydicom / "dicomdirtests";
  auto scan = scanDicomFolder(folder.string());
  ASSERT_TRUE(scan.ok()) << scan.error();
  EXPECT_TRUE(scan->series.empty());
  bool abortReported = false;
  for (const auto& w : scan->warnings) abortReported = abortReported || contains(w, "DICOMDIR-nooffset");
  EXPECT_TRUE(abortReported);
  auto result = importImage(folder.string());
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(contains(result.error(), "no DICOM image series")) << result.error();
  EXPECT_TRUE(contains(result.error(), folder.string())) << result.error();
}

TEST(ImportDicomSeries, WrittenSeriesRoundTripsAndADeletedSliceIsReported) {
  TempDir dir("written_series");
  const Volume source = smallVolume({12, 10, 8});
  DicomWriteOptions options;
  options.uidSeed = 42;
  ASSERT_TRUE(writeDicomSeries(source, (dir / "series").string(), options).ok());
  auto back = importImage((dir / "series").string());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(sameGeometry(back.value(), source, 1e-6));
  EXPECT_EQ(back->voxels, source.voxels);
  EXPECT_EQ(back->modality, "CT");
  // Remove slice 3 (z index): a gap of two spacings between slices 2 and 4.
  fs::remove(dir / "series" / "slice_0003.dcm");
  auto gapped = importImageWithReport((dir / "series").string());
  ASSERT_TRUE(gapped.ok()) << gapped.error();
  ASSERT_EQ(gapped->report.gaps.size(), 1u);
  EXPECT_EQ(gapped->report.gaps[0].sliceBefore, 2);
  EXPECT_EQ(gapped->report.gaps[0].missingSlices, 1);
  EXPECT_NEAR(gapped->report.gaps[0].distance, 2 * 1.25, 1e-6);
  const double z2 = source.indexToPhysical({0, 0, 2})[2];
  EXPECT_NEAR(gapped->report.gaps[0].positionBefore, z2, 1e-6);
}

// ---- NRRD, MetaImage, NIfTI (ITK's examples) -----------------------------------------------------------

// BrainProtonDensitySliceBorder20DirectionPlus30.nhdr: "sizes: 221 257", "space directions: (0.866025,0.5)
// (-0.5,0.866025)": axis i points at +30°, axis j at 120°; the pixels are the bytes of the .raw file.
TEST(ImportNrrd, DirectionPlus30IsA30DegreeRotation) {
  REQUIRE_ITK_EXAMPLES();
  const fs::path file = kItkData / "BrainProtonDensitySliceBorder20DirectionPlus30.nhdr";
  auto result = importImageWithReport(file.string());
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result->volume;
  EXPECT_EQ(result->report.format, "NRRD");
  EXPECT_EQ(v.size, (std::array<int, 3>{221, 257, 1}));
  const double c = std::cos(std::numbers::pi / 6);
  const double s = std::sin(std::numbers::pi / 6);
  const std::array<double, 9> rotation{c, -s, 0, s, c, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(v.direction[i], rotation[i], 1e-6) << i;
  EXPECT_NEAR(v.spacing[0], 1.0, 1e-6);
  EXPECT_NEAR(v.spacing[1], 1.0, 1e-6);
  EXPECT_NEAR(v.origin[0], 0.0, 1e-12);
  const auto raw = readBytes(kItkData / "BrainProtonDensitySliceBorder20DirectionPlus30.raw");
  ASSERT_EQ(raw.size(), v.voxels.size());
  for (std::size_t i = 0; i < raw.size(); ++i) ASSERT_EQ(v.voxels[i], raw[i]) << i;
  // Voxel (10, 0) lies 10 mm along the +30° direction.
  const auto p = v.indexToPhysical({10, 0, 0});
  EXPECT_NEAR(p[0], 10 * c, 1e-5);
  EXPECT_NEAR(p[1], 10 * s, 1e-5);
}

// The MetaImage twin (TransformMatrix = 0.8660254 0.5 −0.5 0.8660254, zlib-compressed pixels) gives the same.
TEST(ImportMetaImage, DirectionPlus30MatchesTheNrrd) {
  REQUIRE_ITK_EXAMPLES();
  auto mhd = importImage((kItkData / "BrainProtonDensitySliceBorder20DirectionPlus30.mhd").string());
  auto nrrd = importImage((kItkData / "BrainProtonDensitySliceBorder20DirectionPlus30.nhdr").string());
  ASSERT_TRUE(mhd.ok()) << mhd.error();
  ASSERT_TRUE(nrrd.ok()) << nrrd.error();
  EXPECT_TRUE(sameGeometry(mhd.value(), nrrd.value(), 1e-6));
  EXPECT_EQ(mhd->voxels, nrrd->voxels);
}

// BrainProtonDensity3Slices.mha: "DimSize = 181 217 3", "ElementSpacing = 1.0 1.0 1.0", MET_UCHAR in the
// .raw.
TEST(ImportMetaImage, ThreeSlicesMatchTheRawFile) {
  REQUIRE_ITK_EXAMPLES();
  auto result = importImageWithReport((kItkData / "BrainProtonDensity3Slices.mha").string());
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result->volume;
  EXPECT_EQ(result->report.format, "MetaImage");
  EXPECT_EQ(v.size, (std::array<int, 3>{181, 217, 3}));
  EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(v.origin, (std::array<double, 3>{0, 0, 0}));
  const auto raw = readBytes(kItkData / "BrainProtonDensity3Slices.raw");
  ASSERT_EQ(raw.size(), v.voxels.size());
  for (std::size_t i = 0; i < raw.size(); ++i) ASSERT_EQ(v.voxels[i], raw[i]) << i;
}

// KmeansTest_T1UCharRaw.nii.gz header: dim = 3 128 128 62, datatype 4 (int16), pixdim 2 2 3, sform_code 1
// with srow_x = −2 0 0 0, srow_y = 0 0 3 −254, srow_z = 0 2 0 0 (RAS). In LPS (x and y negated): axis i →
// (1, 0, 0), axis j → (0, 0, 1), axis k → (0, −1, 0), origin (0, 254, 0). Voxel values from the
// decompressed data (offset 352): (64, 64, 31) = 97, (70, 50, 20) = 69, (60, 80, 40) = 99.
TEST(ImportNifti, GzippedHeaderGeometryAndValues) {
  REQUIRE_ITK_EXAMPLES();
  auto result = importImageWithReport((kItkData / "KmeansTest_T1UCharRaw.nii.gz").string());
  ASSERT_TRUE(result.ok()) << result.error();
  const Volume& v = result->volume;
  EXPECT_EQ(result->report.format, "NIfTI");
  EXPECT_EQ(v.size, (std::array<int, 3>{128, 128, 62}));
  EXPECT_NEAR(v.spacing[0], 2.0, 1e-6);
  EXPECT_NEAR(v.spacing[1], 2.0, 1e-6);
  EXPECT_NEAR(v.spacing[2], 3.0, 1e-6);
  const std::array<double, 9> lps{1, 0, 0, 0, 0, -1, 0, 1, 0};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(v.direction[i], lps[i], 1e-6) << i;
  EXPECT_NEAR(v.origin[0], 0.0, 1e-4);
  EXPECT_NEAR(v.origin[1], 254.0, 1e-4);
  EXPECT_NEAR(v.origin[2], 0.0, 1e-4);
  EXPECT_EQ(v.at(64, 64, 31), 97);
  EXPECT_EQ(v.at(70, 50, 20), 69);
  EXPECT_EQ(v.at(60, 80, 40), 99);
  EXPECT_EQ(v.valueRange(), (std::pair<Voxel, Voxel>{0, 255}));
}

TEST(ImportRoundTrip, EveryWrittenFormatGivesBackTheVolume) {
  TempDir dir("roundtrip");
  const Volume source = smallVolume({9, 7, 5});
  for (const char* name : {"v.nrrd", "v.nhdr", "v.mha", "v.mhd", "v.nii", "v.nii.gz"}) {
    const std::string file = (dir / name).string();
    ASSERT_TRUE(writeVolume(source, file).ok()) << name;
    auto back = importImage(file);
    ASSERT_TRUE(back.ok()) << back.error();
    // NIfTI stores its geometry in float32.
    EXPECT_TRUE(sameGeometry(back.value(), source, contains(name, ".nii") ? 1e-4 : 1e-9)) << name;
    EXPECT_EQ(back->voxels, source.voxels) << name;
  }
}

// ---- Errors: each names the file and the reason ----------------------------------------------------

TEST(ImportErrors, MissingEmptyAndUnsupportedFiles) {
  TempDir dir("errors");
  const std::string missing = (dir / "nothing_here.nrrd").string();
  auto r1 = importImage(missing);
  ASSERT_FALSE(r1.ok());
  EXPECT_TRUE(contains(r1.error(), missing) && contains(r1.error(), "no such file")) << r1.error();

  const std::string empty = (dir / "empty.nii").string();
  writeText(empty, "");
  auto r2 = importImage(empty);
  ASSERT_FALSE(r2.ok());
  EXPECT_TRUE(contains(r2.error(), empty) && contains(r2.error(), "empty")) << r2.error();

  const std::string text = (dir / "notes.txt").string();
  writeText(text, "not an image\n");
  auto r3 = importImage(text);
  ASSERT_FALSE(r3.ok());
  EXPECT_TRUE(contains(r3.error(), text) && contains(r3.error(), "unsupported file type '.txt'"))
      << r3.error();

  const std::string fake = (dir / "fake.nrrd").string();
  writeText(fake, "hello, I am not a NRRD file\n");
  auto r4 = importImage(fake);
  ASSERT_FALSE(r4.ok());
  EXPECT_TRUE(contains(r4.error(), fake) && contains(r4.error(), "NRRD")) << r4.error();

  const std::string garbage = (dir / "garbage.nii").string();
  std::string bytes(4096, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 7919) % 251);
  writeText(garbage, bytes);
  auto r5 = importImage(garbage);
  ASSERT_FALSE(r5.ok());
  EXPECT_TRUE(contains(r5.error(), garbage)) << r5.error();

  const std::string fakeDicom = (dir / "fake.dcm").string();
  writeText(fakeDicom, std::string(200, 'x'));
  auto r6 = importImage(fakeDicom);
  ASSERT_FALSE(r6.ok());
  EXPECT_TRUE(contains(r6.error(), fakeDicom) && contains(r6.error(), "not a DICOM file")) << r6.error();

  auto r7 = importImage(dir.path().string());  // a folder without DICOM files
  ASSERT_FALSE(r7.ok());
  EXPECT_TRUE(contains(r7.error(), "no DICOM image series")) << r7.error();
}

TEST(ImportErrors, PngIsNotSupported) {
  REQUIRE_ITK_EXAMPLES();
  const std::string png = (kItkData / "BrainProtonDensitySlice.png").string();
  auto result = importImage(png);
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(contains(result.error(), png) && contains(result.error(), "unsupported file type '.png'"))
      << result.error();
}

// Issue 18: headers that claim 60000 × 60000 voxels over 100 bytes of data took 7.1 GB and 25–42 s before
// bad_alloc or a "truncated" error; a data file that is a device was read. Each is now refused before
// the voxels are allocated: the process's peak memory (the kernel's ru_maxrss) stays far below 7 GB.
TEST(ImportErrors, HeadersThatClaimMoreThanTheirDataHoldAreRefusedBeforeAllocating) {
  TempDir dir("claims");
  writeText(dir / "big.raw", std::string(100, '\x11'));
  writeText(dir / "big.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 60000 60000 1\nElementType = MET_SHORT\n"
                             "ElementSpacing = 1 1 1\nElementDataFile = big.raw\n");
  writeText(dir / "big.nhdr", "NRRD0004\ntype: short\ndimension: 3\nsizes: 60000 60000 1\nspacings: 1 1 1\n"
                              "encoding: raw\nendian: little\ndata file: big.raw\n");
  // gzip: 1000 bytes can hold at most 1032 times as much.
  writeText(dir / "inline.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 60000 60000 1\nspacings: 1 1 1\n"
                                 "encoding: gzip\nendian: little\n\n" + std::string(1000, '\x1f'));
  writeText(dir / "zero.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 4 4 1\nElementType = MET_SHORT\n"
                              "ElementSpacing = 1 1 1\nElementDataFile = /dev/zero\n");
  writeText(dir / "random.nhdr", "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 4 1\nspacings: 1 1 1\n"
                                 "encoding: raw\nendian: little\ndata file: /dev/urandom\n");
  const std::pair<const char*, const char*> cases[] = {
      {"big.mhd", "its data can hold at most 100 bytes, the header announces 7200000000"},
      {"big.nhdr", "its data can hold at most 100 bytes, the header announces 7200000000"},
      {"inline.nrrd", "its data can hold at most 1032000 bytes, the header announces 7200000000"},
      {"zero.mhd", "its data file is not a regular file"},
      {"random.nhdr", "its data file is not a regular file"},
  };
  for (const auto& [name, expected] : cases) {
    const std::string file = (dir / name).string();
    auto r = importImage(file);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_TRUE(contains(r.error(), file) && contains(r.error(), expected)) << r.error();
  }
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_SELF, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 1024L * 1024L) << "peak " << usage.ru_maxrss << " KiB";  // under 1 GiB
}

TEST(ImportErrors, TruncatedAndCorruptCopiesOfRealFiles) {
  REQUIRE_ITK_EXAMPLES();
  TempDir dir("corrupt");
  // MetaImage whose .raw lost its second half.
  fs::copy_file(kItkData / "BrainProtonDensity3Slices.mha", dir / "BrainProtonDensity3Slices.mha");
  const auto raw = readBytes(kItkData / "BrainProtonDensity3Slices.raw");
  writeText(dir / "BrainProtonDensity3Slices.raw", std::string(raw.begin(), raw.begin() + raw.size() / 2));
  const std::string mha = (dir / "BrainProtonDensity3Slices.mha").string();
  auto r1 = importImage(mha);
  ASSERT_FALSE(r1.ok());
  EXPECT_TRUE(contains(r1.error(), mha)) << r1.error();
  // NRRD header whose data file is missing.
  fs::copy_file(kItkData / "BrainProtonDensitySliceBorder20DirectionPlus30.nhdr", dir / "lonely.nhdr");
  const std::string nhdr = (dir / "lonely.nhdr").string();
  auto r2 = importImage(nhdr);
  ASSERT_FALSE(r2.ok());
  EXPECT_TRUE(contains(r2.error(), nhdr)) << r2.error();
  // NIfTI cut short inside its gzip stream.
  const auto nii = readBytes(kItkData / "KmeansTest_T1UCharRaw.nii.gz");
  writeText(dir / "cut.nii.gz", std::string(nii.begin(), nii.begin() + nii.size() / 3));
  const std::string cut = (dir / "cut.nii.gz").string();
  auto r3 = importImage(cut);
  ASSERT_FALSE(r3.ok());
  EXPECT_TRUE(contains(r3.error(), cut)) << r3.error();
  // A DICOM file cut in its pixel data (CT_small keeps its header, loses the last 10 000 bytes).
  if (fs::exists(kPydicom / "CT_small.dcm")) {
    const auto ct = readBytes(kPydicom / "CT_small.dcm");
    writeText(dir / "cut.dcm", std::string(ct.begin(), ct.end() - 10000));
    const std::string cutDicom = (dir / "cut.dcm").string();
    auto r4 = importImage(cutDicom);
    ASSERT_FALSE(r4.ok());
    EXPECT_TRUE(contains(r4.error(), cutDicom) && contains(r4.error(), "truncated")) << r4.error();
  }
}

// ---- Progress and cancellation ----------------------------------------------------------------------

TEST(ImportProgress, ReportsMonotonicProgressAndHonoursCancellation) {
  TempDir dir("progress");
  ASSERT_TRUE(writeDicomSeries(smallVolume({16, 16, 20}), (dir / "s").string()).ok());
  std::vector<double> seen;
  ImportOptions options;
  options.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  ASSERT_TRUE(importImage((dir / "s").string(), options).ok());
  ASSERT_GE(seen.size(), 20u);  // at least one report per slice
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);

  // The callback says stop half-way.
  options.progress = [](double f) { return f < 0.5; };
  auto stopped = importImage((dir / "s").string(), options);
  ASSERT_FALSE(stopped.ok());
  EXPECT_TRUE(contains(stopped.error(), "cancelled")) << stopped.error();

  // The flag, set from elsewhere (here: before starting).
  std::atomic<bool> cancel{true};
  ImportOptions flagged;
  flagged.cancel = &cancel;
  auto flaggedResult = importImage((dir / "s").string(), flagged);
  ASSERT_FALSE(flaggedResult.ok());
  EXPECT_TRUE(contains(flaggedResult.error(), "cancelled")) << flaggedResult.error();
  // Single files too.
  ASSERT_TRUE(writeVolume(smallVolume({8, 8, 8}), (dir / "v.nrrd").string()).ok());
  EXPECT_TRUE(contains(importImage((dir / "v.nrrd").string(), flagged).error(), "cancelled"));
}

TEST(ImportValues, FloatImagesAreRoundedAndTheRoundingIsReported) {
  TempDir dir("float");
  // A MetaImage of floats written by hand: 200 × 1 × 1, values 1.4, −2.6, 40000 (out of int16), then 7s.
  const auto header = [&](const std::string& name) {
    writeText(dir / (name + ".mhd"),
              "ObjectType = Image\nNDims = 3\nDimSize = 200 1 1\nElementType = MET_FLOAT\n"
              "ElementSpacing = 1 1 1\nElementByteOrderMSB = False\nElementDataFile = " +
                  name + ".raw\n");
  };
  std::vector<float> values(200, 7.0f);
  values[0] = 1.4f;
  values[1] = -2.6f;
  values[2] = 40000.0f;
  header("f");
  writeText(dir / "f.raw",
            std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
  auto result = importImageWithReport((dir / "f.mhd").string());
  ASSERT_TRUE(result.ok()) << result.error();
  EXPECT_EQ(result->volume.voxels[0], 1);
  EXPECT_EQ(result->volume.voxels[1], -3);
  EXPECT_EQ(result->volume.voxels[2], 32767);
  EXPECT_EQ(result->volume.voxels[3], 7);
  ASSERT_EQ(result->report.warnings.size(), 2u);
  EXPECT_TRUE(contains(result->report.warnings[0], "rounded")) << result->report.warnings[0];
  EXPECT_TRUE(contains(result->report.warnings[1], "clamped")) << result->report.warnings[1];
  // When many values do not fit, the volume would be wrong, not approximate: an error.
  for (int i = 0; i < 10; ++i) values[10 + i] = 1e6f;
  header("g");
  writeText(dir / "g.raw",
            std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
  auto wrong = importImage((dir / "g.mhd").string());
  ASSERT_FALSE(wrong.ok());
  EXPECT_TRUE(contains(wrong.error(), "g.mhd") && contains(wrong.error(), "outside")) << wrong.error();
}
