// The error-state filter on a synthetic motion with exact truth: IMU with noise and bias, visual
// poses at 10 Hz. Covers accuracy between updates, bias estimation, unknown gravity, extrinsics
// and time offset, late measurements, gating, restart and the pose-query statuses.
#include <cmath>

#include <gtest/gtest.h>

#include "attention4d/localization/error_state_filter.hpp"
#include "attention4d/localization/so3.hpp"
#include "attention4d/recordings/device_imu.hpp"
#include "synthetic_motion.hpp"

namespace a4d {
namespace {

struct TrackingRun {
    double rmse = 0, max_error = 0, max_rotation_deg = 0;
    std::size_t compared = 0;
};

// Feeds IMU and 10 Hz camera poses (from the motion, through the extrinsic and time offset) and
// compares the causal estimate with the truth at every IMU sample after `settle` seconds.
TrackingRun run_synthetic(ErrorStateFilter& filter, const test::SyntheticMotion& motion, const std::vector<ImuSample>& imu,
                  double visual_rate, double settle, double latency = 0.0) {
    const FilterConfig& config = filter.config();
    const Eigen::Isometry3d camera_from_imu = config.imu_from_camera.inverse();
    TrackingRun run;
    double sum2 = 0;
    double next_visual = imu.front().time + 0.5;  // IMU-clock time of the next pose
    std::vector<VisualMeasurement> in_flight;     // produced, not yet delivered (latency)
    for (const ImuSample& sample : imu) {
        while (next_visual <= sample.time) {
            const Eigen::Isometry3d world_from_camera = motion.pose(next_visual) * config.imu_from_camera;
            in_flight.push_back(VisualMeasurement::with_sigmas(next_visual - config.camera_time_offset, world_from_camera, 0.002, 0.002));
            next_visual += 1.0 / visual_rate;
        }
        while (!in_flight.empty() && in_flight.front().time + config.camera_time_offset + latency <= sample.time) {
            filter.add_visual(in_flight.front());
            in_flight.erase(in_flight.begin());
        }
        filter.add_imu(sample);
        const double t = sample.time - latency;
        if (!filter.initialized() || t < settle) continue;
        const PoseEstimate estimate = filter.pose_at(t);
        if (!estimate.valid()) continue;
        const Eigen::Isometry3d truth = motion.pose(t);
        const double error = (estimate.world_from_imu.translation() - truth.translation()).norm();
        const double rotation = so3::log(Eigen::Matrix3d(truth.linear().transpose() * estimate.world_from_imu.linear())).norm();
        sum2 += error * error;
        run.max_error = std::max(run.max_error, error);
        run.max_rotation_deg = std::max(run.max_rotation_deg, rotation / kDegreesToRadians);
        ++run.compared;
        // The camera pose is the IMU pose through the extrinsic.
        if (run.compared == 1) {
            EXPECT_TRUE((estimate.world_from_camera * camera_from_imu).isApprox(estimate.world_from_imu, 1e-9));
        }
    }
    run.rmse = std::sqrt(sum2 / std::max<std::size_t>(1, run.compared));
    return run;
}

FilterConfig synthetic_config() {
    FilterConfig config;
    config.noise.accel_noise_density = 2.0e-3;
    config.noise.gyro_noise_density = 1.7e-4;
    return config;
}

TEST(ErrorStateFilter, ReproducesTheTrajectoryBetween10HzUpdates) {
    const test::SyntheticMotion motion;
    const test::ImuNoiseSimulation noise;
    const auto imu = test::simulate_imu(motion, 0.0, 20.0, 200.0, noise);
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    ErrorStateFilter filter(config);
    const TrackingRun run = run_synthetic(filter, motion, imu, 10.0, 2.0);
    std::printf("synthetic, 10 Hz poses: rmse %.2f mm, max %.2f mm, max rotation %.3f deg over %zu samples\n", run.rmse * 1e3,
                run.max_error * 1e3, run.max_rotation_deg, run.compared);
    EXPECT_GT(run.compared, 3000u);
    EXPECT_LT(run.rmse, 0.005);
    EXPECT_LT(run.max_error, 0.005);
    EXPECT_TRUE(filter.statistics().initialized_while_still);
    // The biases the IMU was given are found.
    EXPECT_LT((filter.state().accel_bias - noise.accel_bias).norm(), 0.02);
    EXPECT_LT((filter.state().gyro_bias - noise.gyro_bias).norm(), 5e-4);
}

TEST(ErrorStateFilter, GravityFromTheAccelerometerWhenTheMapFrameIsTilted) {
    // The same motion expressed in a map frame that is not z-up: gravity is unknown to the filter.
    test::SyntheticMotion motion;
    const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 0.3, 0).normalized()).toRotationMatrix();
    motion.gravity = tilt * Eigen::Vector3d(0, 0, -9.81);
    test::ImuNoiseSimulation noise;
    noise.accel_bias.setZero();  // a bias at rest would tilt the gravity estimate (unobservable then)
    const auto imu = test::simulate_imu(motion, 0.0, 15.0, 200.0, noise);
    FilterConfig config = synthetic_config();
    config.gravity_magnitude = 9.81;
    ErrorStateFilter filter(config);
    const TrackingRun run = run_synthetic(filter, motion, imu, 10.0, 2.0);
    EXPECT_LT((filter.gravity() - motion.gravity).norm(), 0.02) << filter.gravity().transpose();
    EXPECT_LT(run.rmse, 0.005);
}

TEST(ErrorStateFilter, CameraExtrinsicsAndTimeOffset) {
    const test::SyntheticMotion motion;
    const auto imu = test::simulate_imu(motion, 0.0, 12.0, 200.0, {});
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    config.imu_from_camera.linear() = Eigen::AngleAxisd(1.7, Eigen::Vector3d(1, 0.2, 0.1).normalized()).toRotationMatrix();
    config.imu_from_camera.translation() = Eigen::Vector3d(0.05, -0.02, 0.03);
    config.camera_time_offset = 0.0137;
    ErrorStateFilter filter(config);
    const TrackingRun run = run_synthetic(filter, motion, imu, 10.0, 2.0);
    EXPECT_LT(run.rmse, 0.005);
    // The tracker's guess at a frame time (camera clock) is the camera pose at that time.
    const double frame_time = 11.5 - config.camera_time_offset;
    const PoseEstimate guess = filter.predict_camera_pose(frame_time);
    ASSERT_TRUE(guess.valid());
    const Eigen::Isometry3d truth = motion.pose(11.5) * config.imu_from_camera;
    EXPECT_LT((guess.world_from_camera.translation() - truth.translation()).norm(), 0.005);
}

TEST(ErrorStateFilter, LateMeasurementsGiveTheSameResultAsInOrderOnes) {
    const test::SyntheticMotion motion;
    const auto imu = test::simulate_imu(motion, 0.0, 8.0, 200.0, {});
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    ErrorStateFilter in_order(config), late(config);
    (void)run_synthetic(in_order, motion, imu, 10.0, 2.0, 0.0);
    (void)run_synthetic(late, motion, imu, 10.0, 2.0, 0.063);  // each pose arrives 63 ms late
    EXPECT_GT(late.statistics().late_measurements, 50u);
    EXPECT_EQ(late.statistics().accepted, in_order.statistics().accepted);
    EXPECT_LT((late.state().position - in_order.state().position).norm(), 1e-9);
    EXPECT_LT(so3::angle_between(late.state().orientation, in_order.state().orientation), 1e-9);
    EXPECT_LT((late.covariance() - in_order.covariance()).norm(), 1e-12);
    for (double t : {6.0, 7.2, 7.9}) {
        EXPECT_LT((late.pose_at(t).world_from_imu.translation() - in_order.pose_at(t).world_from_imu.translation()).norm(), 1e-9);
    }
}

// Poses stamped exactly at IMU sample times, delivered late, land where in-order ones do.
TEST(ErrorStateFilter, LatePosesAtSampleTimesMatchInOrderOnes) {
    const test::SyntheticMotion motion;
    const auto imu = test::simulate_imu(motion, 0.0, 5.0, 200.0, {});
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    ErrorStateFilter in_order(config), late(config);
    std::vector<VisualMeasurement> queue;
    for (std::size_t i = 0; i < imu.size(); ++i) {
        if (i >= 100 && i % 20 == 0) {
            const auto m = VisualMeasurement::with_sigmas(imu[i].time, motion.pose(imu[i].time), 0.002, 0.002);
            in_order.add_visual(m);
            queue.push_back(m);
        }
        in_order.add_imu(imu[i]);
        late.add_imu(imu[i]);
        // Delivered 7 samples after their time.
        while (!queue.empty() && queue.front().time + 7 * 0.005 <= imu[i].time + 1e-12) {
            late.add_visual(queue.front());
            queue.erase(queue.begin());
        }
    }
    for (const auto& m : queue) late.add_visual(m);  // the last ones, still in flight at the end
    EXPECT_GT(late.statistics().late_measurements, 30u);
    EXPECT_EQ(late.statistics().accepted, in_order.statistics().accepted);
    EXPECT_LT((late.state().position - in_order.state().position).norm(), 1e-9);
    EXPECT_LT((late.covariance() - in_order.covariance()).norm(), 1e-12);
}

TEST(ErrorStateFilter, GatingRejectsAnOutlierAndKeepsTheState) {
    const test::SyntheticMotion motion;
    const auto imu = test::simulate_imu(motion, 0.0, 6.0, 200.0, {});
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    ErrorStateFilter filter(config);
    std::size_t i = 0;
    for (; imu[i].time < 5.0; ++i) {
        if (std::fmod(imu[i].time + 1e-9, 0.1) < 0.005) {
            filter.add_visual(VisualMeasurement::with_sigmas(imu[i].time, motion.pose(imu[i].time), 0.002, 0.002));
        }
        filter.add_imu(imu[i]);
    }
    Eigen::Isometry3d outlier = motion.pose(imu[i].time);
    outlier.translation() += Eigen::Vector3d(0.3, 0, 0);
    double reported = 0;
    MeasurementOutcome outcome = MeasurementOutcome::pending;
    filter.on_measurement([&](double, MeasurementOutcome o, double d2) {
        outcome = o;
        reported = d2;
    });
    filter.add_visual(VisualMeasurement::with_sigmas(imu[i].time, outlier, 0.002, 0.002));
    const Eigen::Vector3d before = filter.pose_at(imu[i - 1].time).world_from_imu.translation();
    filter.add_imu(imu[i]);
    EXPECT_EQ(outcome, MeasurementOutcome::rejected_by_gating);
    EXPECT_GT(reported, config.gating_threshold);
    EXPECT_EQ(filter.statistics().rejected_by_gating, 1u);
    EXPECT_LT((filter.state().position - motion.position(imu[i].time)).norm(), 0.005);
    EXPECT_LT((before - motion.position(imu[i - 1].time)).norm(), 0.005);
}

TEST(ErrorStateFilter, RestartsWhenEveryPoseDisagrees) {
    // The map is moved by 1 m mid-way (a relocalization): the poses are right, the filter is not.
    const test::SyntheticMotion motion;
    const auto imu = test::simulate_imu(motion, 0.0, 8.0, 200.0, {});
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    ErrorStateFilter filter(config);
    const Eigen::Vector3d jump(1.0, 0, 0);
    double next = 0.5;
    for (const ImuSample& sample : imu) {
        if (sample.time >= next) {
            Eigen::Isometry3d pose = motion.pose(next);
            if (next > 4.0) pose.translation() += jump;
            filter.add_visual(VisualMeasurement::with_sigmas(next, pose, 0.002, 0.002));
            next += 0.1;
        }
        filter.add_imu(sample);
    }
    EXPECT_EQ(filter.statistics().reinitializations, 1u);
    EXPECT_EQ(filter.statistics().rejected_by_gating, static_cast<std::uint64_t>(config.max_consecutive_rejections));
    EXPECT_LT((filter.state().position - (motion.position(8.0) + jump)).norm(), 0.01);
}

TEST(ErrorStateFilter, PoseQueriesSayHowTheyWereObtained) {
    const test::SyntheticMotion motion;
    const auto imu = test::simulate_imu(motion, 0.0, 5.0, 200.0, {});
    FilterConfig config = synthetic_config();
    config.gravity_world = motion.gravity;
    config.buffer_seconds = 1.0;
    ErrorStateFilter filter(config);
    EXPECT_EQ(filter.pose_at(0.5).source, PoseSource::not_initialized);
    EXPECT_THROW((void)filter.state(), std::logic_error);
    (void)run_synthetic(filter, motion, imu, 10.0, 1.0);
    const double last = imu.back().time;
    EXPECT_EQ(filter.pose_at(last - 0.3).source, PoseSource::interpolated);
    EXPECT_EQ(filter.pose_at(last - 3.0).source, PoseSource::outside_buffer);
    const PoseEstimate ahead = filter.pose_at(last + 0.05);
    EXPECT_EQ(ahead.source, PoseSource::extrapolated);
    EXPECT_LT((ahead.world_from_imu.translation() - motion.position(last + 0.05)).norm(), 0.01);
    EXPECT_EQ(filter.pose_at(last + 1.0).source, PoseSource::beyond_horizon);
    EXPECT_FALSE(filter.add_imu(imu.back())) << "a sample not after the last is refused";
    // A pose older than the buffer is refused, not applied.
    EXPECT_EQ(filter.add_visual(VisualMeasurement::with_sigmas(last - 3.0, motion.pose(last - 3.0), 0.01, 0.01)),
              MeasurementOutcome::too_old);
    EXPECT_STREQ(to_string(PoseSource::extrapolated), "extrapolated");
}

TEST(ImuUnits, EachSourceConvertsToSi) {
    const ImuSample tobii = tobii_g3_imu_units().to_si(1.0, {90, 0, -180}, {0, 9.6, 0});
    EXPECT_NEAR(tobii.gyro.x(), M_PI / 2, 1e-12);
    EXPECT_NEAR(tobii.gyro.z(), -M_PI, 1e-12);
    EXPECT_NEAR(tobii.accel.y(), 9.6, 1e-12);
    const ImuSample pupil = pupil_cloud_imu_units().to_si(1.0, {0, 45, 0}, {0, 0, -1.0});
    EXPECT_NEAR(pupil.gyro.y(), M_PI / 4, 1e-12);
    EXPECT_NEAR(pupil.accel.z(), -kStandardGravity, 1e-12);
    const ImuSample euroc = euroc_imu_units().to_si(1.0, {0.1, 0.2, 0.3}, {9.8, 0, 0});
    EXPECT_DOUBLE_EQ(euroc.gyro.z(), 0.3);
    EXPECT_NEAR(so3::log(Eigen::Matrix3d(pupil_neon_imu_from_camera().linear())).norm(), 102.0 * kDegreesToRadians, 1e-12);
}

TEST(VisualMeasurement, CovarianceGrowsWithPoorTracking) {
    const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    const auto good = VisualMeasurement::from_tracking(0, pose, {0.5, 1.0, 10});
    const auto poor = VisualMeasurement::from_tracking(0, pose, {0.9, 0.4, 30});
    EXPECT_NEAR(std::sqrt(good.covariance(0, 0)), 0.01, 1e-12);
    EXPECT_GT(poor.covariance(0, 0), 10 * good.covariance(0, 0));
    EXPECT_GT(poor.covariance(5, 5), 10 * good.covariance(5, 5));
}

}  // namespace
}  // namespace a4d
