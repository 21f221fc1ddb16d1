// A whole JSON file read at once (objects files, AOI files, configs, recording metadata), with
// the errors every reader of one wants: the file and what it was meant to be when it cannot be
// opened, the parser's message when it is not JSON.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace a4d {

// Throws a4d::Error "<path>: cannot open the <what>" or "<path>: not valid JSON (…)".
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace a4d
