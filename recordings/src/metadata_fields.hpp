// Reading a recording's metadata files: fields checked as they are taken, errors naming the file
// and the field. Shared by the readers of each device's layout.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace a4d::metadata {

// An array of exactly `count` numbers; throws a4d::Error naming `where` otherwise.
std::vector<double> numbers(const nlohmann::json& j, std::size_t count, const std::string& where);
// j[key]; throws a4d::Error naming `where` when j is no object or has no such key.
const nlohmann::json& required(const nlohmann::json& j, const char* key, const std::string& where);
// The path when it is a regular file, else "".
std::string existing_file(const std::filesystem::path& path);

}  // namespace a4d::metadata
