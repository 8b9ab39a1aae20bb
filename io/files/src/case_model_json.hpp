#pragma once
// The case's "model" object in case.json (docs/case-format.md): supports and needle. Absent in cases saved
// before it existed: they read as the defaults, the paper's clamping and needle.
#include <nlohmann/json.hpp>
#include <string>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/files/case_file.hpp"

namespace needlesteer::io {

nlohmann::json caseModelJson(const CaseModel& model);
// `where` is the JSON path of the object, for messages ("/model/supports/kind: ...").
engine::Result<CaseModel> parseCaseModelJson(const nlohmann::json& j, const std::string& where);

}  // namespace needlesteer::io
