#include "metadata_fields.hpp"

#include "attention4d/core/error.hpp"

namespace a4d::metadata {

std::vector<double> numbers(const nlohmann::json& j, std::size_t count, const std::string& where) {
    if (!j.is_array() || j.size() != count) throw Error(where + " must be an array of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const auto& x : j) {
        if (!x.is_number()) throw Error(where + " must hold numbers");
        v.push_back(x.get<double>());
    }
    return v;
}

const nlohmann::json& required(const nlohmann::json& j, const char* key, const std::string& where) {
    if (!j.is_object() || !j.contains(key)) throw Error(where + ": \"" + key + "\" is missing");
    return j[key];
}

std::string existing_file(const std::filesystem::path& path) { return std::filesystem::is_regular_file(path) ? path.string() : std::string(); }

}  // namespace a4d::metadata
