#include "json_fields.hpp"

#include <cmath>
#include <fstream>

#include "attention4d/core/error.hpp"

namespace a4d::json_fields {

namespace {

std::vector<double> finite_numbers(const nlohmann::json& j, std::size_t count, const std::string& where, const char* form) {
    if (!j.is_array() || j.size() != count) throw Error(where + " must be " + form);
    std::vector<double> v;
    for (const auto& value : j) {
        if (!value.is_number() || !std::isfinite(value.get<double>())) throw Error(where + " must hold " + std::to_string(count) + " finite numbers");
        v.push_back(value.get<double>());
    }
    return v;
}

Eigen::Quaterniond unit(double x, double y, double z, double w, const std::string& where) {
    const Eigen::Quaterniond q(w, x, y, z);
    if (std::abs(q.norm() - 1.0) > 1e-3) throw Error(where + ": its quaternion has norm " + std::to_string(q.norm()) + ", not 1");
    return q.normalized();
}

}  // namespace

Eigen::Quaterniond quaternion(const nlohmann::json& j, const std::string& where) {
    const auto v = finite_numbers(j, 4, where, "[qx, qy, qz, qw]");
    return unit(v[0], v[1], v[2], v[3], where);
}

Eigen::Isometry3d pose(const nlohmann::json& j, const std::string& where) {
    const auto v = finite_numbers(j, 7, where, "[tx, ty, tz, qx, qy, qz, qw]");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = unit(v[3], v[4], v[5], v[6], where).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return pose;
}

void for_each_line(const std::string& path, const std::string& what,
                   const std::function<void(const nlohmann::json& object, const std::string& where)>& line) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open the " + what);
    std::string text;
    for (std::size_t number = 1; std::getline(in, text); ++number) {
        if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string where = path + ":" + std::to_string(number);
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(text);
        } catch (const nlohmann::json::exception& e) {
            // parse_error, and out_of_range for a number too large for a double (found by
            // tests/fuzz/fuzz_pose_streams).
            throw Error(where + ": not a JSON object (" + e.what() + ")");
        }
        if (!j.is_object()) throw Error(where + ": each line must be a JSON object");
        try {
            line(j, where);
        } catch (const nlohmann::json::exception& e) {
            throw Error(where + ": " + e.what());  // a key of the wrong type the line's reader did not check
        }
    }
}

}  // namespace a4d::json_fields
