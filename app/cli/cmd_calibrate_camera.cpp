// needlesteer-cli calibrate-camera: a camera's intrinsics from photographs of a chessboard, saved as
// OpenCV YAML (io/camera_intrinsics.hpp) for the AR view.
#include <glob.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/io/camera/camera_calibration.hpp"

namespace needlesteer::cli {

namespace {

// "9x6" → (9, 6).
bool parseBoard(const std::string& text, int& columns, int& rows) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    columns = std::stoi(text.substr(0, x), &a);
    rows = std::stoi(text.substr(x + 1), &b);
    return a == x && b == text.size() - x - 1 && columns >= 2 && rows >= 2;
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<std::string> expand(const std::vector<std::string>& patterns) {
  std::vector<std::string> out;
  for (const auto& p : patterns) {
    glob_t g{};
    if (glob(p.c_str(), 0, nullptr, &g) == 0) {
      for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
    }
    globfree(&g);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

Command calibrateCameraCommand() {
  Command c;
  c.name = "calibrate-camera";
  c.summary = "calibrate a camera from chessboard photographs and save its intrinsics as OpenCV YAML";
  c.options = {{"images", true, true, "the photographs (a glob pattern; quote it)", "GLOB"},
               {"board", true, false, "inner corners of the board, columns x rows (e.g. 9x6)", "COLSxROWS"},
               {"square", true, false, "side of one square [mm]", "MM"},
               {"out", true, false, "where to save the calibration (OpenCV YAML)", "FILE.yml"},
               {"fix-aspect-ratio", false, false, "fit one focal length (fx = fy)"},
               {"zero-tangent", false, false, "fit no tangential distortion (p1 = p2 = 0)"},
               {"json", false, false, "print one JSON object"}};
  c.run = [](const ParsedArgs& args) {
    const std::string name = "calibrate-camera";
    const auto patterns = args.values("images");
    if (patterns.empty()) return usageError(name, "--images is required");
    if (!args.value("board")) return usageError(name, "--board is required");
    if (!args.value("square")) return usageError(name, "--square is required");
    if (!args.value("out")) return usageError(name, "--out is required");
    io::ChessboardOptions options;
    if (!parseBoard(*args.value("board"), options.columns, options.rows)) {
      return usageError(name, "--board must be COLSxROWS inner corners, each ≥ 2 (e.g. 9x6), got '" +
                                  *args.value("board") + "'");
    }
    double squareMm = 0;
    try {
      std::size_t used = 0;
      squareMm = std::stod(*args.value("square"), &used);
      if (used != args.value("square")->size()) squareMm = 0;
    } catch (const std::exception&) {
      squareMm = 0;
    }
    if (!(std::isfinite(squareMm) && squareMm > 0)) {
      return usageError(name, "--square must be a length > 0 in mm, got '" + *args.value("square") + "'");
    }
    options.squareSize = squareMm * 1e-3;
    options.fixAspectRatio = args.has("fix-aspect-ratio");
    options.zeroTangent = args.has("zero-tangent");
    const auto images = expand(patterns);
    if (images.empty()) {
      std::string list;
      for (const auto& p : patterns) list += (list.empty() ? "'" : ", '") + p + "'";
      return commandFailure(name, "no image matches " + list);
    }
    auto result = io::calibrateFromChessboards(images, options);
    if (!result) return commandFailure(name, result.error());
    const std::string out = *args.value("out");
    std::error_code ec;
    const auto folder = std::filesystem::path(out).parent_path();
    if (!folder.empty()) std::filesystem::create_directories(folder, ec);
    if (auto s = io::saveIntrinsics(result->camera, out); !s) return commandFailure(name, s.error());
    const io::CameraIntrinsics& cam = result->camera;
    if (args.has("json")) {
      nlohmann::json j;
      j["out"] = out;
      j["image_size"] = {cam.width, cam.height};
      j["fx"] = cam.fx;
      j["fy"] = cam.fy;
      j["cx"] = cam.cx;
      j["cy"] = cam.cy;
      j["distortion"] = cam.distortion;
      j["rms_px"] = cam.rms.value_or(0.0);
      j["images_used"] = result->used;
      j["images_rejected"] = result->rejected;
      j["view_rms_px"] = result->viewErrors;
      std::cout << jsonText(j, 2) << '\n';
      return kExitOk;
    }
    std::cout << std::setprecision(6) << "calibrated from " << result->used.size() << " of " << images.size()
              << " images (" << cam.width << " × " << cam.height << " px)\n  fx " << cam.fx << "  fy "
              << cam.fy << "  cx " << cam.cx << "  cy " << cam.cy << " px\n  distortion";
    for (double d : cam.distortion) std::cout << ' ' << d;
    std::cout << "\n  RMS reprojection error " << cam.rms.value_or(0.0) << " px\n";
    for (const auto& r : result->rejected) std::cout << "  skipped " << r << '\n';
    std::cout << "  saved " << out << '\n';
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
