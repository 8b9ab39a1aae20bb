// DICOM headers: the tags the import reads, their values parsed, and the headers of many files read with
// GDCM in child processes (child_process.hpp), so that a file GDCM aborts on is reported and skipped.
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>
#include <gdcmUIDs.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "dicom_detail.hpp"

namespace needlesteer::io::detail {

namespace {

// The tags of the TagId fields, in their order.
const std::array<gdcm::Tag, kTagCount> kTags = {
    gdcm::Tag(0x0020, 0x000e), gdcm::Tag(0x0020, 0x000d), gdcm::Tag(0x0010, 0x0010),
    gdcm::Tag(0x0010, 0x0020), gdcm::Tag(0x0008, 0x1030), gdcm::Tag(0x0008, 0x0020),
    gdcm::Tag(0x0008, 0x103e), gdcm::Tag(0x0020, 0x0011), gdcm::Tag(0x0008, 0x0060),
    gdcm::Tag(0x0008, 0x0070), gdcm::Tag(0x0008, 0x0016), gdcm::Tag(0x0020, 0x0032),
    gdcm::Tag(0x0020, 0x0037), gdcm::Tag(0x0020, 0x0013), gdcm::Tag(0x0028, 0x0010),
    gdcm::Tag(0x0028, 0x0011), gdcm::Tag(0x0028, 0x0008), gdcm::Tag(0x0028, 0x0030),
    gdcm::Tag(0x0018, 0x0050), gdcm::Tag(0x0028, 0x0002)};

std::string trim(std::string s) {
  const auto isPad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && isPad(s.back())) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && isPad(s[b])) ++b;
  return s.substr(b);
}

}  // namespace

std::vector<double> parseDecimals(const std::string& text, std::size_t expected) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, '\\')) {
    item = trim(item);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) return {};
    values.push_back(v);
  }
  if (values.size() != expected) return {};
  return values;
}

int parseInt(const std::string& text, int fallback) {
  const std::string t = trim(text);
  if (t.empty()) return fallback;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size()) return fallback;
  return static_cast<int>(v);
}

std::string sopClassName(const std::string& uid) {
  if (uid.empty()) return "unknown SOP class";
  gdcm::UIDs u;
  if (u.SetFromUID(uid.c_str()) && u.GetName()) return std::string(u.GetName());
  return uid;
}

std::vector<std::string> gdcmMessages(const std::string& log) {
  std::vector<std::string> messages;
  std::stringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line.rfind("Warning: In ", 0) == 0 || line.rfind("Error: In ", 0) == 0 ||
        line.rfind("Debug: In ", 0) == 0) {
      continue;
    }
    messages.push_back(line);
  }
  return messages;
}

void silenceGdcmInto(std::ostringstream& log) {
  gdcm::Trace::SetStream(log);
  gdcm::Trace::SetWarningStream(log);
  gdcm::Trace::SetErrorStream(log);
  gdcm::Trace::SetDebugStream(log);
  gdcm::Trace::DebugOff();
}

// ---------------------------------------------------------------------------------------------------
// Header scan: in the child, read the selected tags of files[start...] and send one record per file.

namespace {

void scanInChild(ChildChannel& channel, const std::vector<std::string>& files, std::size_t start) {
  std::ostringstream log;
  silenceGdcmInto(log);
  const std::set<gdcm::Tag> wanted(kTags.begin(), kTags.end());
  for (std::size_t i = start; i < files.size(); ++i) {
    gdcm::Reader reader;
    reader.SetFileName(files[i].c_str());
    const bool ok = reader.ReadSelectedTags(wanted);
    channel.u32(static_cast<std::uint32_t>(i));
    channel.u32(ok ? 1 : 0);
    if (ok) {
      gdcm::StringFilter filter;
      filter.SetFile(reader.GetFile());
      const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
      for (const gdcm::Tag& tag : kTags) {
        channel.str(ds.FindDataElement(tag) && !ds.GetDataElement(tag).IsEmpty() ? trim(filter.ToString(tag))
                                                                                 : std::string());
      }
      channel.str(trim(reader.GetFile().GetHeader().GetMediaStorageAsString()));
    }
    channel.str(log.str());
    log.str("");
    channel.flush();
  }
}

}  // namespace

Result<std::vector<FileHeader>> scanHeaders(const std::vector<std::string>& files, Progress progress,
                                            const std::string& what) {
  std::vector<FileHeader> headers(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) headers[i].file = files[i];
  std::size_t next = 0;
  while (next < files.size()) {
    std::size_t received = next;
    const ChildExit exit = runInChildProcess(
        [&](ChildChannel& channel) { scanInChild(channel, files, next); },
        [&](ParentChannel& channel) {
          channel.setStillWanted([&] { return !progress.cancelledFlag(); });
          for (;;) {
            std::uint32_t index = 0;
            std::uint32_t ok = 0;
            if (!channel.u32(index) || !channel.u32(ok) || index >= files.size()) return true;
            FileHeader h;
            h.file = files[index];
            h.state = ok ? FileHeader::State::Parsed : FileHeader::State::NotParsed;
            if (ok) {
              for (auto& value : h.tags) {
                if (!channel.str(value)) return true;
              }
              if (!channel.str(h.mediaStorage)) return true;
            }
            if (!channel.str(h.gdcmLog)) return true;
            if (!ok) {
              const auto messages = gdcmMessages(h.gdcmLog);
              h.problem =
                  messages.empty() ? "GDCM cannot parse it" : "GDCM cannot parse it: " + messages.back();
            }
            headers[index] = std::move(h);
            received = index + 1;
            if (!progress.report(static_cast<double>(received) / static_cast<double>(files.size())))
              return false;
          }
        });
    if (exit.stoppedByParent || progress.cancelledFlag()) return cancelledError(what);
    if (!exit.started)
      return engine::makeError("cannot read the DICOM headers of " + inQuotes(what) + ": " + exit.error);
    if (received < files.size()) {
      headers[received].state = FileHeader::State::Crashed;
      headers[received].problem = describeChildFailure(exit) + " while parsing it (a malformed DICOM file)";
      next = received + 1;
    } else {
      next = files.size();
    }
  }
  return headers;
}

}  // namespace needlesteer::io::detail
