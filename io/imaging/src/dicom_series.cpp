// DICOM import: series selection, slice order, geometry and gap checks, and the volume they make (headers:
// dicom_header.cpp, folder scan: dicom_scan.cpp, pixels: dicom_decode.cpp). GDCM runs only in child
// processes (child_process.hpp), so a GDCM abort on a malformed file becomes an error naming that file.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "dicom_detail.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io::detail {

// ---------------------------------------------------------------------------------------------------
// Slice geometry and order.

namespace {

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// Row, column and slice directions as ITK's GDCMImageIO makes them: normal = row × column, then the row
// re-orthogonalised. False when the cosines are degenerate.
bool orthonormalFrame(const std::vector<double>& cosines, Vec3& row, Vec3& col, Vec3& normal) {
  if (cosines.size() != 6) return false;
  row = {cosines[0], cosines[1], cosines[2]};
  col = {cosines[3], cosines[4], cosines[5]};
  normal = cross(row, col);
  const double n = norm(normal);
  if (!(n > 1e-6)) return false;
  normal = scaled(normal, 1.0 / n);
  row = cross(col, normal);
  const double r = norm(row);
  if (!(r > 1e-6)) return false;
  row = scaled(row, 1.0 / r);
  col = cross(normal, row);
  return true;
}

}  // namespace

Ordering orderSlices(const std::vector<const FileHeader*>& files) {
  Ordering o;
  o.order.resize(files.size());
  std::iota(o.order.begin(), o.order.end(), 0);
  Vec3 row, col, normal;
  bool havePositions = orthonormalFrame(parseDecimals((*files[0])[kOrientation], 6), row, col, normal);
  std::vector<double> s(files.size(), 0.0);
  for (std::size_t i = 0; havePositions && i < files.size(); ++i) {
    const auto p = parseDecimals((*files[i])[kPosition], 3);
    if (p.empty()) {
      havePositions = false;
      break;
    }
    s[i] = dot({p[0], p[1], p[2]}, normal);
  }
  if (havePositions) {
    std::stable_sort(o.order.begin(), o.order.end(),
                     [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
    for (std::size_t i : o.order) o.positions.push_back(s[i]);
    o.byPosition = true;
  } else {
    std::stable_sort(o.order.begin(), o.order.end(), [&](std::size_t a, std::size_t b) {
      const int ia = parseInt((*files[a])[kInstanceNumber], 0);
      const int ib = parseInt((*files[b])[kInstanceNumber], 0);
      if (ia != ib) return ia < ib;
      return files[a]->file < files[b]->file;
    });
  }
  return o;
}

namespace {

std::string fileName(const std::string& path) { return fs::path(path).filename().string(); }

std::string mm(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 5e-7 ? 0.0 : v);
  return buf;
}

// ---------------------------------------------------------------------------------------------------
// One series to a volume.

void fillMetadata(const FileHeader& h, VolumeMetadata& m, std::string& modality) {
  m.patientName = h[kPatientName];
  m.patientId = h[kPatientId];
  m.studyUid = h[kStudyUid];
  m.studyDescription = h[kStudyDescription];
  m.studyDate = h[kStudyDate];
  m.seriesUid = h[kSeriesUid];
  m.seriesNumber = h[kSeriesNumber];
  m.seriesDescription = h[kSeriesDescription];
  m.manufacturer = h[kManufacturer];
  modality = h[kModality];
}

// The geometry, order and gap checks of one series; then the pixels.
Result<ImportResult> importSeries(const std::vector<const FileHeader*>& files, const std::string& source,
                                  bool singleFile, const ImportOptions& options, Progress progress) {
  ImportResult result;
  ImportReport& report = result.report;
  report.format = singleFile ? "DICOM" : "DICOM series";
  const FileHeader& first = *files.front();
  const int rows = parseInt(first[kRows], 0);
  const int cols = parseInt(first[kColumns], 0);
  if (rows <= 0 || cols <= 0) {
    return engine::makeError("cannot import " + inQuotes(first.file) + ": its image size (" +
                             first[kColumns] + "×" + first[kRows] + ") is not valid");
  }
  const int frames = std::max(1, parseInt(first[kFrames], 1));
  if (parseInt(first[kSamplesPerPixel], 1) != 1) {
    return engine::makeError("cannot import " + inQuotes(first.file) + ": it is a colour image (" +
                             first[kSamplesPerPixel] +
                             " samples per pixel); only greyscale images can be imported");
  }
  if (!singleFile) {
    for (const FileHeader* f : files) {
      if (parseInt((*f)[kRows], 0) != rows || parseInt((*f)[kColumns], 0) != cols) {
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": " + inQuotes(f->file) + " is " + (*f)[kColumns] + "×" + (*f)[kRows] +
                                 " pixels, " + inQuotes(first.file) + " is " + std::to_string(cols) + "×" +
                                 std::to_string(rows));
      }
      if (parseInt((*f)[kFrames], 1) > 1) {
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": " + inQuotes(f->file) + " holds " + (*f)[kFrames] +
                                 " frames; import multi-frame files one by one");
      }
    }
  }
  // Orientation must be the same for every slice: a localizer or a radial series cannot be stacked.
  const std::vector<double> cos0 = parseDecimals(first[kOrientation], 6);
  if (!singleFile && files.size() > 1) {
    for (const FileHeader* f : files) {
      const std::vector<double> c = parseDecimals((*f)[kOrientation], 6);
      bool same = c.size() == 6 && cos0.size() == 6;
      for (std::size_t i = 0; same && i < 6; ++i) same = std::abs(c[i] - cos0[i]) < 1e-4;
      if (!same && !cos0.empty() && !c.empty()) {
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": its slices have different orientations (ImageOrientationPatient of " +
                                 inQuotes(fileName(f->file)) + " is " + (*f)[kOrientation] + ", of " +
                                 inQuotes(fileName(first.file)) + " " + first[kOrientation] +
                                 "): a localizer or a multi-planar series cannot be stacked into one volume");
      }
    }
  }
  const Ordering ordering = orderSlices(files);
  std::vector<std::string> ordered;
  for (std::size_t i : ordering.order) ordered.push_back(files[i]->file);
  report.files = ordered;
  report.slicePositions = ordering.positions;
  const std::size_t n = files.size();
  double nominal = 0.0;
  if (!singleFile && n > 1) {
    if (!ordering.byPosition) {
      report.warnings.push_back(
          "the slices have no usable ImagePositionPatient/ImageOrientationPatient: they are "
          "stacked in InstanceNumber order with the slice thickness as spacing");
    } else {
      const auto& s = ordering.positions;
      std::vector<double> d(n - 1);
      for (std::size_t i = 0; i + 1 < n; ++i) d[i] = s[i + 1] - s[i];
      for (std::size_t i = 0; i + 1 < n; ++i) {
        if (d[i] < 1e-3) {
          return engine::makeError(
              "cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) + ": " +
              inQuotes(fileName(ordered[i])) + " and " + inQuotes(fileName(ordered[i + 1])) +
              " are at the same position (" + mm(s[i]) +
              " mm along the normal): the series holds several acquisitions (echoes, phases or repeats)");
        }
      }
      std::vector<double> sorted = d;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t m = sorted.size();
      nominal = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
      const double tolerance = std::max(1e-3, 0.01 * nominal);
      for (std::size_t i = 0; i + 1 < n; ++i) {
        if (std::abs(d[i] - nominal) <= tolerance) continue;
        SliceGap gap;
        gap.sliceBefore = static_cast<int>(i);
        gap.positionBefore = s[i];
        gap.positionAfter = s[i + 1];
        gap.distance = d[i];
        gap.nominal = nominal;
        gap.missingSlices = std::max(0, static_cast<int>(std::lround(d[i] / nominal)) - 1);
        report.gaps.push_back(gap);
        const std::string where = " between the slices at " + mm(s[i]) + " mm and " + mm(s[i + 1]) +
                                  " mm along the normal (" + inQuotes(fileName(ordered[i])) + " and " +
                                  inQuotes(fileName(ordered[i + 1])) + ")";
        if (gap.missingSlices > 0) {
          report.warnings.push_back("missing slices: a gap of " + mm(d[i]) + " mm" + where + ", about " +
                                    std::to_string(gap.missingSlices) + " slices of " + mm(nominal) +
                                    " mm; the volume stacks every slice " + mm(nominal) +
                                    " mm apart, so the slices after the gap are " + mm(d[i] - nominal) +
                                    " mm from their true place");
        } else {
          report.warnings.push_back("uneven slice spacing: " + mm(d[i]) + " mm" + where +
                                    " where the others are " + mm(nominal) + " mm apart; the volume uses " +
                                    mm(nominal) + " mm");
        }
      }
      // Slices should lie along the normal; a sideways drift (gantry tilt) is not representable.
      Vec3 row, col, normal;
      if (orthonormalFrame(cos0, row, col, normal)) {
        const auto p0v = parseDecimals((*files[ordering.order[0]])[kPosition], 3);
        const Vec3 p0{p0v[0], p0v[1], p0v[2]};
        double drift = 0.0;
        for (std::size_t i = 1; i < n; ++i) {
          const auto pv = parseDecimals((*files[ordering.order[i]])[kPosition], 3);
          const Vec3 off = minus({pv[0], pv[1], pv[2]}, p0);
          drift = std::max(drift, norm(minus(off, scaled(normal, dot(off, normal)))));
        }
        if (drift > 0.01) {
          report.warnings.push_back(
              "the slices shift sideways by up to " + mm(drift) +
              " mm from one to the next (a tilted gantry?); the volume ignores the shift");
        }
      }
      if (!report.gaps.empty() && options.rejectUnevenSpacing) {
        std::string all;
        for (const std::string& w : report.warnings) all += "\n  " + w;
        return engine::makeError("cannot import series " + first[kSeriesUid] + " from " + inQuotes(source) +
                                 ": slices are missing or unevenly spaced:" + all);
      }
    }
  }
  // Pixels.
  const int depth = singleFile ? frames : static_cast<int>(n);
  Volume& volume = result.volume;
  volume.size = {cols, rows, depth};
  if (auto ok = checkMemory(static_cast<std::size_t>(cols) * rows * depth, source); !ok) {
    return engine::makeError(ok.error());
  }
  auto records = readSlices(ordered, rows, cols, singleFile ? frames : 1, volume, progress, source);
  if (!records) return engine::makeError(records.error());
  const SliceRecord& r0 = records->front();
  // Geometry: row/column/normal from slice 0 (as ITK orthogonalises them), origin = its position.
  Vec3 row, col, normal;
  if (!orthonormalFrame({r0.cosines.begin(), r0.cosines.end()}, row, col, normal)) {
    return engine::makeError("cannot import " + inQuotes(ordered.front()) +
                             ": its ImageOrientationPatient is degenerate");
  }
  for (int r = 0; r < 3; ++r) {  // (+ 0.0 turns −0 into 0)
    volume.direction[3 * r + 0] = row[r] + 0.0;
    volume.direction[3 * r + 1] = col[r] + 0.0;
    volume.direction[3 * r + 2] = normal[r] + 0.0;
  }
  volume.origin = r0.origin;
  volume.spacing = {r0.spacing[0], r0.spacing[1], r0.spacing[2]};
  const double thickness = [&] {
    const auto t = parseDecimals(first[kSliceThickness], 1);
    return t.empty() ? 0.0 : t[0];
  }();
  if (!singleFile && n > 1 && ordering.byPosition) {
    volume.spacing[2] = nominal;
  } else if (depth == 1 || !ordering.byPosition) {
    // One slice (or no positions): the slab the slice stands for.
    if (thickness > 0) volume.spacing[2] = thickness;
  }
  if (!(volume.spacing[0] > 0) || !(volume.spacing[1] > 0) || !(volume.spacing[2] > 0)) {
    return engine::makeError("cannot import " + inQuotes(source) + ": its pixel spacing (" +
                             mm(volume.spacing[0]) + ", " + mm(volume.spacing[1]) + ", " +
                             mm(volume.spacing[2]) + " mm) is not valid");
  }
  // Warnings about values and from GDCM.
  ConversionStats stats;
  std::map<std::string, std::vector<std::string>> gdcmWarnings;
  std::size_t rescaleDiffers = 0;
  for (std::size_t i = 0; i < records->size(); ++i) {
    const SliceRecord& r = (*records)[i];
    stats.add(r.stats);
    for (const std::string& m : gdcmMessages(r.gdcmLog)) gdcmWarnings[m].push_back(ordered[i]);
    if (r.slope != r0.slope || r.intercept != r0.intercept) ++rescaleDiffers;
  }
  if (rescaleDiffers > 0) {
    report.warnings.push_back("the rescale slope/intercept differs between slices (" +
                              std::to_string(rescaleDiffers) + " of " + std::to_string(records->size()) +
                              " differ from the first); each slice was rescaled with its own");
  }
  if (auto ok = describeConversion(stats, volume.voxelCount(), source, report.warnings); !ok) {
    return engine::makeError(ok.error());
  }
  for (const auto& [message, where] : gdcmWarnings) {
    report.warnings.push_back("GDCM: " + message + " (" + inQuotes(fileName(where.front())) +
                              (where.size() > 1 ? " and " + std::to_string(where.size() - 1) + " more" : "") +
                              ")");
  }
  fillMetadata(first, volume.metadata, volume.modality);
  volume.metadata.sourcePath = source;
  volume.metadata.sourceFormat = report.format;
  volume.metadata.warnings = report.warnings;
  return result;
}

}  // namespace

Result<ImportResult> importDicomFolder(const std::string& folder, const ImportOptions& options) {
  Progress progress(options.progress, options.cancel);
  auto scanned = scanFolder(folder, options.recursive, progress.phase(0.0, 0.1));
  if (!scanned) return engine::makeError(scanned.error());
  const FolderScan& fsn = *scanned;
  const auto& series = fsn.scan.series;
  if (series.empty()) {
    std::string text = "no DICOM image series in folder " + inQuotes(folder) + " (" +
                       std::to_string(fsn.scan.filesExamined) + " files examined, " +
                       std::to_string(fsn.scan.filesNotDicom) + " not DICOM" +
                       (options.recursive ? "" : "; subfolders were not searched") + ")";
    for (const std::string& w : fsn.scan.warnings) text += "\n  " + w;
    return engine::makeError(text);
  }
  const DicomSeriesInfo* chosen = nullptr;
  if (!options.seriesUid.empty()) {
    for (const auto& s : series) {
      if (s.seriesUid == options.seriesUid) chosen = &s;
    }
    if (!chosen) {
      std::string text =
          "series " + options.seriesUid + " is not in folder " + inQuotes(folder) + "; it holds:";
      for (const auto& s : series) text += "\n  " + describeSeries(s);
      return engine::makeError(text);
    }
  } else if (series.size() > 1) {
    std::string text = "folder " + inQuotes(folder) + " holds " + std::to_string(series.size()) +
                       " DICOM series; choose one by its UID (--series UID):";
    for (const auto& s : series) text += "\n  " + describeSeries(s);
    return engine::makeError(text);
  } else {
    chosen = &series.front();
  }
  auto result =
      importSeries(fsn.bySeries.at(chosen->seriesUid), folder, false, options, progress.phase(0.1, 1.0));
  if (!result) return result;
  ImportResult out = std::move(result).value();
  out.report.seriesFound = series;
  for (const std::string& w : fsn.scan.warnings) {
    out.report.warnings.push_back(w);
    out.volume.metadata.warnings.push_back(w);
  }
  if (!progress.report(1.0)) return cancelledError(folder);
  return out;
}

Result<ImportResult> importDicomFile(const std::string& file, const ImportOptions& options) {
  Progress progress(options.progress, options.cancel);
  auto headers = scanHeaders({file}, progress.phase(0.0, 0.05), file);
  if (!headers) return engine::makeError(headers.error());
  const FileHeader& h = headers->front();
  if (h.state == FileHeader::State::Crashed) {
    return engine::makeError("cannot import " + inQuotes(file) + ": " + h.problem);
  }
  if (h.state == FileHeader::State::NotParsed) {
    return engine::makeError("cannot import " + inQuotes(file) + ": it is not a DICOM file (" + h.problem +
                             ")");
  }
  if (!h.isImage()) {
    return engine::makeError("cannot import " + inQuotes(file) + ": it is a DICOM file without an image (" +
                             sopClassName(h[kSopClass].empty() ? h.mediaStorage : h[kSopClass]) +
                             (h[kModality].empty() ? "" : ", modality " + h[kModality]) + ")");
  }
  auto result = importSeries({&h}, file, true, options, progress.phase(0.05, 1.0));
  if (!result) return result;
  if (!progress.report(1.0)) return cancelledError(file);
  return result;
}

}  // namespace needlesteer::io::detail
