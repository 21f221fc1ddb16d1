#include "attention4d/recordings/camera_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "metadata_fields.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// A camera matrix and distortion (the JSON form, or one entry of an .intrinsics file).
CalibratedCamera camera_from(const nlohmann::json& j, const std::string& where, std::uint32_t width, std::uint32_t height) {
    if (!j.is_object()) throw Error(where + ": a camera calibration is an object with \"camera_matrix\" and \"dist_coefs\"");
    if (j.contains("cam_type") && j["cam_type"] != "radial") {
        throw Error(where + ": \"cam_type\" is " + j["cam_type"].dump() + ": only \"radial\" (OpenCV's model) is read, not Pupil's fisheye");
    }
    const nlohmann::json& matrix = metadata::required(j, "camera_matrix", where);
    if (!matrix.is_array() || matrix.size() != 3) throw Error(where + ": \"camera_matrix\" must be a 3x3 nested list");
    std::vector<double> k;
    for (std::size_t row = 0; row < 3; ++row) {
        const auto values = metadata::numbers(matrix[row], 3, where + ": camera_matrix row " + std::to_string(row));
        k.insert(k.end(), values.begin(), values.end());
    }
    if (!(k[0] > 0 && k[4] > 0)) throw Error(where + ": the focal lengths (camera_matrix[0][0], [1][1]) must be positive");
    const char* key = j.contains("dist_coefs") ? "dist_coefs" : j.contains("distortion_coefficients") ? "distortion_coefficients" : nullptr;
    if (!key) throw Error(where + ": neither \"dist_coefs\" nor \"distortion_coefficients\"");
    // Flat or nested one level (OpenCV writes a 1×N matrix).
    nlohmann::json coefficients = j[key];
    if (coefficients.is_array() && coefficients.size() == 1 && coefficients[0].is_array()) coefficients = coefficients[0];
    if (!coefficients.is_array() || (coefficients.size() != 0 && coefficients.size() != 4 && coefficients.size() != 5 && coefficients.size() != 8)) {
        throw Error(where + ": \"" + key + "\" must hold 4, 5 or 8 coefficients (OpenCV's k1 k2 p1 p2 [k3 [k4 k5 k6]]) or none");
    }
    if (j.contains("resolution")) {
        const auto size = metadata::numbers(j["resolution"], 2, where + ": resolution");
        if (!(size[0] >= 1 && size[1] >= 1 && size[0] <= 65536 && size[1] <= 65536)) throw Error(where + ": \"resolution\" must be two positive sizes");
        width = static_cast<std::uint32_t>(size[0]);
        height = static_cast<std::uint32_t>(size[1]);
    }
    CalibratedCamera camera;
    camera.intrinsics = {k[0], k[4], k[2], k[5], k[1], width, height};
    camera.distortion = metadata::numbers(coefficients, coefficients.size(), where + ": " + key);
    return camera;
}

// Pupil Capture's .intrinsics: msgpack of {"version": …, "(W, H)": calibration, …}.
CalibratedCamera camera_from_intrinsics(const std::string& path, std::uint32_t width, std::uint32_t height) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the camera calibration");
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const nlohmann::json j = nlohmann::json::from_msgpack(bytes, /*strict=*/true, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) throw Error(path + ": not a Pupil .intrinsics file (a msgpack map of resolutions was expected)");
    std::vector<std::string> resolutions;
    for (const auto& [key, value] : j.items())
        if (key != "version") resolutions.push_back(key);
    if (resolutions.empty()) throw Error(path + ": no calibration in it (only \"version\")");
    const std::string wanted = "(" + std::to_string(width) + ", " + std::to_string(height) + ")";
    std::string chosen = resolutions.size() == 1 ? resolutions.front() : std::string();
    for (const std::string& r : resolutions)
        if (r == wanted) chosen = r;
    if (chosen.empty()) {
        std::string known;
        for (const std::string& r : resolutions) known += (known.empty() ? "" : ", ") + r;
        throw Error(path + ": no calibration for " + wanted + " (it has " + known + ")");
    }
    return camera_from(j[chosen], path + ": " + chosen, width, height);
}

}  // namespace

CalibratedCamera read_camera_file(const std::string& path, std::uint32_t width, std::uint32_t height) {
    if (!fs::is_regular_file(path)) throw Error(path + ": no such camera calibration file");
    if (fs::path(path).extension() == ".intrinsics") return camera_from_intrinsics(path, width, height);
    return camera_from(read_json_file(path, "camera calibration"), path, width, height);
}

void write_camera_json(const CalibratedCamera& camera, const std::string& path) {
    const PinholeIntrinsics& k = camera.intrinsics;
    const nlohmann::json j = {{"camera_matrix", {{k.fx, k.skew, k.cx}, {0.0, k.fy, k.cy}, {0.0, 0.0, 1.0}}},
                              {"dist_coefs", nlohmann::json::array({camera.distortion})},
                              {"resolution", {k.width, k.height}}};
    std::ofstream out(path);
    out << j.dump(2) << "\n";
    if (!out) throw Error(path + ": cannot write the camera calibration");
}

}  // namespace a4d
