// Tobii Pro Glasses 2 segments: the real segment in ../shared/data counted sample by sample
// against counts made with zcat | grep and Python, its first samples checked by hand, the IMU in
// SI units; damaged livedata lines refused with file and line or skipped when cut short; and a
// G3 recording rewritten as a G2 segment reads back the same.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/recording.hpp"
#include "attention4d/recordings/tobii_g2_streams.hpp"
#include "attention4d/recordings/tobii_g2_writer.hpp"
#include "attention4d/recordings/tobii_writer.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

TEST(TobiiG2Segment, TheRealSegmentIsCountedSampleBySample) {
    A4D_REQUIRE_DATA("tobii-g2-real", folder);
    const std::unique_ptr<Recording> r = open_recording(folder);
    EXPECT_EQ(r->format(), RecordingFormat::tobii_g2);
    EXPECT_STREQ(to_string(r->format()), "tobii_g2");
    EXPECT_EQ(r->device(), "Tobii Pro Glasses 2");
    EXPECT_EQ(r->files().gaze, folder + "/livedata.json.gz");
    EXPECT_EQ(r->files().imu, folder + "/livedata.json.gz");
    EXPECT_TRUE(r->files().video.empty()) << "the segment has no fullstream.mp4";
    EXPECT_TRUE(r->files().events.empty());
    EXPECT_TRUE(r->frame_times().empty()) << "the video's own timestamps are the frame times";
    // segment.json: "seg_length_us": 28494205.
    ASSERT_TRUE(r->duration_s().has_value());
    EXPECT_NEAR(*r->duration_s(), 28.494205, 1e-9);
    // recording.json: 1424 samples over 28 s, to the nearest 50 Hz.
    EXPECT_EQ(r->nominal_gaze_rate_hz(), 50.0);
    // No calibration here (it is in et.tslv.gz): the nominal camera, said so.
    EXPECT_FALSE(r->camera_calibrated());
    EXPECT_EQ(r->camera().intrinsics.width, 1920u);
    EXPECT_EQ(r->camera().intrinsics.height, 1080u);
    EXPECT_EQ(r->camera().intrinsics.fx, 1130.0);
    EXPECT_EQ(r->camera().intrinsics.fy, 1130.0);
    EXPECT_EQ(r->camera().intrinsics.cx, 959.5);
    EXPECT_EQ(r->camera().intrinsics.cy, 539.5);
    EXPECT_TRUE(r->camera().distortion.empty());
    EXPECT_FALSE(r->imu_from_camera().has_value()) << "the G2's camera-IMU rotation is not known here";
    std::string warnings;
    for (const std::string& w : r->warnings()) warnings += w + "\n";
    EXPECT_NE(warnings.find("fullstream.mp4 missing: no scene video"), std::string::npos) << warnings;
    EXPECT_NE(warnings.find("nominal 1920x1080, f = 1130 px"), std::string::npos) << warnings;
    EXPECT_EQ(r->warnings().size(), 2u) << warnings;

    std::vector<GazeSample> samples;
    const GazeReadStatistics gaze = r->read_gaze([&](const GazeSample& s) { samples.push_back(s); }, {});
    // zcat | wc -l: 17221 lines; zcat | grep -c '"gp"': 1424; of those, 93 without "s":0.
    EXPECT_EQ(gaze.lines, 17221u);
    EXPECT_EQ(gaze.samples, 1424u);
    EXPECT_EQ(gaze.valid, 1331u);
    EXPECT_EQ(gaze.empty, 93u);
    EXPECT_EQ(gaze.other_lines, 17221u - 1424u);
    EXPECT_EQ(gaze.malformed, 0u);
    EXPECT_FALSE(gaze.truncated_last_line);
    ASSERT_EQ(samples.size(), 1424u);
    // Line 70: {"ts":484678568,"s":0,"gidx":2765,"l":434102,"gp":[0.5234,0.4100]}; every "vts" line
    // has ts - vts = 485478112 (the first: line 341, {"ts":485478112,"s":0,"vts":0}). So the first
    // sample is 0.799544 s before the video's first frame, at (0.5234·1920 − 0.5, 0.41·1080 − 0.5).
    EXPECT_EQ(samples[0].source_line, 70u);
    EXPECT_NEAR(samples[0].time, -0.799544, 1e-9);
    EXPECT_TRUE(samples[0].valid);
    EXPECT_NEAR(samples[0].pixel.x(), 1004.428, 1e-9);
    EXPECT_NEAR(samples[0].pixel.y(), 442.3, 1e-9);
    // The last: ts 513402034, "s":1.
    EXPECT_NEAR(samples.back().time, 27.923922, 1e-9);
    EXPECT_FALSE(samples.back().valid);
    EXPECT_NEAR(samples.back().time - samples.front().time, 28.723466, 1e-9);
    for (std::size_t i = 1; i < samples.size(); ++i) ASSERT_GT(samples[i].time, samples[i - 1].time) << i;

    std::vector<ImuSample> imu;
    const ImuReadStatistics stats = r->read_imu([&](const ImuSample& s) { imu.push_back(s); });
    // 2966 "ac" and 2685 "gy" lines, all "s":0; 2683 gyroscope samples lie within the
    // accelerometer's span (Python), the first and the last one outside it.
    EXPECT_EQ(stats.samples, 2683u);
    EXPECT_EQ(stats.skipped, 2u);
    EXPECT_EQ(stats.lines, 17221u);
    EXPECT_EQ(stats.other_lines, 17221u - 2966u - 2685u);
    ASSERT_EQ(imu.size(), 2683u);
    // The first gyroscope line (33): ts 484726055, [-1.260,-1.334,-1.301] deg/s, between the
    // accelerometer's 484720443 [0.039,-10.132,0.763] and 484730031 [0.039,-10.230,0.865]
    // (w = 5612/9588).
    EXPECT_NEAR(imu[0].time, (484726055.0 - 485478112.0) * 1e-6, 1e-9);
    EXPECT_NEAR(imu[0].gyro.x(), -1.260 * kRadiansPerDegree, 1e-12);
    EXPECT_NEAR(imu[0].gyro.z(), -1.301 * kRadiansPerDegree, 1e-12);
    const double w = 5612.0 / 9588.0;
    EXPECT_NEAR(imu[0].accel.y(), -10.132 * (1 - w) - 10.230 * w, 1e-9);
    EXPECT_NEAR(imu[0].accel.z(), 0.763 * (1 - w) + 0.865 * w, 1e-9);
    // SI units: gravity's magnitude (the wearer mostly still; Python: median 10.24 m/s² over the
    // raw accelerometer lines), turning rates of a head, not of degrees.
    double accel = 0, gyro = 0;
    for (const ImuSample& s : imu) {
        accel += s.accel.norm();
        gyro += s.gyro.norm();
    }
    accel /= static_cast<double>(imu.size());
    gyro /= static_cast<double>(imu.size());
    EXPECT_GT(accel, 9.6);
    EXPECT_LT(accel, 10.6);
    EXPECT_LT(gyro, 1.0) << "rad/s";
    for (std::size_t i = 1; i < imu.size(); ++i) ASSERT_GT(imu[i].time, imu[i - 1].time) << i;
    EXPECT_EQ(r->read_events([](const RecordingEvent&) {}, [](const std::string&) {}).lines, 0u);
}

const std::string kSync = "{\"ts\":1000000,\"s\":0,\"vts\":0}\n";
const std::string kGaze = "{\"ts\":1020000,\"s\":0,\"gidx\":1,\"l\":100,\"gp\":[0.5,0.25]}\n";
const std::string kAccel = "{\"ts\":1010000,\"s\":0,\"ac\":[0.0,-9.8,0.0]}\n";

TEST(TobiiG2Segment, DamagedLivedataIsRefusedWithFileAndLineOrSkippedWhenCutShort) {
    const std::string folder = test::temporary_folder("tobii_g2_damaged");
    // A segment cut short: the last line ends mid-object; the samples before it are kept.
    test::write_gzip_file(folder + "/livedata.json.gz", kSync + kGaze + kAccel + "{\"ts\":1030000,\"s\":0,\"gidx\":2,\"gp\":[0.5");
    std::unique_ptr<Recording> r = open_recording(folder);
    EXPECT_EQ(r->format(), RecordingFormat::tobii_g2);
    std::string warnings;
    for (const std::string& w : r->warnings()) warnings += w + "\n";
    EXPECT_NE(warnings.find("segment.json missing"), std::string::npos) << warnings;
    EXPECT_FALSE(r->duration_s().has_value());
    std::vector<GazeSample> samples;
    const GazeReadStatistics cut = r->read_gaze([&](const GazeSample& s) { samples.push_back(s); }, {});
    EXPECT_EQ(cut.samples, 1u);
    EXPECT_TRUE(cut.truncated_last_line);
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_NEAR(samples[0].time, 0.02, 1e-12);
    EXPECT_NEAR(samples[0].pixel.x(), 0.5 * 1920 - 0.5, 1e-9);
    EXPECT_NEAR(samples[0].pixel.y(), 0.25 * 1080 - 0.5, 1e-9);
    EXPECT_TRUE(r->read_imu([](const ImuSample&) {}).truncated_last_line);

    // A malformed line in the middle: named by file and line, or with a handler reported and
    // delivered as a malformed sample at the previous sample's time.
    const std::string bad = folder + "/bad/livedata.json.gz";
    std::filesystem::create_directories(folder + "/bad");
    test::write_gzip_file(bad, kSync + kGaze + "{\"ts\":1040000,oops}\n" + kGaze);
    r = open_recording(folder + "/bad");
    EXPECT_NE(test::error_message([&] { r->read_gaze([](const GazeSample&) {}, {}); }).find(bad + ":3: not a JSON object"), std::string::npos);
    std::vector<std::string> reports;
    samples.clear();
    const GazeReadStatistics lenient =
        r->read_gaze([&](const GazeSample& s) { samples.push_back(s); }, [&](const std::string& m) { reports.push_back(m); });
    EXPECT_EQ(lenient.samples, 3u);
    EXPECT_EQ(lenient.malformed, 1u);
    ASSERT_EQ(reports.size(), 1u);
    EXPECT_NE(reports[0].find(bad + ":3:"), std::string::npos);
    ASSERT_EQ(samples.size(), 3u);
    EXPECT_TRUE(samples[1].malformed);
    EXPECT_EQ(samples[1].source_line, 3u);
    EXPECT_NEAR(samples[1].time, 0.02, 1e-12);
    // The IMU reader parses only accelerometer and gyroscope lines: the damaged gaze line is not its to report.
    EXPECT_EQ(r->read_imu([](const ImuSample&) {}).samples, 0u);

    // Each field checked as it is taken.
    const auto gaze_error = [&](const std::string& line) {
        test::write_gzip_file(folder + "/one.gz", kSync + line + "\n");
        return test::error_message([&] { read_tobii_g2_gaze(folder + "/one.gz", 0, 1920, 1080, [](const GazeSample&) {}); });
    };
    EXPECT_NE(gaze_error(R"({"ts":1,"s":0,"gp":[0.5]})").find("one.gz:2: \"gp\" is not [x, y]"), std::string::npos);
    EXPECT_NE(gaze_error(R"({"s":0,"gp":[0.5,0.5]})").find("one.gz:2: no numeric \"ts\""), std::string::npos);
    EXPECT_NE(gaze_error(R"({"ts":1,"gp":[0.5,0.5]})").find("one.gz:2: no numeric \"s\""), std::string::npos);
    EXPECT_NE(gaze_error(R"([1,2])").find("one.gz:2: not a JSON object"), std::string::npos);
    test::write_gzip_file(folder + "/imu.gz", kSync + R"({"ts":1,"s":0,"gy":[1,2]})" "\n");
    EXPECT_NE(test::error_message([&] { read_tobii_g2_imu(folder + "/imu.gz", 0, [](const ImuSample&) {}); })
                  .find("imu.gz:2: \"gy\" is not an array of 3 numbers"),
              std::string::npos);
    test::write_gzip_file(folder + "/vts.gz", R"({"ts":1,"s":0,"vts":"zero"})" "\n");
    EXPECT_NE(test::error_message([&] { read_tobii_g2_video_offset_us(folder + "/vts.gz"); }).find("vts.gz:1: a \"vts\" line needs"),
              std::string::npos);
    EXPECT_NE(test::error_message([&] { read_tobii_g2_gaze(folder + "/none.gz", 0, 1920, 1080, [](const GazeSample&) {}); }).find("none.gz"),
              std::string::npos);

    // No "vts" line: the device clock, said so; a malformed segment.json is named.
    std::filesystem::create_directories(folder + "/novideo");
    test::write_gzip_file(folder + "/novideo/livedata.json.gz", kGaze);
    r = open_recording(folder + "/novideo");
    warnings.clear();
    for (const std::string& w : r->warnings()) warnings += w + "\n";
    EXPECT_NE(warnings.find("no \"vts\" sync line"), std::string::npos) << warnings;
    samples.clear();
    r->read_gaze([&](const GazeSample& s) { samples.push_back(s); }, {});
    ASSERT_EQ(samples.size(), 1u);
    EXPECT_NEAR(samples[0].time, 1.02, 1e-12);
    test::write_text_file(folder + "/novideo/segment.json", "{\"seg_length_us\": \"long\"}");
    EXPECT_NE(test::error_message([&] { open_recording(folder + "/novideo"); }).find("segment.json: \"seg_length_us\" is not a length"),
              std::string::npos);
}

// The accelerometer comes in blocks ahead of and behind the gyroscope's, as the glasses write
// them: each gyroscope sample gets the accelerometer interpolated at its time.
TEST(TobiiG2Segment, GyroscopeSamplesTakeTheAccelerometerInterpolatedAtTheirTime) {
    const std::string folder = test::temporary_folder("tobii_g2_pairing");
    std::string text = kSync;
    for (int i = 0; i <= 4; ++i) text += "{\"ts\":" + std::to_string(1000000 + 10000 * i) + ",\"s\":0,\"ac\":[" + std::to_string(i) + ",-9.8,0]}\n";
    for (int i = 0; i < 4; ++i) text += "{\"ts\":" + std::to_string(995000 + 10000 * i) + ",\"s\":0,\"gy\":[90,0,0]}\n";
    text += "{\"ts\":1045000,\"s\":0,\"gy\":[0,0,0]}\n";  // after the last accelerometer sample
    text += "{\"ts\":1050000,\"s\":2,\"gy\":[0,0,0]}\n";  // failed
    test::write_gzip_file(folder + "/livedata.json.gz", text);
    std::vector<ImuSample> imu;
    const ImuReadStatistics stats = read_tobii_g2_imu(folder + "/livedata.json.gz", 1000000, [&](const ImuSample& s) { imu.push_back(s); });
    EXPECT_EQ(stats.samples, 3u);
    EXPECT_EQ(stats.skipped, 3u);  // before the first accelerometer sample, after the last, "s":2
    ASSERT_EQ(imu.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(imu[static_cast<std::size_t>(i)].time, 0.005 + 0.01 * i, 1e-12);
        EXPECT_NEAR(imu[static_cast<std::size_t>(i)].accel.x(), 0.5 + i, 1e-12);
        EXPECT_NEAR(imu[static_cast<std::size_t>(i)].gyro.x(), 3.14159265358979323846 / 2, 1e-12);
    }
}

// A Tobii Pro Glasses 3 recording rewritten as a G2 segment: the same samples, times, camera.
TEST(TobiiG2Segment, AG3RecordingRewrittenAsAG2SegmentReadsBackTheSame) {
    const std::string g3 = test::temporary_folder("tobii_g2_from_g3");
    const CalibratedCamera camera{{250, 251, 239.5, 134.5, 0, 480, 270}, {0.01, -0.002, 0.0001, 0.0002, 0.0003}};
    TobiiRecordingWriter writer(g3, camera, Eigen::Isometry3d::Identity());
    for (int i = 0; i < 200; ++i) {
        const double t = 0.003 + i / 100.0;
        if (i % 17 == 5) {
            writer.add_gaze(t, std::nullopt);
        } else {
            writer.add_gaze(t, Eigen::Vector2d(100.25 + i, 50.5 + 0.5 * i));
        }
    }
    for (int i = 0; i <= 400; ++i) {
        ImuSample s;
        s.time = i / 200.0;
        s.gyro = {0.1 * std::sin(i * 0.1), 0.2, -0.05 * i / 400.0};
        s.accel = {0.3, -9.81 + 0.01 * i / 400.0, 0.2 * std::cos(i * 0.2)};
        writer.add_imu(s);
    }
    writer.finish(2.0);
    test::write_text_file(g3 + "/scenevideo.mp4", "not really a video: the writer copies it");
    const std::string g2 = test::temporary_folder("tobii_g2_written");
    write_tobii_g2_segment(g3, g2);
    EXPECT_EQ(test::read_text_file(g2 + "/fullstream.mp4"), test::read_text_file(g3 + "/scenevideo.mp4"));
    const std::unique_ptr<Recording> a = open_recording(g3), b = open_recording(g2);
    EXPECT_EQ(b->format(), RecordingFormat::tobii_g2);
    EXPECT_EQ(b->files().video, g2 + "/fullstream.mp4");
    EXPECT_TRUE(b->camera_calibrated());
    EXPECT_EQ(b->camera().intrinsics.width, 480u);
    EXPECT_EQ(b->camera().intrinsics.fx, 250.0);
    EXPECT_EQ(b->camera().intrinsics.fy, 251.0);
    EXPECT_EQ(b->camera().intrinsics.cy, 134.5);
    EXPECT_EQ(b->camera().distortion, camera.distortion);
    ASSERT_TRUE(b->duration_s().has_value());
    EXPECT_NEAR(*b->duration_s(), 2.0, 1e-9);
    EXPECT_EQ(b->nominal_gaze_rate_hz(), 100.0);
    std::vector<GazeSample> ga, gb;
    a->read_gaze([&](const GazeSample& s) { ga.push_back(s); }, {});
    b->read_gaze([&](const GazeSample& s) { gb.push_back(s); }, {});
    ASSERT_EQ(ga.size(), 200u);
    ASSERT_EQ(gb.size(), ga.size());
    for (std::size_t i = 0; i < ga.size(); ++i) {
        EXPECT_NEAR(gb[i].time, ga[i].time, 1e-9) << i;
        ASSERT_EQ(gb[i].valid, ga[i].valid) << i;
        if (ga[i].valid) {
            EXPECT_LT((gb[i].pixel - ga[i].pixel).norm(), 1e-5) << i;
        }
    }
    std::vector<ImuSample> ia, ib;
    a->read_imu([&](const ImuSample& s) { ia.push_back(s); });
    b->read_imu([&](const ImuSample& s) { ib.push_back(s); });
    ASSERT_EQ(ia.size(), 401u);
    ASSERT_EQ(ib.size(), ia.size());
    for (std::size_t i = 0; i < ia.size(); ++i) {
        EXPECT_NEAR(ib[i].time, ia[i].time, 1e-9) << i;
        EXPECT_LT((ib[i].gyro - ia[i].gyro).norm(), 1e-8) << i;
        EXPECT_LT((ib[i].accel - ia[i].accel).norm(), 1e-8) << i;
    }
}

}  // namespace
}  // namespace a4d
