// Pupil Player exports: the real export (a Pupil Invisible recording) counted sample by sample
// against counts made with awk and Python, its clock (seconds after the first scene frame), the
// camera — nominal with a warning, or from a JSON or .intrinsics file the user gives — and damaged
// files refused with the file and line, or skipped with the reason.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/camera_file.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/recording.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

bool has_warning(const Recording& r, const std::string& text) {
    for (const std::string& w : r.warnings())
        if (w.find(text) != std::string::npos) return true;
    return false;
}

// A small export in a temporary folder: world_timestamps.csv and gaze_positions.csv as given.
std::string write_export(const std::string& name, const std::string& gaze, const std::string& frames = "# timestamps [seconds],pts\n100.0,0\n100.04,1\n") {
    const std::string folder = test::temporary_folder(name);
    test::write_text_file(folder + "/world_timestamps.csv", frames);
    test::write_text_file(folder + "/gaze_positions.csv", gaze);
    return folder;
}

const std::string kGazeHeader = "gaze_timestamp,world_index,confidence,norm_pos_x,norm_pos_y\n";

TEST(PupilPlayerExport, TheRealExportIsCountedSampleBySample) {
    A4D_REQUIRE_DATA("pupil-player-export", folder);
    const std::unique_ptr<Recording> r = open_recording(folder);
    EXPECT_EQ(r->format(), RecordingFormat::pupil_player);
    EXPECT_STREQ(to_string(r->format()), "pupil_player");
    EXPECT_EQ(r->files().video, folder + "/world.mp4");
    EXPECT_TRUE(r->files().imu.empty());
    EXPECT_TRUE(r->files().events.empty());
    EXPECT_FALSE(r->duration_s().has_value()) << "an export has no metadata: the gaze span stands in";
    EXPECT_FALSE(r->imu_from_camera().has_value());
    EXPECT_EQ(r->read_imu([](const ImuSample&) { ADD_FAILURE(); }).samples, 0u);
    EXPECT_EQ(r->read_events([](const RecordingEvent&) { ADD_FAILURE(); }, {}).events, 0u);

    // No calibration in an export: the nominal Invisible camera, and a warning naming the way out.
    EXPECT_FALSE(r->camera_calibrated());
    EXPECT_EQ(r->camera().intrinsics.width, 1088u);
    EXPECT_EQ(r->camera().intrinsics.height, 1080u);
    EXPECT_EQ(r->camera().intrinsics.fx, 766.0);
    EXPECT_EQ(r->camera().intrinsics.fy, 766.0);
    EXPECT_EQ(r->camera().intrinsics.cx, 543.5);
    EXPECT_EQ(r->camera().intrinsics.cy, 539.5);
    EXPECT_TRUE(r->camera().distortion.empty());
    EXPECT_TRUE(has_warning(*r, "--camera FILE")) << "the warning names the option";
    EXPECT_TRUE(has_warning(*r, "world.intrinsics")) << "and the file that is missing";

    // Frames: `awk -F, 'NR>1' world_timestamps.csv | wc -l` = 58 rows (ffprobe -count_frames:
    // 58 in world.mp4); the first 65.300018, the second 65.324373, the last 67.200536 s.
    const std::vector<double> frames = r->frame_times();
    ASSERT_EQ(frames.size(), 58u);
    EXPECT_EQ(frames[0], 0.0);
    EXPECT_NEAR(frames[1], 65.324373 - 65.300018, 1e-12);
    EXPECT_NEAR(frames[57], 67.200536 - 65.300018, 1e-12);

    // Gaze: `awk -F, 'NR>1{n++; if($3>=0.6)v++} END{print n, v}' gaze_positions.csv` = 145 145
    // (every row's confidence is 1.0).
    std::vector<GazeSample> samples;
    const GazeReadStatistics stats = r->read_gaze([&](const GazeSample& s) { samples.push_back(s); });
    EXPECT_EQ(stats.lines, 145u);
    EXPECT_EQ(stats.samples, 145u);
    EXPECT_EQ(stats.valid, 145u);
    EXPECT_EQ(stats.empty, 0u);
    EXPECT_EQ(stats.malformed, 0u);
    ASSERT_EQ(samples.size(), 145u);
    // The first row: gaze_timestamp 65.30521819900001, norm_pos (0.5661120134241441,
    // 0.5405930978280526): 0.005200199 s after the first frame, pixel (615.4299, 495.6595).
    EXPECT_NEAR(samples[0].time, 0.005200199, 1e-9);
    EXPECT_NEAR(samples[0].pixel.x(), 615.4298706, 1e-6);
    EXPECT_NEAR(samples[0].pixel.y(), 495.6594544, 1e-6);
    EXPECT_TRUE(samples[0].valid);
    EXPECT_EQ(samples[0].source_line, 2u);
    // The last: 67.193250199 s Pupil time, 1.893232199 s here.
    EXPECT_NEAR(samples.back().time, 1.893232199, 1e-9);
    for (std::size_t i = 1; i < samples.size(); ++i) ASSERT_GE(samples[i].time, samples[i - 1].time) << i;
}

TEST(PupilPlayerExport, AGivenCameraFileIsTheCamera) {
    A4D_REQUIRE_DATA("pupil-player-export", folder);
    const std::string scratch = test::temporary_folder("pupil_player_camera");
    // Pupil Cloud's scene_camera.json shape: nested dist_coefs, 8 (rational) coefficients, no size.
    test::write_text_file(scratch + "/scene_camera.json", R"({"camera_matrix": [[758.45, 0.0, 553.2], [0.0, 758.1, 539.9], [0.0, 0.0, 1.0]],
        "dist_coefs": [[-0.13, 0.11, 0.0002, -0.0004, 0.002, 0.17, 0.05, 0.02]]})");
    const std::unique_ptr<Recording> r = open_recording(folder, {scratch + "/scene_camera.json"});
    EXPECT_TRUE(r->camera_calibrated());
    EXPECT_FALSE(has_warning(*r, "--camera")) << "no warning when the camera is given";
    EXPECT_EQ(r->camera().intrinsics.fx, 758.45);
    EXPECT_EQ(r->camera().intrinsics.fy, 758.1);
    EXPECT_EQ(r->camera().intrinsics.cx, 553.2);
    EXPECT_EQ(r->camera().intrinsics.cy, 539.9);
    EXPECT_EQ(r->camera().intrinsics.width, 1088u) << "no resolution in the file: the export's";
    EXPECT_EQ(r->camera().distortion, (std::vector<double>{-0.13, 0.11, 0.0002, -0.0004, 0.002, 0.17, 0.05, 0.02}));

    // Pupil Capture's msgpack .intrinsics, two resolutions: the export's is taken.
    const nlohmann::json radial = {{"cam_type", "radial"},
                                   {"camera_matrix", {{800.0, 0.0, 540.0}, {0.0, 801.0, 538.0}, {0.0, 0.0, 1.0}}},
                                   {"dist_coefs", {{-0.1, 0.05, 0.001, 0.002, -0.01}}},
                                   {"resolution", {1088, 1080}}};
    nlohmann::json other = radial;
    other["resolution"] = {1280, 720};
    other["camera_matrix"][0][0] = 999.0;
    const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack({{"version", 1}, {"(1280, 720)", other}, {"(1088, 1080)", radial}});
    std::ofstream(scratch + "/world.intrinsics", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    const std::unique_ptr<Recording> p = open_recording(folder, {scratch + "/world.intrinsics"});
    EXPECT_TRUE(p->camera_calibrated());
    EXPECT_EQ(p->camera().intrinsics.fx, 800.0);
    EXPECT_EQ(p->camera().intrinsics.fy, 801.0);
    EXPECT_EQ(p->camera().distortion, (std::vector<double>{-0.1, 0.05, 0.001, 0.002, -0.01}));

    // Copied into the export's folder, world.intrinsics is found without --camera.
    const std::string copy = test::temporary_folder("pupil_player_with_intrinsics");
    for (const char* name : {"world_timestamps.csv", "gaze_positions.csv"}) fs::copy_file(folder + "/" + name, copy + "/" + name);
    fs::copy_file(scratch + "/world.intrinsics", copy + "/world.intrinsics");
    EXPECT_TRUE(open_recording(copy)->camera_calibrated());

    // The written JSON form reads back exactly (with its size).
    CalibratedCamera camera;
    camera.intrinsics = {512.25, 511.75, 239.5, 134.5, 0.125, 480, 270};
    camera.distortion = {-0.05, 0.01, 0.0003, -0.0002, 0.001};
    write_camera_json(camera, scratch + "/written.json");
    const CalibratedCamera back = read_camera_file(scratch + "/written.json", 1, 1);
    EXPECT_EQ(back.intrinsics.fx, 512.25);
    EXPECT_EQ(back.intrinsics.skew, 0.125);
    EXPECT_EQ(back.intrinsics.width, 480u);
    EXPECT_EQ(back.intrinsics.height, 270u);
    EXPECT_EQ(back.distortion, camera.distortion);

    // A given file overrides another format's calibration too (here a Pupil Cloud export's).
    A4D_REQUIRE_DATA("pupil-cloud-export", cloud);
    const std::unique_ptr<Recording> c = open_recording(cloud, {scratch + "/written.json"});
    EXPECT_EQ(c->camera().intrinsics.fx, 512.25);
}

TEST(PupilPlayerExport, BadCameraFilesAreRefusedWithTheirName) {
    A4D_REQUIRE_DATA("pupil-player-export", folder);
    const std::string scratch = test::temporary_folder("pupil_player_bad_camera");
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/missing.json"}); }).find(scratch + "/missing.json: no such camera calibration file"),
              std::string::npos);
    test::write_text_file(scratch + "/four.json", R"({"camera_matrix": [[1, 0, 0], [0, 1, 0]], "dist_coefs": []})");
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/four.json"}); }).find("four.json: \"camera_matrix\" must be a 3x3 nested list"),
              std::string::npos);
    test::write_text_file(scratch + "/three.json", R"({"camera_matrix": [[700, 0, 540], [0, 700, 540], [0, 0, 1]], "dist_coefs": [[0.1, 0.2, 0.3]]})");
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/three.json"}); }).find("three.json: \"dist_coefs\" must hold 4, 5 or 8"),
              std::string::npos);
    test::write_text_file(scratch + "/broken.json", "{\"camera_matrix\": ");
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/broken.json"}); }).find("broken.json: not valid JSON"), std::string::npos);
    test::write_text_file(scratch + "/not.intrinsics", "{}");
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/not.intrinsics"}); }).find("not.intrinsics: not a Pupil .intrinsics file"),
              std::string::npos);
    const nlohmann::json fisheye = {{"cam_type", "fisheye"}, {"camera_matrix", {{1.0, 0.0, 1.0}, {0.0, 1.0, 1.0}, {0.0, 0.0, 1.0}}}, {"dist_coefs", {{0.0, 0.0, 0.0, 0.0}}}};
    const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack({{"version", 1}, {"(1088, 1080)", fisheye}});
    std::ofstream(scratch + "/fisheye.intrinsics", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/fisheye.intrinsics"}); }).find("only \"radial\""), std::string::npos);
    const std::vector<std::uint8_t> other = nlohmann::json::to_msgpack({{"version", 1}, {"(640, 480)", fisheye}, {"(1280, 720)", fisheye}});
    std::ofstream(scratch + "/other.intrinsics", std::ios::binary).write(reinterpret_cast<const char*>(other.data()), std::streamsize(other.size()));
    EXPECT_NE(test::error_message([&] { open_recording(folder, {scratch + "/other.intrinsics"}); }).find("no calibration for (1088, 1080) (it has (1280, 720), (640, 480))"),
              std::string::npos);
}

TEST(PupilPlayerExport, DamagedFilesAreRefusedWithFileAndLineOrSkipped) {
    // A missing column is always an error, naming the column and the ones there are.
    std::string folder = write_export("pupil_player_no_column", "gaze_timestamp,world_index,confidence,norm_pos_x\n100.01,0,1.0,0.5\n");
    std::unique_ptr<Recording> r = open_recording(folder);
    EXPECT_NE(test::error_message([&] { r->read_gaze([](const GazeSample&) {}); }).find("gaze_positions.csv: no column 'norm_pos_y'"), std::string::npos);
    EXPECT_NE(test::error_message([&] { r->read_gaze([](const GazeSample&) {}, [](const std::string&) {}); }).find("no column 'norm_pos_y'"),
              std::string::npos);

    // A cell that is no number: file:line without a handler; with one, a malformed sample in its
    // place (at the previous sample's time) and the rest read — every row one sample.
    folder = write_export("pupil_player_bad_cell", kGazeHeader + "100.01,0,1.0,0.5,0.25\n100.02,0,x,0.5,0.5\n100.03,0,0.59,0.5,0.5\n100.04,1,0.6,1.0,0.0\n");
    r = open_recording(folder);
    EXPECT_NE(test::error_message([&] { r->read_gaze([](const GazeSample&) {}); }).find(folder + "/gaze_positions.csv:3: column 'confidence' holds 'x', not a number"),
              std::string::npos);
    std::vector<GazeSample> samples;
    std::vector<std::string> reports;
    const GazeReadStatistics stats =
        r->read_gaze([&](const GazeSample& s) { samples.push_back(s); }, [&](const std::string& m) { reports.push_back(m); });
    EXPECT_EQ(stats.samples, 4u);
    EXPECT_EQ(stats.malformed, 1u);
    EXPECT_EQ(stats.valid, 2u) << "confidence 0.59 is under Pupil's 0.6; 0.6 is not";
    ASSERT_EQ(samples.size(), 4u);
    ASSERT_EQ(reports.size(), 1u);
    EXPECT_NE(reports[0].find("gaze_positions.csv:3:"), std::string::npos);
    EXPECT_TRUE(samples[1].malformed);
    EXPECT_EQ(samples[1].time, samples[0].time) << "a malformed line takes the previous sample's time";
    EXPECT_FALSE(samples[2].valid);
    // Times after the first frame (100.0 s); norm_pos y up on the nominal 1088×1080 image.
    EXPECT_NEAR(samples[0].time, 0.01, 1e-12);
    EXPECT_NEAR(samples[0].pixel.x(), 0.5 * 1088 - 0.5, 1e-12);
    EXPECT_NEAR(samples[0].pixel.y(), 0.75 * 1080 - 0.5, 1e-12);
    EXPECT_NEAR(samples[3].pixel.x(), 1087.5, 1e-12) << "the right edge";
    EXPECT_NEAR(samples[3].pixel.y(), 1079.5, 1e-12) << "norm_pos y 0 is the bottom edge";

    // A short row: file and line.
    folder = write_export("pupil_player_short_row", kGazeHeader + "100.01,0,1.0\n");
    r = open_recording(folder);
    EXPECT_NE(test::error_message([&] { r->read_gaze([](const GazeSample&) {}); }).find("gaze_positions.csv:2: has 3 fields, the header 5"),
              std::string::npos);

    // world_timestamps.csv: missing, empty, or with a bad time.
    folder = write_export("pupil_player_no_frames", kGazeHeader, "# timestamps [seconds],pts\n");
    EXPECT_NE(test::error_message([&] { open_recording(folder); }).find("world_timestamps.csv: no frames"), std::string::npos);
    fs::remove(folder + "/world_timestamps.csv");
    EXPECT_NE(test::error_message([&] { open_recording(folder); }).find("no world_timestamps.csv"), std::string::npos);
    folder = write_export("pupil_player_bad_frame", kGazeHeader, "# timestamps [seconds],pts\n100.0,0\nsoon,1\n");
    r = open_recording(folder);
    EXPECT_NE(test::error_message([&] { r->frame_times(); }).find("world_timestamps.csv:3: column '# timestamps [seconds]' holds 'soon', not a number"),
              std::string::npos);
    // The older header, without "# ".
    folder = write_export("pupil_player_older_header", kGazeHeader, "timestamps [seconds]\n5.5\n5.6\n");
    EXPECT_NEAR(open_recording(folder)->frame_times().back(), 0.1, 1e-12);
    EXPECT_TRUE(open_recording(folder)->files().video.empty());
}

}  // namespace
}  // namespace a4d
