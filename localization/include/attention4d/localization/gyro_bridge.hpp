// The head's rotation across a stretch of frames that were not tracked (lost, blank,
// undecodable), from the gyroscope, pinned to the tracked frames at both ends.
//
// Straight interpolation between the two tracked frames around a loss takes the shortest turn
// between them; a head that turned out and back in a fast glance, or turned at a varying rate,
// was elsewhere in between. The gyroscope knows the shape of the turn: integrated forward from
// the frame before the stretch and backward from the frame after it, each gives the rotation at
// any moment inside; the two are blended with weights linear in time (the forward one near the
// start, the backward one near the end). A constant gyro bias makes the forward integration drift
// one way and the backward one the other, by amounts that cancel in the blend: the bridge needs no
// bias estimate, and matches both tracked frames exactly.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/imu_sample.hpp"

namespace a4d {

class GyroBridge {
public:
    // `samples` sorted by time, on the frames' clock; `camera_from_imu` rotates IMU-frame rates
    // into the camera frame. A stretch where two samples are further apart than `max_sample_gap`
    // (dropped samples) is not bridged.
    GyroBridge(const std::vector<ImuSample>& samples, const Eigen::Matrix3d& camera_from_imu, double max_sample_gap = 0.1);

    // World ← camera rotation at t in [t0, t1], between the tracked rotations r0 at t0 and r1 at
    // t1; nullopt when the gyro does not cover [t0, t1] without gaps.
    std::optional<Eigen::Quaterniond> rotation_at(double t, double t0, const Eigen::Quaterniond& r0, double t1,
                                                  const Eigen::Quaterniond& r1) const;

    bool empty() const { return times_.size() < 2; }

private:
    // The gyro's integrated rotation (camera frame) from the first sample to t.
    Eigen::Quaterniond integrated(double t) const;
    bool covers(double t0, double t1) const;

    std::vector<double> times_;
    std::vector<Eigen::Vector3d> rates_;             // camera-frame angular rate at each sample
    std::vector<Eigen::Quaterniond> integrated_;     // at each sample
    double max_sample_gap_;
};

}  // namespace a4d
