#include "attention4d/core/json_file.hpp"

#include <filesystem>
#include <fstream>

#include "attention4d/core/error.hpp"

namespace a4d {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open the " + what);
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        // parse_error, and out_of_range for a number too large for a double ("1e99999": found
        // by tests/fuzz/fuzz_objects_file).
        throw Error(path + ": not valid JSON (" + e.what() + ")");
    }
}

void write_json_file(const std::string& path, const nlohmann::json& value) {
    const std::string temporary = path + ".partial";
    {
        std::ofstream file(temporary);
        file << value.dump(2) << '\n';
        file.flush();
        if (!file) {
            std::filesystem::remove(temporary);
            throw Error(path + ": could not write (disk full?)");
        }
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) throw Error(path + ": could not write (" + error.message() + ")");
}

}  // namespace a4d
