#include "json_line_fields.hpp"

#include "attention4d/core/error.hpp"

namespace a4d::json_lines {

void fail(const GzipLines& lines, const std::string& problem) { throw Error(lines.path() + ":" + std::to_string(lines.line_number()) + ": " + problem); }

std::string line_type(const nlohmann::json& entry, const GzipLines& lines) {
    if (!entry.contains("type")) return {};
    if (!entry["type"].is_string()) fail(lines, "\"type\" is not a string");
    return entry["type"].get<std::string>();
}

Eigen::Vector3d vector3(const nlohmann::json& value, const GzipLines& lines, const char* name) {
    if (!value.is_array() || value.size() != 3) fail(lines, std::string("\"") + name + "\" is not an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
        if (!value[static_cast<std::size_t>(i)].is_number()) fail(lines, std::string("\"") + name + "\" holds a non-number");
        v[i] = value[static_cast<std::size_t>(i)].get<double>();
    }
    if (!v.allFinite()) fail(lines, std::string("\"") + name + "\" is not finite");
    return v;
}

}  // namespace a4d::json_lines
