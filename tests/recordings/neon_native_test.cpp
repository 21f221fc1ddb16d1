// Pupil Labs Neon native recordings: the real recording in ../shared/data read stream by stream
// against counts made independently with Python's struct module (the .raw/.time pairs as their
// .dtype files describe them), its calibration.bin checked by hand, and damaged streams refused
// with the files named or cut records left out.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/neon_streams.hpp"
#include "attention4d/recordings/recording.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

// info.json's start_time: every time is seconds after it.
constexpr std::int64_t kStart = 1760676788219000000;

TEST(NeonNative, TheRealRecordingIsReadStreamByStream) {
    A4D_REQUIRE_DATA("pupil-neon-native", folder);
    const std::unique_ptr<Recording> r = open_recording(folder);
    EXPECT_EQ(r->format(), RecordingFormat::neon_native);
    EXPECT_STREQ(to_string(r->format()), "neon_native");
    EXPECT_EQ(r->device(), "Pupil Labs Neon");
    ASSERT_TRUE(r->duration_s().has_value());
    EXPECT_NEAR(*r->duration_s(), 12.443, 1e-9);  // info.json: duration 12443000000 ns
    EXPECT_EQ(r->nominal_gaze_rate_hz(), 200.0);   // info.json: gaze_frequency
    // calibration.bin at byte 7: the camera matrix (python: struct.unpack('<9d', data[7:79])).
    EXPECT_TRUE(r->camera_calibrated());
    EXPECT_DOUBLE_EQ(r->camera().intrinsics.fx, 888.4111324478924);
    EXPECT_DOUBLE_EQ(r->camera().intrinsics.fy, 888.3594553186524);
    EXPECT_DOUBLE_EQ(r->camera().intrinsics.cx, 805.0975918069342);
    EXPECT_DOUBLE_EQ(r->camera().intrinsics.cy, 618.6382715124727);
    EXPECT_EQ(r->camera().intrinsics.width, 1600u);
    ASSERT_EQ(r->camera().distortion.size(), 8u);
    EXPECT_DOUBLE_EQ(r->camera().distortion[0], -0.1301920323139796);
    EXPECT_DOUBLE_EQ(r->camera().distortion[7], 0.024934420649589794);
    ASSERT_TRUE(r->imu_from_camera().has_value());
    // 292 frame times, from 1.4669185 s to 11.1496805 s.
    const std::vector<double> frames = r->frame_times();
    ASSERT_EQ(frames.size(), 292u);
    EXPECT_NEAR(frames.front(), 1.466918534, 1e-9);
    EXPECT_NEAR(frames.back(), 11.149680534, 1e-9);
    EXPECT_TRUE(r->files().video.empty());
    EXPECT_NE(testing::PrintToString(r->warnings()).find("ps1.mp4\\\" missing"), std::string::npos) << testing::PrintToString(r->warnings());

    // 1788 gaze records, all worn (worn ps1.raw: 1788 bytes of 255), 100 inside the two blinks.
    std::vector<GazeSample> gaze;
    const GazeReadStatistics g = r->read_gaze([&](const GazeSample& s) { gaze.push_back(s); });
    EXPECT_EQ(g.samples, 1788u);
    EXPECT_EQ(g.valid, 1688u);
    EXPECT_EQ(g.empty, 100u);
    EXPECT_FALSE(g.truncated_last_line);
    ASSERT_EQ(gaze.size(), 1788u);
    EXPECT_NEAR(gaze[0].time, 2.246965534, 1e-9);
    EXPECT_FLOAT_EQ(static_cast<float>(gaze[0].pixel.x()), 719.783203125f);
    EXPECT_FLOAT_EQ(static_cast<float>(gaze[0].pixel.y()), 749.7763061523438f);
    EXPECT_EQ(gaze[0].source_line, 1u);
    for (const GazeSample& s : gaze) {
        const bool blink = (s.time >= 5.239747534 - 1e-9 && s.time <= 5.474876534 + 1e-9) || (s.time >= 7.707037534 - 1e-9 && s.time <= 7.962291534 + 1e-9);
        EXPECT_EQ(s.valid, !blink) << s.time;
    }

    // 969 IMU records, none empty; the first at 1.884992534 s: gyro (-7.444, -4.396, 5.369) deg/s,
    // accel (-0.0444, 0.1445, 0.8379) g.
    std::vector<ImuSample> imu;
    const ImuReadStatistics i = r->read_imu([&](const ImuSample& s) { imu.push_back(s); });
    EXPECT_EQ(i.samples, 969u);
    ASSERT_EQ(imu.size(), 969u);
    EXPECT_NEAR(imu[0].time, 1.884992534, 1e-9);
    EXPECT_NEAR(imu[0].gyro.x(), -7.4443817138671875 * 3.14159265358979323846 / 180.0, 1e-12);
    EXPECT_NEAR(imu[0].accel.z(), 0.8378905653953552 * 9.80665, 1e-9);

    // Events: recording.begin at the start, recording.end 11.219 s later.
    std::vector<RecordingEvent> events;
    r->read_events([&](const RecordingEvent& e) { events.push_back(e); }, {});
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].name, "recording.begin");
    EXPECT_NEAR(events[0].time, 0.0, 1e-12);
    EXPECT_EQ(events[1].name, "recording.end");
    EXPECT_NEAR(events[1].time, 11.219, 1e-9);
}

// A copy of the real recording's gaze pair and metadata, to damage.
std::string copied_gaze(const std::string& real, const std::string& name) {
    const std::string folder = test::temporary_folder(name);
    for (const char* file : {"info.json", "gaze ps1.raw", "gaze ps1.time", "worn ps1.raw", "gaze.dtype"}) fs::copy_file(real + "/" + file, folder + "/" + file);
    return folder;
}

TEST(NeonNative, DamagedStreamsAreNamedAndNothingIsLost) {
    A4D_REQUIRE_DATA("pupil-neon-native", real);
    // A .raw cut inside its last record (the app stopped mid-write): that record left out, said.
    std::string folder = copied_gaze(real, "neon_cut_raw");
    fs::resize_file(folder + "/gaze ps1.raw", 1788 * 8 - 3);
    std::uint64_t samples = 0;
    const GazeReadStatistics cut = open_recording(folder)->read_gaze([&](const GazeSample&) { ++samples; });
    EXPECT_TRUE(cut.truncated_last_line);
    EXPECT_EQ(cut.samples, 1787u);
    EXPECT_EQ(samples, 1787u);
    // A .time shorter than its .raw: the two files named.
    folder = copied_gaze(real, "neon_short_time");
    fs::resize_file(folder + "/gaze ps1.time", 1700 * 8);
    std::string message = test::error_message([&] { open_recording(folder)->read_gaze([](const GazeSample&) {}); });
    EXPECT_NE(message.find("gaze ps1.time: 1700 timestamps for the 1788 records of " + folder + "/gaze ps1.raw"), std::string::npos) << message;
    // A worn stream of another length.
    folder = copied_gaze(real, "neon_short_worn");
    fs::resize_file(folder + "/worn ps1.raw", 10);
    message = test::error_message([&] { open_recording(folder)->read_gaze([](const GazeSample&) {}); });
    EXPECT_NE(message.find("worn ps1.raw: 10 worn flags for the 1788 samples"), std::string::npos) << message;
    // A calibration.bin cut short, and one that is not a camera.
    folder = copied_gaze(real, "neon_bad_calibration");
    test::write_text_file(folder + "/calibration.bin", "\x01" "578846");
    message = test::error_message([&] { open_recording(folder); });
    EXPECT_NE(message.find("calibration.bin: shorter than a calibration"), std::string::npos) << message;
    test::write_text_file(folder + "/calibration.bin", std::string(200, '\0'));
    message = test::error_message([&] { open_recording(folder); });
    EXPECT_NE(message.find("calibration.bin: its scene camera matrix is not one of a 1600x1200 camera"), std::string::npos) << message;
    fs::remove(folder + "/calibration.bin");
    // A dtype that lacks a field the reader needs, or has a type it does not know.
    test::write_text_file(folder + "/imu.dtype", "[(\"timestamp_ns\", \"int64\"), (\"gyro_x\", \"float32\")]");
    test::write_text_file(folder + "/imu ps1.raw", std::string(12, '\0'));
    message = test::error_message([&] { open_recording(folder)->read_imu([](const ImuSample&) {}); });
    EXPECT_NE(message.find("imu.dtype: no field \"accel_x\""), std::string::npos) << message;  // gyro_x, then accel_x is looked for
    test::write_text_file(folder + "/imu.dtype", "[(\"timestamp_ns\", \"complex128\")]");
    message = test::error_message([&] { open_recording(folder)->read_imu([](const ImuSample&) {}); });
    EXPECT_NE(message.find("imu.dtype: field \"timestamp_ns\" has type \"complex128\""), std::string::npos) << message;
    // Without calibration.bin: the nominal camera, said.
    const std::unique_ptr<Recording> nominal = open_recording(folder);
    EXPECT_FALSE(nominal->camera_calibrated());
    EXPECT_NE(testing::PrintToString(nominal->warnings()).find("calibration.bin missing"), std::string::npos);
}

TEST(NeonNative, LayoutsAreReadFromTheDtypeFiles) {
    A4D_REQUIRE_DATA("pupil-neon-native/imu.dtype", dtype);
    const NeonRecordLayout imu = read_neon_dtype(dtype);
    ASSERT_EQ(imu.fields.size(), 11u);  // timestamp_ns, gyro xyz, accel xyz, quaternion wxyz
    EXPECT_EQ(imu.record_size, 48u);    // 8 + 10 · 4: "imu ps1.raw" is 46512 bytes = 969 records
    EXPECT_EQ(imu.offset_of("accel_x", "float32", dtype), 20u);
    const std::string blinks = dtype.substr(0, dtype.size() - std::string("imu.dtype").size()) + "blinks.dtype";
    const NeonRecordLayout b = read_neon_dtype(blinks);
    EXPECT_EQ(b.record_size, 20u);  // int32 + 2 int64, packed: 40 bytes = 2 blinks
    EXPECT_EQ(b.offset_of("start_timestamp_ns", "int64", blinks), 4u);
}

}  // namespace
}  // namespace a4d
