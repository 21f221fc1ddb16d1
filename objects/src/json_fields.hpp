// Reading the JSON the objects module takes (objects files, pose and joint streams): poses,
// rotations and JSON-lines files, each refused with `where` (file, line or entry) and the reason.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace a4d::json_fields {

// [qx, qy, qz, qw] of norm 1 (within 1e-3; renormalized).
Eigen::Quaterniond quaternion(const nlohmann::json& j, const std::string& where);

// [tx, ty, tz, qx, qy, qz, qw] (TUM order) → pose.
Eigen::Isometry3d pose(const nlohmann::json& j, const std::string& where);

// Calls `line` with each non-empty line of a JSON-lines file parsed as an object, and
// "path:line" for its messages. `what` names the file's kind for "cannot open".
void for_each_line(const std::string& path, const std::string& what,
                   const std::function<void(const nlohmann::json& object, const std::string& where)>& line);

}  // namespace a4d::json_fields
