// Fields of a JSON-lines stream read with the file and line in every error: shared by the Tobii
// readers (gazedata.gz, imudata.gz, livedata.json.gz).
#pragma once

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "attention4d/recordings/gzip_lines.hpp"

namespace a4d::json_lines {

// Throws a4d::Error "file:line: problem" for the line `lines` is on.
[[noreturn]] void fail(const GzipLines& lines, const std::string& problem);
// The line's "type": empty when it has none; fail() when it is there but not a string.
std::string line_type(const nlohmann::json& entry, const GzipLines& lines);
// An array of 3 finite numbers, the field `name`; else fail().
Eigen::Vector3d vector3(const nlohmann::json& value, const GzipLines& lines, const char* name);

}  // namespace a4d::json_lines
