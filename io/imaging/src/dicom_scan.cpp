// DICOM folder scan: which files look like DICOM, their headers grouped into series (one per
// SeriesInstanceUID) and sorted, and the public scan of a folder.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "dicom_detail.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io::detail {

bool looksLikeDicom(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char head[132] = {};
  in.read(head, sizeof head);
  const std::streamsize got = in.gcount();
  if (got == 132 && std::memcmp(head + 128, "DICM", 4) == 0) return true;
  if (got < 8) return false;
  // No preamble (old ACR-NEMA style): the first element is in group 0x0002 or 0x0008, either byte order.
  const auto le = static_cast<unsigned>(static_cast<unsigned char>(head[0])) |
                  (static_cast<unsigned>(static_cast<unsigned char>(head[1])) << 8);
  const auto be = (static_cast<unsigned>(static_cast<unsigned char>(head[0])) << 8) |
                  static_cast<unsigned>(static_cast<unsigned char>(head[1]));
  return le == 0x0002 || le == 0x0008 || be == 0x0002 || be == 0x0008;
}

namespace {

DicomSeriesInfo seriesInfo(const std::vector<const FileHeader*>& files) {
  DicomSeriesInfo info;
  const Ordering o = orderSlices(files);
  const FileHeader& first = *files[o.order.front()];
  info.seriesUid = first[kSeriesUid];
  info.studyUid = first[kStudyUid];
  info.patientName = first[kPatientName];
  info.patientId = first[kPatientId];
  info.studyDescription = first[kStudyDescription];
  info.studyDate = first[kStudyDate];
  info.seriesDescription = first[kSeriesDescription];
  info.seriesNumber = first[kSeriesNumber];
  info.modality = first[kModality];
  info.rows = parseInt(first[kRows], 0);
  info.columns = parseInt(first[kColumns], 0);
  info.sliceCount = static_cast<int>(files.size());
  for (std::size_t i : o.order) info.files.push_back(files[i]->file);
  return info;
}

}  // namespace

std::string describeSeries(const DicomSeriesInfo& s) {
  std::string text = s.seriesUid + " (" + (s.modality.empty() ? "?" : s.modality) + ", " +
                     std::to_string(s.sliceCount) + (s.sliceCount == 1 ? " image" : " images");
  if (!s.seriesDescription.empty()) text += ", '" + s.seriesDescription + "'";
  return text + ")";
}

Result<FolderScan> scanFolder(const std::string& folder, bool recursive, Progress progress) {
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (ec || !fs::exists(status))
    return engine::makeError("cannot open folder " + inQuotes(folder) + ": no such folder");
  if (!fs::is_directory(status)) return engine::makeError(inQuotes(folder) + " is not a folder");
  std::vector<std::string> candidates;
  FolderScan result;
  const auto consider = [&](const fs::directory_entry& entry) {
    std::error_code e;
    if (!entry.is_regular_file(e)) return;
    ++result.scan.filesExamined;
    if (looksLikeDicom(entry.path().string())) {
      candidates.push_back(entry.path().string());
    } else {
      ++result.scan.filesNotDicom;
    }
  };
  const auto options = fs::directory_options::skip_permission_denied;
  if (recursive) {
    for (fs::recursive_directory_iterator it(folder, options, ec), end; !ec && it != end; it.increment(ec))
      consider(*it);
  } else {
    for (fs::directory_iterator it(folder, options, ec), end; !ec && it != end; it.increment(ec))
      consider(*it);
  }
  if (ec) return engine::makeError("cannot list folder " + inQuotes(folder) + ": " + ec.message());
  std::sort(candidates.begin(), candidates.end());
  auto headers = scanHeaders(candidates, progress, folder);
  if (!headers) return engine::makeError(headers.error());
  result.headers = std::move(headers).value();
  const std::string mediaStorageDirectory = "1.2.840.10008.1.3.10";  // DICOMDIR: an index, not an image
  for (const FileHeader& h : result.headers) {
    if (h.state == FileHeader::State::Crashed) {
      result.scan.warnings.push_back(inQuotes(h.file) + " skipped: " + h.problem);
    } else if (h.state == FileHeader::State::NotParsed) {
      ++result.scan.filesNotDicom;
    } else if (!h.isImage()) {
      const std::string sop = h[kSopClass].empty() ? h.mediaStorage : h[kSopClass];
      if (sop != mediaStorageDirectory) {
        result.scan.warnings.push_back(inQuotes(h.file) + " skipped: a DICOM file without an image (" +
                                       sopClassName(sop) + ")");
      }
    } else if (h[kSeriesUid].empty()) {
      result.scan.warnings.push_back(inQuotes(h.file) + " skipped: it has no SeriesInstanceUID");
    } else {
      result.bySeries[h[kSeriesUid]].push_back(&h);
    }
  }
  for (const auto& [uid, files] : result.bySeries) result.scan.series.push_back(seriesInfo(files));
  std::stable_sort(result.scan.series.begin(), result.scan.series.end(),
                   [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) {
                     if (a.studyUid != b.studyUid) return a.studyUid < b.studyUid;
                     const int na = parseInt(a.seriesNumber, 0);
                     const int nb = parseInt(b.seriesNumber, 0);
                     if (na != nb) return na < nb;
                     return a.seriesUid < b.seriesUid;
                   });
  return result;
}

}  // namespace needlesteer::io::detail

namespace needlesteer::io {

Result<DicomFolderScan> scanDicomFolder(const std::string& folder, const ScanOptions& options) {
  detail::Progress progress(options.progress, options.cancel);
  auto scanned = detail::scanFolder(folder, options.recursive, progress);
  if (!scanned) return engine::makeError(scanned.error());
  return std::move(scanned.value().scan);
}

Result<std::vector<DicomSeriesInfo>> findDicomSeries(const std::string& folder, bool recursive) {
  ScanOptions options;
  options.recursive = recursive;
  auto scan = scanDicomFolder(folder, options);
  if (!scan) return engine::makeError(scan.error());
  if (scan->series.empty()) {
    std::string text = "no DICOM image series in folder '" + folder + "' (" +
                       std::to_string(scan->filesExamined) + " files examined, " +
                       std::to_string(scan->filesNotDicom) + " not DICOM)";
    for (const std::string& w : scan->warnings) text += "\n  " + w;
    return engine::makeError(text);
  }
  return std::move(scan.value().series);
}

}  // namespace needlesteer::io
