// A whole JSON file read at once (objects files, AOI files, configs, recording metadata), with
// the errors every reader of one wants: the file and what it was meant to be when it cannot be
// opened, the parser's message when it is not JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace a4d {

// Throws a4d::Error "<path>: cannot open the <what>" or "<path>: not valid JSON (…)".
nlohmann::json read_json_file(const std::string& path, const std::string& what);

// Writes `value` (indented by 2, a newline at the end) whole or not at all: to a temporary file
// beside `path`, renamed over it. Throws a4d::Error "<path>: could not write (…)".
void write_json_file(const std::string& path, const nlohmann::json& value);

}  // namespace a4d
