#pragma once
// Image import: DICOM series (a folder), single DICOM files, NRRD (.nrrd/.nhdr), MetaImage (.mha/.mhd) and
// NIfTI (.nii/.nii.gz) into a Volume in HU with its LPS geometry kept exactly; and the inverse (writing),
// which the demo phantom and the tests use.
//
// Every failure on user input is a Result error naming the file and the reason; nothing throws or aborts.
// DICOM files are parsed by GDCM in a child process: Debian builds GDCM with assertions on, and some
// malformed files make it abort (pydicom's rtdose_1frame.dcm, DICOMDIR-nooffset); the child dies, the
// application reports the file.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::io {

using engine::Result;
using engine::Status;

// Called with the fraction done (0..1, non-decreasing); returning false cancels the operation.
using ProgressCallback = std::function<bool(double fraction)>;

struct DicomSeriesInfo {
  std::string seriesUid;
  std::string studyUid;
  std::string patientName;
  std::string patientId;
  std::string studyDescription;
  std::string studyDate;
  std::string seriesDescription;
  std::string seriesNumber;
  std::string modality;
  int rows = 0;
  int columns = 0;
  int sliceCount = 0;              // image files in the series (a multi-frame file counts once)
  std::vector<std::string> files;  // ordered along the slice normal where positions are known
};

struct DicomFolderScan {
  std::vector<DicomSeriesInfo> series;  // sorted by study, series number, then UID
  int filesExamined = 0;
  int filesNotDicom = 0;
  std::vector<std::string> warnings;  // DICOM files without images, files GDCM could not parse...
};

struct ScanOptions {
  bool recursive = false;
  ProgressCallback progress;
  const std::atomic<bool>* cancel = nullptr;
};

// Every DICOM image series in `folder` (its files, not its subfolders unless `recursive`).
// An error when the folder is missing or unreadable, or when the scan is cancelled.
Result<DicomFolderScan> scanDicomFolder(const std::string& folder, const ScanOptions& options = {});
// The series found; an error when there is none.
Result<std::vector<DicomSeriesInfo>> findDicomSeries(const std::string& folder, bool recursive = false);

// A place along a DICOM series where the distance between neighbouring slices differs from the nominal
// spacing: missing slices (a gap of about k spacings) or uneven spacing.
struct SliceGap {
  int sliceBefore = 0;          // index (in slice order) of the slice before the gap
  double positionBefore = 0.0;  // mm along the slice normal (ImagePositionPatient · normal)
  double positionAfter = 0.0;
  double distance = 0.0;  // mm
  double nominal = 0.0;   // mm: the spacing the Volume uses (the median distance)
  int missingSlices = 0;  // round(distance / nominal) − 1; 0 for a merely uneven step
};

struct ImportOptions {
  std::string seriesUid;             // which series of a folder; required when it holds several
  bool recursive = false;            // look for DICOM files in subfolders too
  bool rejectUnevenSpacing = false;  // an error instead of warnings when slices are missing or uneven
  ProgressCallback progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct ImportReport {
  std::string format;                        // as VolumeMetadata::sourceFormat
  std::vector<std::string> files;            // the files read, in slice order
  std::vector<double> slicePositions;        // DICOM series: mm along the normal, in slice order
  std::vector<SliceGap> gaps;                // DICOM series: missing or unevenly spaced slices
  std::vector<std::string> warnings;         // also copied into Volume::metadata.warnings
  std::vector<DicomSeriesInfo> seriesFound;  // DICOM folder: every series in it
};

struct ImportResult {
  Volume volume;
  ImportReport report;
};

// `path` is a folder (a DICOM series), a DICOM file (any name), or .nrrd/.nhdr/.mha/.mhd/.nii/.nii.gz.
// A DICOM series is stacked in the order of ImagePositionPatient · normal with the median slice distance
// as spacing; missing or uneven slices are reported (warnings and gaps), never silently smoothed over.
// Stored values are rescaled to HU (slope/intercept), rounded to integers and clamped to int16; either
// is reported as a warning when it changes a value.
Result<ImportResult> importImageWithReport(const std::string& path, const ImportOptions& options = {});
Result<Volume> importImage(const std::string& path, const ImportOptions& options = {});

// Writing -------------------------------------------------------------------------------------------

// .nrrd/.nhdr/.mha/.mhd/.nii/.nii.gz by extension; NRRD and MetaImage are gzip-compressed. The bytes depend
// only on the volume (no time stamps), so the same volume gives the same file.
Status writeVolume(const Volume& volume, const std::string& path);

struct DicomWriteOptions {
  // UIDs: derived from `uidSeed` when empty (so the same seed gives the same UIDs).
  std::string studyUid;
  std::string seriesUid;
  std::string frameOfReferenceUid;
  unsigned long long uidSeed = 0;
  std::string modality = "CT";
  std::string patientName = "Anonymous";
  std::string patientId = "0";
  std::string studyDescription;
  std::string seriesDescription;
  std::string studyDate;  // YYYYMMDD; empty: GDCM writes today's date and time
  std::string studyTime;  // HHMMSS, with studyDate; empty: 000000
  std::string manufacturer = "NeedleSteer";
  int seriesNumber = 1;
  double rescaleIntercept = -1024.0;  // stored = HU − intercept (slope 1), as CT scanners write
  std::string filePrefix = "slice";   // files are <prefix>_0000.dcm, <prefix>_0001.dcm, ... (k order)
};

// One file per k-slice (CT Image Storage, ImagePositionPatient of each slice, one Study/Series/Frame of
// Reference UID for all). Creates `folder` if needed.
Status writeDicomSeries(const Volume& volume, const std::string& folder,
                        const DicomWriteOptions& options = {});

}  // namespace needlesteer::io
