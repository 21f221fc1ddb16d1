#include "attention4d/core/camera.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "attention4d/core/error.hpp"

namespace a4d {

Eigen::Matrix4d clip_from_camera(const PinholeIntrinsics& k, double near) {
    const double w = k.width;
    const double h = k.height;
    // OpenCV puts pixel centres at integers; Vulkan at +0.5. Shift the principal point so that
    // framebuffer x = u + 0.5 and the two conventions name the same pixel.
    const double cx = k.cx + 0.5;
    const double cy = k.cy + 0.5;
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    m(0, 0) = 2.0 * k.fx / w;
    m(0, 1) = 2.0 * k.skew / w;
    m(0, 2) = 2.0 * cx / w - 1.0;
    m(1, 1) = 2.0 * k.fy / h;
    m(1, 2) = 2.0 * cy / h - 1.0;
    m(2, 3) = near;  // z_clip = near, w_clip = z  →  depth = near / z
    m(3, 2) = 1.0;
    return m;
}

PinholeIntrinsics crop(const PinholeIntrinsics& k, std::int32_t x, std::int32_t y, std::uint32_t width, std::uint32_t height) {
    PinholeIntrinsics out = k;
    out.cx = k.cx - x;
    out.cy = k.cy - y;
    out.width = width;
    out.height = height;
    return out;
}

double depth_to_z(float stored_depth, double near) {
    if (stored_depth <= 0.0f) return INFINITY;
    return near / static_cast<double>(stored_depth);
}

Eigen::Vector3d pixel_direction(const PinholeIntrinsics& k, double u, double v) {
    const double y = (v - k.cy) / k.fy;
    const double x = (u - k.cx - k.skew * y) / k.fx;
    return {x, y, 1.0};
}

Eigen::Vector2d project(const PinholeIntrinsics& k, const Eigen::Vector3d& p) {
    const double x = p.x() / p.z();
    const double y = p.y() / p.z();
    return {k.fx * x + k.skew * y + k.cx, k.fy * y + k.cy};
}

namespace {
std::vector<double> parse_numbers(const std::string& text, std::size_t expected, const char* what) {
    std::istringstream in(text);
    std::vector<double> values;
    double value = 0;
    while (in >> value) values.push_back(value);
    if (!in.eof() || values.size() != expected) {
        throw Error(std::string(what) + " must be " + std::to_string(expected) + " numbers separated by spaces, got '" +
                    text + "'");
    }
    for (double v : values) {
        if (!std::isfinite(v)) throw Error(std::string(what) + " has a non-finite number: '" + text + "'");
    }
    return values;
}
}  // namespace

Pose parse_pose(const std::string& text) {
    const auto v = parse_numbers(text, 7, "a pose \"tx ty tz qx qy qz qw\"");
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-9) throw Error("the pose's quaternion is zero: '" + text + "'");
    Pose pose = Pose::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return pose;
}

PinholeIntrinsics parse_intrinsics(const std::string& text, std::uint32_t width, std::uint32_t height) {
    const auto v = parse_numbers(text, 4, "intrinsics \"fx fy cx cy\"");
    if (v[0] <= 0 || v[1] <= 0) throw Error("focal lengths must be positive: '" + text + "'");
    PinholeIntrinsics k;
    k.fx = v[0];
    k.fy = v[1];
    k.cx = v[2];
    k.cy = v[3];
    k.width = width;
    k.height = height;
    return k;
}

void parse_size(const std::string& text, std::uint32_t& width, std::uint32_t& height) {
    const auto x = text.find_first_of("xX");
    try {
        if (x == std::string::npos) throw Error("");
        std::size_t used_w = 0, used_h = 0;
        const unsigned long w = std::stoul(text.substr(0, x), &used_w);
        const unsigned long h = std::stoul(text.substr(x + 1), &used_h);
        if (used_w != x || used_h != text.size() - x - 1 || w == 0 || h == 0 || w > 16384 || h > 16384) throw Error("");
        width = static_cast<std::uint32_t>(w);
        height = static_cast<std::uint32_t>(h);
    } catch (const std::exception&) {
        throw Error("a size must look like 640x480 (1 to 16384 each), got '" + text + "'");
    }
}

Pose orthonormalized(const Pose& pose) {
    Pose out = Pose::Identity();
    out.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
    out.translation() = pose.translation();
    return out;
}

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& down) {
    const Eigen::Vector3d z = (target - eye).normalized();
    Eigen::Vector3d x = down.cross(z);
    if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX().cross(z);
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);
    Pose pose = Pose::Identity();
    pose.linear().col(0) = x;
    pose.linear().col(1) = y;
    pose.linear().col(2) = z;
    pose.translation() = eye;
    return pose;
}

}  // namespace a4d
