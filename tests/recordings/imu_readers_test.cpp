// The IMU readers on real files and on damaged ones, and TUM trajectories.
#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <zlib.h>

#include "attention4d/core/error.hpp"
#include "attention4d/localization/still_interval.hpp"
#include "attention4d/recordings/imu_readers.hpp"
#include "attention4d/recordings/trajectory_error.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

void expect_error_naming(const std::function<void()>& action, const std::string& where, const std::string& problem) {
    try {
        action();
        ADD_FAILURE() << "no error for " << where;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(where), std::string::npos) << message;
        EXPECT_NE(message.find(problem), std::string::npos) << message;
    }
}

TEST(TobiiImu, RealRecordingReadsWithMagnetometerLinesAndRestsAtGravity) {
    A4D_REQUIRE_DATA("tobii-g3-real/imudata.gz", path);
    ImuReadStatistics stats;
    const auto samples = read_all_imu(path, read_tobii_imu, &stats);
    std::printf("%s: %llu lines, %llu IMU samples, %llu magnetometer lines, %.1f s\n", path.c_str(),
                static_cast<unsigned long long>(stats.lines), static_cast<unsigned long long>(stats.samples),
                static_cast<unsigned long long>(stats.magnetometer_lines), samples.back().time - samples.front().time);
    EXPECT_GT(stats.magnetometer_lines, 100u);
    EXPECT_EQ(stats.lines, stats.samples + stats.magnetometer_lines + stats.other_lines);
    EXPECT_GT(samples.size(), 7000u);
    for (std::size_t i = 1; i < samples.size(); ++i) ASSERT_GT(samples[i].time, samples[i - 1].time) << "sample " << i;
    // Gyro arrives in deg/s and leaves in rad/s: head motion stays well under 10 rad/s.
    double peak = 0;
    for (const auto& s : samples) peak = std::max(peak, s.gyro.cwiseAbs().maxCoeff());
    EXPECT_LT(peak, 10.0);
    // At rest the accelerometer reads gravity: 9.6–9.9 m/s² on these glasses, worn upright at the
    // start (the first still stretch, the one initialization uses).
    const auto stretches = find_still_intervals(samples, {});
    ASSERT_FALSE(stretches.empty()) << "no still interval in the recording";
    std::printf("%zu still stretches\n", stretches.size());
    for (std::size_t i = 1; i < stretches.size(); ++i) EXPECT_GT(stretches[i].start, stretches[i - 1].end);
    for (const auto& s : std::vector<StillInterval>(stretches.begin(), stretches.begin() + 1)) {
        std::printf("still %.2f–%.2f s: |a| = %.3f m/s², a = (%.2f %.2f %.2f), gyro bias (%.4f %.4f %.4f) rad/s\n", s.start,
                    s.end, s.accel_magnitude, s.mean_accel.x(), s.mean_accel.y(), s.mean_accel.z(), s.mean_gyro.x(),
                    s.mean_gyro.y(), s.mean_gyro.z());
    }
    const StillInterval& first = stretches.front();
    EXPECT_LT(first.start, 1.0) << "the recording starts at rest";
    EXPECT_GE(first.accel_magnitude, 9.6);
    EXPECT_LE(first.accel_magnitude, 9.9);
    EXPECT_GT(first.mean_accel.y(), 9.0) << "the glasses' y axis points up at rest";
}

TEST(TobiiImu, MalformedLinesNameTheFileAndLine) {
    const std::string folder = test::temporary_folder("tobii_imu");
    const std::string good = R"({"type":"imu","timestamp":0.01,"data":{"accelerometer":[0,9.6,0],"gyroscope":[1,2,3]}})";
    const std::string path = folder + "/bad.gz";
    test::write_gzip_file(path, good + "\n" + R"({"type":"imu","timestamp":0.02,"data":{"accelerometer":[0,9.6],"gyroscope":[1,2,3]}})" + "\n");
    expect_error_naming([&] { read_all_imu(path, read_tobii_imu); }, path + ":2", "accelerometer");
    test::write_gzip_file(path, good + "\nnot json at all\n" + good + "\n");
    expect_error_naming([&] { read_all_imu(path, read_tobii_imu); }, path + ":2", "not a JSON object");
    test::write_gzip_file(path, R"({"type":"imu","data":{}})" "\n");
    expect_error_naming([&] { read_all_imu(path, read_tobii_imu); }, path + ":1", "timestamp");
    test::write_gzip_file(path, good + "\n" + R"({"type":["imu"],"timestamp":0.02,"data":{}})" "\n");
    expect_error_naming([&] { read_all_imu(path, read_tobii_imu); }, path + ":2", "\"type\" is not a string");
    expect_error_naming([&] { read_all_imu(folder + "/missing.gz", read_tobii_imu); }, folder + "/missing.gz", "cannot be opened");
    // A recording cut short mid-line: everything before the cut is kept.
    test::write_gzip_file(path, good + "\n" + good.substr(0, 30));
    ImuReadStatistics stats;
    const auto samples = read_all_imu(path, read_tobii_imu, &stats);
    EXPECT_EQ(samples.size(), 1u);
    EXPECT_TRUE(stats.truncated_last_line);
    EXPECT_NEAR(samples[0].gyro.z(), 3 * kDegreesToRadians, 1e-12);
}

TEST(EurocImu, RealFileAndBadFields) {
    A4D_REQUIRE_DATA("euroc-v1-01-imu/mav0/imu0/data.csv", path);
    ImuReadStatistics stats;
    const auto samples = read_all_imu(path, read_euroc_imu, &stats);
    EXPECT_EQ(samples.size(), 29120u);
    EXPECT_NEAR(1.0 / ((samples.back().time - samples.front().time) / (samples.size() - 1)), 200.0, 0.5);
    const std::string bad = test::temporary_folder("euroc_imu") + "/data.csv";
    std::ofstream(bad) << "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1000,0,0,0,9.8,0,0\n2000,0,zero,0,9.8,0,0\n";
    expect_error_naming([&] { read_all_imu(bad, read_euroc_imu); }, bad + ":3", "'zero'");
}

TEST(TumTrajectory, RoundTripAndInterpolation) {
    Trajectory trajectory;
    for (int i = 0; i < 3; ++i) {
        StampedPose p;
        p.time = 10.0 + i;
        p.pose.translation() = Eigen::Vector3d(i, 2 * i, -i);
        p.pose.linear() = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        trajectory.push_back(p);
    }
    const std::string path = test::temporary_folder("tum") + "/t.tum";
    write_tum(trajectory, path);
    const Trajectory back = read_tum(path);
    ASSERT_EQ(back.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(back[i].pose.isApprox(trajectory[i].pose, 1e-8));
    Eigen::Isometry3d mid;
    ASSERT_TRUE(interpolate_pose(back, 10.5, mid));
    EXPECT_TRUE(mid.translation().isApprox(Eigen::Vector3d(0.5, 1.0, -0.5), 1e-8));
    EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), 0.15, 1e-8);
    EXPECT_FALSE(interpolate_pose(back, 9.0, mid));
    std::ofstream(path) << "# comment\n1 2 3\n";
    expect_error_naming([&] { read_tum(path); }, path + ":2", "8 numbers");
}

TEST(TumTrajectory, RealTrajectoriesRead) {
    A4D_REQUIRE_DATA("euroc-v1-01-imu/groundtruth_200hz.tum", path);
    EXPECT_EQ(read_tum(path).size(), 28712u);
}

}  // namespace
// ATE on real TUM RGB-D trajectories against the reference figures in ../shared/data/SOURCES.md
// (computed independently: association within 10 ms, Umeyama, translation RMSE).
TEST(TrajectoryError, RealTrajectoriesMatchTheReferenceFigures) {
    A4D_REQUIRE_DATA("trajectories", folder);
    struct Case {
        const char *estimate, *truth;
        std::size_t pairs;
        double se3, sim3, scale;
    };
    for (const Case& c : {Case{"freiburg1_xyz-rgbdslam.txt", "freiburg1_xyz-groundtruth.txt", 785, 0.0135, 0.0134, 1.008},
                          Case{"fr2_desk_ORB.txt", "fr2_desk_groundtruth.txt", 2174, 0.0081, 0.0061, 0.997}}) {
        const Trajectory estimate = read_tum(folder + "/" + c.estimate);
        const Trajectory truth = read_tum(folder + "/" + c.truth);
        const TrajectoryError se3 = absolute_trajectory_error(estimate, truth, false);
        const TrajectoryError sim3 = absolute_trajectory_error(estimate, truth, true);
        std::printf("%s: %zu pairs, SE3 %.5f m, Sim3 %.5f m (scale %.4f)\n", c.estimate, se3.pairs, se3.rmse_m, sim3.rmse_m, sim3.scale);
        EXPECT_EQ(se3.pairs, c.pairs);
        EXPECT_NEAR(se3.rmse_m, c.se3, 3e-4);
        EXPECT_NEAR(sim3.rmse_m, c.sim3, 3e-4);
        EXPECT_NEAR(sim3.scale, c.scale, 1e-3);
        EXPECT_DOUBLE_EQ(se3.scale, 1.0);
    }
}

// A trajectory against itself moved rigidly: zero error, the motion found (no data needed: a
// helix with the head turning along it).
TEST(TrajectoryError, ARigidlyMovedCopyHasNoErrorAndItsMotionIsFound) {
    Trajectory truth;
    for (int i = 0; i < 500; ++i) {
        const double t = i * 0.01;
        StampedPose p{t, Eigen::Isometry3d::Identity()};
        p.pose.translation() = Eigen::Vector3d(std::cos(2 * t), 0.3 * t, std::sin(2 * t));
        p.pose.linear() = Eigen::AngleAxisd(t, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
        truth.push_back(p);
    }
    Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
    moved.translation() = Eigen::Vector3d(1, -2, 0.5);
    moved.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    Trajectory copy = truth;
    for (StampedPose& p : copy) p.pose = moved * p.pose;
    const TrajectoryError same = absolute_trajectory_error(copy, truth, false);
    EXPECT_LT(same.rmse_m, 1e-9);
    EXPECT_LT((same.truth_from_estimate.matrix() - moved.inverse().matrix()).norm(), 1e-9);
}

}  // namespace a4d
