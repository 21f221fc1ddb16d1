// Loosely coupled visual–inertial fusion: an error-state Kalman filter (Solà 2017, "Quaternion
// kinematics for the error-state Kalman filter") propagated at every IMU sample and updated with
// the visual tracker's camera poses, after the design of ethzasl_msf (Lynen et al., IROS 2013).
//
// Nominal state: position, velocity, orientation (world_from_imu), accelerometer and gyroscope
// biases; gravity is a fixed world vector. Error state: 15 elements [δp δv δθ δa_b δω_b], δθ a
// local (right) perturbation, R = R̂ Exp(δθ).
//
// Time: IMU samples and pose queries are on the IMU clock; visual measurements on the camera
// clock, mapped to the IMU clock by camera_time_offset. A measurement may arrive late: the filter
// keeps a ring buffer of checkpoints (state and covariance at each IMU sample) and of applied
// measurements, rolls back to the checkpoint before a late measurement, and re-propagates. Late
// and in-order arrival give the same result.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "attention4d/core/imu_sample.hpp"
#include "attention4d/localization/still_interval.hpp"
#include "attention4d/localization/visual_measurement.hpp"

namespace a4d {

// Continuous-time IMU noise (the numbers in a Kalibr / EuRoC sensor.yaml). Defaults: ADIS16448.
struct ImuNoise {
    double accel_noise_density = 2.0e-3;     // m/s² /√Hz
    double gyro_noise_density = 1.6968e-4;   // rad/s /√Hz
    double accel_random_walk = 3.0e-3;       // m/s³ /√Hz
    double gyro_random_walk = 1.9393e-5;     // rad/s² /√Hz
};

struct FilterConfig {
    ImuNoise noise;
    // The scene camera in the IMU frame (Tobii: from recording.g3's camera position/rotation).
    Eigen::Isometry3d imu_from_camera = Eigen::Isometry3d::Identity();
    double camera_time_offset = 0.0;  // t_imu = t_camera + offset
    // Gravity in the world (map) frame when known (e.g. a z-up map: (0, 0, -9.81)). When unset it
    // is taken from the accelerometer at initialization, rotated by the first visual pose.
    std::optional<Eigen::Vector3d> gravity_world;
    double gravity_magnitude = 9.81;
    // Mahalanobis gating of visual poses: reject when r^T S^-1 r exceeds this (χ², 6 dof).
    bool gating = true;
    double gating_threshold = 22.458;  // 99.9 %
    // This many rejections in a row mean the filter, not the camera, has gone wrong (a gap
    // longer than the IMU can bridge, or a wrong start): the next one restarts it from that pose.
    int max_consecutive_rejections = 10;
    // History kept for late measurements and pose queries.
    double buffer_seconds = 2.0;
    // pose_at() extrapolates with the last IMU sample at most this far beyond it.
    double extrapolation_horizon = 0.25;
    // Initialization looks for the IMU at rest before the first pose (gravity direction, gyro bias).
    StillCriteria still;
    double initial_velocity_sigma_still = 0.05;   // m/s
    double initial_velocity_sigma_moving = 1.0;   // m/s
    double initial_accel_bias_sigma = 0.2;        // m/s²
    double initial_gyro_bias_sigma_still = 0.005; // rad/s (bias measured while still)
    double initial_gyro_bias_sigma_moving = 0.03; // rad/s
};

struct NominalState {
    double time = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  // of the IMU, world frame
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_from_imu
    Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
};

using ErrorCovariance = Eigen::Matrix<double, 15, 15>;

enum class PoseSource {
    interpolated,        // between two buffered filter states
    extrapolated,        // beyond the last IMU sample, propagated with it (within the horizon)
    not_initialized,     // no visual pose has started the filter yet
    outside_buffer,      // older than the buffered history
    beyond_horizon,      // too far beyond the last IMU sample
};
const char* to_string(PoseSource source);

struct PoseEstimate {
    PoseSource source = PoseSource::not_initialized;
    double time = 0;
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d world_from_imu = Eigen::Isometry3d::Identity();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    bool valid() const { return source == PoseSource::interpolated || source == PoseSource::extrapolated; }
};

enum class MeasurementOutcome {
    pending,             // newer than the last IMU sample: applied when the IMU catches up
    initialized,         // started the filter
    accepted,
    rejected_by_gating,  // Mahalanobis distance above the threshold
    reinitialized,       // after max_consecutive_rejections: the filter restarted from this pose
    too_old,             // older than the buffered history
};
const char* to_string(MeasurementOutcome outcome);

struct FilterStatistics {
    std::uint64_t imu_samples = 0;
    std::uint64_t propagations = 0;  // including re-propagations after late measurements
    std::uint64_t accepted = 0;
    std::uint64_t rejected_by_gating = 0;
    std::uint64_t too_old = 0;
    std::uint64_t late_measurements = 0;  // applied by rolling back and re-propagating
    std::uint64_t reinitializations = 0;
    bool initialized_while_still = false;
};

class ErrorStateFilter {
public:
    explicit ErrorStateFilter(FilterConfig config = {});

    // IMU samples in increasing time; returns false (and ignores it) for a sample not after the last.
    bool add_imu(const ImuSample& sample);
    // Any order within the buffer; the outcome of a pending measurement is known once the IMU passes it.
    MeasurementOutcome add_visual(const VisualMeasurement& measurement);

    // The pose at IMU-clock time t, and how it was obtained.
    PoseEstimate pose_at(double t) const;
    // The tracker's next initial guess: the camera pose predicted at a frame time (camera clock).
    PoseEstimate predict_camera_pose(double camera_time) const { return pose_at(camera_time + config_.camera_time_offset); }

    bool initialized() const { return !checkpoints_.empty(); }
    const NominalState& state() const;          // the latest (throws before initialization)
    const ErrorCovariance& covariance() const;  // the latest
    const FilterStatistics& statistics() const { return stats_; }
    const FilterConfig& config() const { return config_; }
    Eigen::Vector3d gravity() const { return gravity_; }

    // Called with each final decision on a measurement (again if a late one changes it).
    void on_measurement(std::function<void(double imu_time, MeasurementOutcome, double mahalanobis2)> callback) {
        callback_ = std::move(callback);
    }

private:
    struct Checkpoint {
        NominalState state;
        ErrorCovariance covariance;
        ImuSample imu;  // the (possibly interpolated) sample at state.time
        int consecutive_rejections = 0;
        std::optional<VisualMeasurement> last_rejected;  // for the velocity of a restart
    };
    struct Applied {
        VisualMeasurement measurement;  // time already on the IMU clock
        MeasurementOutcome outcome;
    };

    void try_initialize();
    void initialize(const VisualMeasurement& measurement);
    // From the last checkpoint to `next`, applying the measurements in (last, next] in time order.
    void advance(const ImuSample& next, std::vector<Applied*>& measurements);
    void propagate(NominalState& x, ErrorCovariance& p, const ImuSample& from, const ImuSample& to, bool with_covariance) const;
    MeasurementOutcome update(NominalState& x, ErrorCovariance& p, const VisualMeasurement& m, double& mahalanobis2) const;
    // Restart from a pose: position and orientation from it, velocity from the previous rejected
    // pose, biases kept, covariance back to its initial size.
    void restart(Checkpoint& c, const VisualMeasurement& m) const;
    ErrorCovariance initial_covariance(const VisualMeasurement& m, bool still, bool biases_known) const;
    void replay_from(double t);
    void trim();
    void count(MeasurementOutcome outcome, int delta);

    FilterConfig config_;
    Eigen::Vector3d gravity_ = Eigen::Vector3d(0, 0, -9.81);
    std::deque<ImuSample> init_imu_;           // before initialization
    std::deque<Checkpoint> checkpoints_;       // one per IMU sample, oldest first
    std::deque<Applied> applied_;              // within the buffer, by time
    std::vector<VisualMeasurement> pending_;   // newer than the last IMU sample, by time
    FilterStatistics stats_;
    std::function<void(double, MeasurementOutcome, double)> callback_;
};

// One step of the nominal-state kinematics between two IMU samples (trapezoidal rates, the
// specific force rotated at mid-interval), and what the error-state Jacobian needs from it.
struct NominalStep {
    double dt = 0;
    Eigen::Quaterniond delta = Eigen::Quaterniond::Identity();  // the step's rotation
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      // world_from_imu at mid-interval
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();             // bias-corrected specific force
};
NominalStep propagate_nominal(NominalState& x, const ImuSample& from, const ImuSample& to, const Eigen::Vector3d& gravity);

// The IMU sample at time t, interpolated linearly between a and b (a.time <= t <= b.time).
ImuSample interpolate(const ImuSample& a, const ImuSample& b, double t);

}  // namespace a4d
