// Recording folders and their gaze streams: the real Tobii Pro Glasses 3 and Pupil Cloud data
// counted sample by sample against counts made with other tools, calibrations read from both
// formats (both Pupil distortion keys), and damaged files refused or skipped with the reason.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <zlib.h>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/imu_readers.hpp"
#include "attention4d/recordings/recording.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

TEST(TobiiGaze, TheRealStreamIsCountedSampleBySample) {
    A4D_REQUIRE_DATA("tobii-g3-real/gazedata.gz", path);
    std::vector<GazeSample> samples;
    const auto stats = read_tobii_gaze(path, 1920, 1080, [&](const GazeSample& s) { samples.push_back(s); });
    // Counted with zcat | grep: 6547 "type":"gaze" lines, 6135 with a gaze2d, 788 of them with
    // one eye empty.
    EXPECT_EQ(stats.samples, 6547u);
    EXPECT_EQ(stats.valid, 6135u);
    EXPECT_EQ(stats.empty, 412u);
    EXPECT_EQ(stats.one_eye, 788u);
    EXPECT_FALSE(stats.truncated_last_line);
    ASSERT_EQ(samples.size(), 6547u);
    // The first line: timestamp 0.006684, gaze2d (0.5722, 0.5182), pupils 3.654 / 4.593 mm.
    EXPECT_DOUBLE_EQ(samples[0].time, 0.006684);
    EXPECT_NEAR(samples[0].pixel.x(), 0.5722 * 1920 - 0.5, 1e-9);
    EXPECT_NEAR(samples[0].pixel.y(), 0.5182 * 1080 - 0.5, 1e-9);
    EXPECT_NEAR(samples[0].pupil_left_mm, 3.654, 1e-9);
    EXPECT_NEAR(samples[0].pupil_right_mm, 4.593, 1e-9);
    EXPECT_EQ(samples[0].source_line, 1u);
    for (std::size_t i = 1; i < samples.size(); ++i) ASSERT_GE(samples[i].time, samples[i - 1].time) << i;
}

TEST(TobiiGaze, DamagedFilesAreRefusedWithFileAndLineOrSkippedWhenCutShort) {
    const std::string folder = test::temporary_folder("tobii_gaze_damaged");
    const std::string good = R"({"type":"gaze","timestamp":0.01,"data":{"gaze2d":[0.5,0.5]}})" "\n";
    test::write_gzip_file(folder + "/cut.gz", good + good + R"({"type":"gaze","timestamp":0.03,"data":{"gaz)");
    const auto cut = read_tobii_gaze(folder + "/cut.gz", 1920, 1080, [](const GazeSample&) {});
    EXPECT_EQ(cut.samples, 2u);
    EXPECT_TRUE(cut.truncated_last_line);
    test::write_gzip_file(folder + "/bad.gz", good + "{oops}\n" + good);
    EXPECT_NE(test::error_message([&] { read_tobii_gaze(folder + "/bad.gz", 1920, 1080, [](const GazeSample&) {}); })
                  .find(folder + "/bad.gz:2: not a JSON object"),
              std::string::npos);
    test::write_gzip_file(folder + "/gaze2d.gz", good + R"({"type":"gaze","timestamp":0.02,"data":{"gaze2d":[0.5]}})" "\n");
    EXPECT_NE(test::error_message([&] { read_tobii_gaze(folder + "/gaze2d.gz", 1920, 1080, [](const GazeSample&) {}); })
                  .find("gaze2d.gz:2: \"gaze2d\" is not [x, y]"),
              std::string::npos);
    // A "type" that is not a string is a damaged line, not another kind of line.
    test::write_gzip_file(folder + "/type.gz", good + R"({"type":5,"timestamp":0.02,"data":{"gaze2d":[0.5,0.5]}})" "\n" + good);
    EXPECT_NE(test::error_message([&] { read_tobii_gaze(folder + "/type.gz", 1920, 1080, [](const GazeSample&) {}); })
                  .find("type.gz:2: \"type\" is not a string"),
              std::string::npos);
    std::vector<std::string> reported;
    std::vector<GazeSample> kept;
    const auto lenient = read_tobii_gaze(folder + "/type.gz", 1920, 1080, [&](const GazeSample& s) { kept.push_back(s); },
                                         [&](const std::string& problem) { reported.push_back(problem); });
    ASSERT_EQ(kept.size(), 3u) << "every line comes out";
    EXPECT_TRUE(kept[1].malformed);
    EXPECT_EQ(lenient.malformed, 1u);
    ASSERT_EQ(reported.size(), 1u);
    EXPECT_NE(reported[0].find("type.gz:2"), std::string::npos) << reported[0];
    EXPECT_NE(test::error_message([&] { read_tobii_gaze(folder + "/none.gz", 1920, 1080, [](const GazeSample&) {}); }).find("none.gz"),
              std::string::npos);
}

TEST(PupilGaze, TheRealExportIsCountedSampleBySample) {
    A4D_REQUIRE_DATA("pupil-cloud-export", folder);
    const std::unique_ptr<Recording> r = open_recording(folder);
    EXPECT_EQ(r->format(), RecordingFormat::pupil_cloud);
    EXPECT_EQ(r->device(), "Pupil Invisible");
    ASSERT_TRUE(r->duration_s().has_value());
    EXPECT_NEAR(*r->duration_s(), 121.747, 1e-9);
    EXPECT_TRUE(r->camera_calibrated());
    EXPECT_EQ(r->camera().distortion.size(), 8u);  // rational model, from "dist_coefs"
    EXPECT_DOUBLE_EQ(r->camera().intrinsics.fx, 758.4496713313719);
    EXPECT_DOUBLE_EQ(r->camera().distortion[5], 0.20107966451590206);
    EXPECT_EQ(r->camera().intrinsics.width, 1088u);  // Pupil Invisible
    EXPECT_FALSE(r->imu_from_camera().has_value()) << "Invisible's camera-IMU rotation is not known here";
    std::vector<GazeSample> samples;
    const auto stats = r->read_gaze([&](const GazeSample& s) { samples.push_back(s); });
    // Counted with awk: 23958 rows, 4468 inside a blink, none not worn.
    EXPECT_EQ(stats.samples, 23958u);
    EXPECT_EQ(stats.valid, 19490u);
    EXPECT_EQ(stats.empty, 4468u);
    // The first row: 1731061675524880370 ns, (478.586, 621.896) px; info.json's start_time is
    // 1731061673794000000 ns.
    EXPECT_NEAR(samples[0].time, 1.730880370, 1e-9);
    EXPECT_DOUBLE_EQ(samples[0].pixel.x(), 478.586);
    EXPECT_EQ(samples[0].source_line, 2u);
    EXPECT_TRUE(r->files().imu.empty());
    EXPECT_FALSE(r->warnings().empty());
}

TEST(RecordingFolders, CalibrationsAreReadFromBothFormatsAndBadOnesRefused) {
    const std::string tobii = test::temporary_folder("tobii_folder");
    test::write_text_file(tobii + "/recording.g3", R"({"name": "r", "duration": 12.5, "created": "2026-01-01T00:00:00Z",
        "scenecamera": {"file": "scenevideo.mp4", "camera-calibration": {
          "focal-length": [911.3, 910.8], "principal-point": [961.2, 541.7], "skew": 0.12,
          "radial-distortion": [-0.052, 0.083, -0.041], "tangential-distortion": [0.0006, -0.0003],
          "position": [20.1, -10.2, 3.5], "rotation": [[1, 0, 0], [0, 0.9998, -0.02], [0, 0.02, 0.9998]],
          "resolution": [1920, 1080]}},
        "gaze": {"file": "gazedata.gz", "samples": 1, "valid-samples": 1}, "imu": {"file": "imudata.gz"},
        "events": {"file": "eventdata.gz"}})");
    test::write_gzip_file(tobii + "/gazedata.gz", R"({"type":"gaze","timestamp":0.01,"data":{"gaze2d":[0.5,0.5]}})" "\n");
    const std::unique_ptr<Recording> r = open_recording(tobii);
    EXPECT_EQ(r->format(), RecordingFormat::tobii_g3);
    EXPECT_TRUE(r->camera_calibrated());
    EXPECT_DOUBLE_EQ(*r->duration_s(), 12.5);
    EXPECT_DOUBLE_EQ(r->camera().intrinsics.skew, 0.12);
    // OpenCV's order: k1, k2, p1, p2, k3.
    EXPECT_EQ(r->camera().distortion, (std::vector<double>{-0.052, 0.083, 0.0006, -0.0003, -0.041}));
    // The IMU is in the glasses frame: the camera's place there is the filter's extrinsics.
    ASSERT_TRUE(r->imu_from_camera().has_value());
    Eigen::Isometry3d camera_from_glasses = Eigen::Isometry3d::Identity();  // recording.g3's, in metres
    camera_from_glasses.linear() << 1, 0, 0, 0, 0.9998, -0.02, 0, 0.02, 0.9998;
    camera_from_glasses.translation() = Eigen::Vector3d(0.0201, -0.0102, 0.0035);
    EXPECT_NEAR((r->imu_from_camera()->matrix() - camera_from_glasses.inverse().matrix()).norm(), 0, 1e-15);
    EXPECT_TRUE(r->files().video.empty());

    test::write_text_file(tobii + "/recording.g3", R"({"scenecamera": {"camera-calibration": {"focal-length": [1, 1]}}})");
    EXPECT_NE(test::error_message([&] { open_recording(tobii); }).find("recording.g3: scenecamera.camera-calibration: \"principal-point\" is missing"),
              std::string::npos);
    test::write_text_file(tobii + "/recording.g3", R"({"scenecamera": {"camera-calibration": {"focal-length": [911, 911],
        "principal-point": [960, 540], "skew": "0", "radial-distortion": [0, 0, 0], "tangential-distortion": [0, 0],
        "resolution": [1920, 1080]}}})");
    EXPECT_NE(test::error_message([&] { open_recording(tobii); }).find("recording.g3: scenecamera.camera-calibration.skew is not a number"),
              std::string::npos);

    // Pupil with the other distortion key, flat.
    const std::string pupil = test::temporary_folder("pupil_folder");
    test::write_text_file(pupil + "/info.json", R"({"start_time": 1000000000, "duration": 2000000000})");
    test::write_text_file(pupil + "/scene_camera.json", R"({"camera_matrix": [[890, 0, 800], [0, 890, 600], [0, 0, 1]],
        "distortion_coefficients": [0.1, 0.2, 0.0, 0.0, 0.3, 0.4, 0.5, 0.6]})");
    test::write_text_file(pupil + "/gaze.csv", "section id,recording id,timestamp [ns],gaze x [px],gaze y [px],worn,fixation id,blink id\n"
                                               "s,r,1500000000,800.5,600.5,1.0,1,\ns,r,1505000000,800.5,600.5,0.0,,\n");
    test::write_text_file(pupil + "/world_timestamps.csv", "section id,recording id,timestamp [ns]\ns,r,1000000000\n");
    const std::unique_ptr<Recording> p = open_recording(pupil);
    EXPECT_EQ(p->format(), RecordingFormat::pupil_cloud);
    EXPECT_EQ(p->device(), "Pupil Labs Neon");
    EXPECT_EQ(p->camera().intrinsics.width, 1600u);  // Neon
    EXPECT_DOUBLE_EQ(p->camera().distortion[7], 0.6);
    EXPECT_TRUE(p->imu_from_camera().has_value()) << "Neon's camera-IMU rotation is known";
    EXPECT_EQ(p->frame_times(), std::vector<double>{0.0});
    std::vector<GazeSample> gaze;
    p->read_gaze([&](const GazeSample& s) { gaze.push_back(s); });
    ASSERT_EQ(gaze.size(), 2u);
    EXPECT_NEAR(gaze[0].time, 0.5, 1e-12);
    EXPECT_TRUE(gaze[0].valid);
    EXPECT_FALSE(gaze[1].valid) << "not worn";

    test::write_text_file(pupil + "/gaze.csv", "timestamp [ns],gaze x [px]\n1,2\n");
    EXPECT_NE(test::error_message([&] { read_pupil_gaze(pupil + "/gaze.csv", 0, [](const GazeSample&) {}); }).find("no column 'gaze y [px]'"),
              std::string::npos);
    test::write_text_file(pupil + "/gaze.csv", "timestamp [ns],gaze x [px],gaze y [px]\n1,2,x\n");
    EXPECT_NE(test::error_message([&] { read_pupil_gaze(pupil + "/gaze.csv", 0, [](const GazeSample&) {}); })
                  .find("gaze.csv:2: column 'gaze y [px]' holds 'x', not a number"),
              std::string::npos);
    test::write_text_file(pupil + "/scene_camera.json", R"({"camera_matrix": [[890, 0, 800], [0, 890, 600], [0, 0, 1]]})");
    EXPECT_NE(test::error_message([&] { open_recording(pupil); }).find("neither \"dist_coefs\" nor \"distortion_coefficients\""),
              std::string::npos);

    const std::string empty = test::temporary_folder("not_a_recording");
    EXPECT_NE(test::error_message([&] { open_recording(empty); }).find("neither a Tobii Pro Glasses 3 recording"), std::string::npos);
    EXPECT_NE(test::error_message([&] { open_recording(empty + "/missing"); }).find("not a folder"), std::string::npos);
}

TEST(PupilImu, RowsBecomeSiSamplesOnTheRecordingsClock) {
    const std::string folder = test::temporary_folder("pupil_imu");
    test::write_text_file(folder + "/imu.csv",
                          "section id,recording id,timestamp [ns],gyro x [deg/s],gyro y [deg/s],gyro z [deg/s],acceleration x [g],"
                          "acceleration y [g],acceleration z [g],roll [deg],pitch [deg],yaw [deg],quaternion w,quaternion x,quaternion y,quaternion z\n"
                          "s,r,1010000000,90,0,-180,0,-1,0.5,0,0,0,1,0,0,0\n");
    std::vector<ImuSample> samples;
    const auto stats = read_pupil_imu(folder + "/imu.csv", 1000000000, [&](const ImuSample& s) { samples.push_back(s); });
    ASSERT_EQ(stats.samples, 1u);
    EXPECT_NEAR(samples[0].time, 0.01, 1e-12);
    EXPECT_NEAR(samples[0].gyro.x(), 3.14159265358979323846 / 2, 1e-12);  // deg/s → rad/s
    EXPECT_NEAR(samples[0].gyro.z(), -3.14159265358979323846, 1e-12);
    EXPECT_NEAR(samples[0].accel.y(), -9.80665, 1e-12);                    // g → m/s²
    EXPECT_NEAR(samples[0].accel.z(), 0.5 * 9.80665, 1e-12);
    test::write_text_file(folder + "/imu.csv", "timestamp [ns],gyro x [deg/s]\n1,2\n");
    EXPECT_NE(test::error_message([&] { read_pupil_imu(folder + "/imu.csv", 0, [](const ImuSample&) {}); }).find("no column 'gyro y [deg/s]'"),
              std::string::npos);
}

}  // namespace
}  // namespace a4d
