// A pose of the scene camera from visual tracking, with its uncertainty, as the filter takes it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace a4d {

// What the C* tracker says about how well a frame was tracked.
struct TrackingQuality {
    double final_nid = 0.5;  // NID at convergence, in [0, 1]: lower is better
    double overlap = 1.0;    // share of key-frame pixels that projected into the live frame
    int iterations = 0;
};

// How tracking quality maps to measurement noise: a well-tracked frame (NID at or below
// `good_nid`, full overlap) has the base sigmas; they grow linearly as NID approaches 1 and
// inversely with overlap. A model to calibrate against ground truth, not a law.
struct MeasurementNoiseModel {
    double base_position_sigma = 0.01;           // metres
    double base_orientation_sigma = 0.0087;      // radians (0.5°)
    double good_nid = 0.6;
    double nid_gain = 10.0;                      // sigma multiplier at NID = 1
    double min_overlap = 0.1;
};

struct VisualMeasurement {
    double time = 0;  // on the camera clock (FilterConfig::camera_time_offset maps it to the IMU clock)
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    // Covariance of [position error (world frame, m); orientation error (camera frame, rad)].
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;

    static VisualMeasurement with_sigmas(double time, const Eigen::Isometry3d& world_from_camera, double position_sigma,
                                         double orientation_sigma);
    static VisualMeasurement from_tracking(double time, const Eigen::Isometry3d& world_from_camera,
                                           const TrackingQuality& quality, const MeasurementNoiseModel& model = {});
};

}  // namespace a4d
