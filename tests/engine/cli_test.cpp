// The a4d command line as a user runs it, with the validation layer on (A4D_VALIDATION=1):
// info, render, bench, and bad input that must end in a clear error, never a crash.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.hpp"

namespace a4d {
namespace {

struct CliRun {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

CliRun run_a4d(const std::string& arguments) {
    const std::string command = "A4D_VALIDATION=1 '" A4D_CLI "' " + arguments + " 2>&1";
    CliRun result;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
    const int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

// Every program run with A4D_VALIDATION=1 ends with "[validation] N errors, M warnings".
void expect_validation_clean(const CliRun& r) {
    EXPECT_NE(r.output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("[vulkan validation]"), std::string::npos) << r.output;
}

// The JSON part of an output: from the first line that opens a JSON value to the last that closes it.
// The JSON document in a command's output: from a line that starts with `open` to the last
// `close` that makes it whole. The validation layer's "[validation] …" line may come before or
// after it (stderr and a piped stdout reach the pipe in either order).
nlohmann::json json_of(const std::string& output, char open, char close) {
    for (std::size_t begin = output.find(open); begin != std::string::npos; begin = output.find(open, begin + 1)) {
        if (begin > 0 && output[begin - 1] != '\n') continue;
        for (std::size_t end = output.rfind(close); end != std::string::npos && end > begin; end = output.rfind(close, end - 1)) {
            const std::string candidate = output.substr(begin, end - begin + 1);
            if (nlohmann::json::accept(candidate)) return nlohmann::json::parse(candidate);
        }
    }
    throw std::runtime_error("no JSON document in the output:\n" + output);
}

TEST(Cli, InfoJsonNamesTheDevice) {
    const CliRun r = run_a4d("info --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json info = json_of(r.output, '{', '}');
    for (const char* key : {"deviceName", "driverName", "apiVersion", "deviceType"}) EXPECT_TRUE(info.contains(key)) << key;
    EXPECT_FALSE(info["deviceName"].get<std::string>().empty());
    expect_validation_clean(r);
}

TEST(Cli, RenderWritesEveryPicture) {
    const std::string out = test::temporary_folder("cli_render");
    const CliRun r = run_a4d("render --map demo --pose \"0.6 1.6 0.6 0 0 0 1\" --intrinsics \"400 400 159.5 119.5\" --size 320x240 --out " + out +
                             " --trace " + out + "/trace.json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // What each picture shows, not only that it exists: from inside the demo room every pixel
    // sees the map (object 0, category map), its texture varies, and so do texels, triangles and
    // depths.
    std::map<std::string, cv::Mat> pictures;
    for (const char* name : {"colour.png", "texel_id.png", "object_id.png", "primitive_id.png", "category.png", "depth.png"}) {
        pictures[name] = cv::imread(out + "/" + name, cv::IMREAD_COLOR);
        ASSERT_FALSE(pictures[name].empty()) << name << " is not a PNG OpenCV reads";
        EXPECT_EQ(pictures[name].cols, 320) << name;
        EXPECT_EQ(pictures[name].rows, 240) << name;
    }
    const auto distinct_colours = [](const cv::Mat& image) {
        std::set<std::uint32_t> colours;
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x) {
                const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
                colours.insert(std::uint32_t(c[0]) | std::uint32_t(c[1]) << 8 | std::uint32_t(c[2]) << 16);
            }
        return colours.size();
    };
    EXPECT_NE(r.output.find("100.0% of pixels hit the map"), std::string::npos) << r.output;
    // Category: the map's colour (90, 160, 90 in RGB) everywhere.
    cv::Mat map_coloured;
    cv::inRange(pictures["category.png"], cv::Scalar(90, 160, 90), cv::Scalar(90, 160, 90), map_coloured);
    EXPECT_EQ(cv::countNonZero(map_coloured), 320 * 240);
    EXPECT_EQ(distinct_colours(pictures["object_id.png"]), 1u) << "one object, the map";
    EXPECT_GT(distinct_colours(pictures["texel_id.png"]), 1000u);
    EXPECT_GT(distinct_colours(pictures["primitive_id.png"]), 10u);
    cv::Mat grey;
    cv::cvtColor(pictures["colour.png"], grey, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, deviation;
    cv::meanStdDev(grey, mean, deviation);
    EXPECT_GT(deviation[0], 10.0) << "the room's textures, not a flat image";
    double nearest = 0, farthest = 0;
    cv::cvtColor(pictures["depth.png"], grey, cv::COLOR_BGR2GRAY);
    cv::minMaxLoc(grey, &farthest, &nearest);
    EXPECT_EQ(nearest, 255.0) << "inverse depth: 255 at the nearest point";
    EXPECT_EQ(farthest, 32.0) << "… and 32 at the farthest";
    std::ifstream trace_file(out + "/trace.json");
    const nlohmann::json trace = nlohmann::json::parse(trace_file);
    std::set<std::string> names;
    for (const auto& event : trace["traceEvents"]) names.insert(event["name"].get<std::string>());
    EXPECT_TRUE(names.count("id_pass") && names.count("load map") && names.count("write PNGs")) << trace.dump();
    expect_validation_clean(r);
}

TEST(Cli, BadInputEndsInAClearError) {
    const std::string out = test::temporary_folder("cli_bad");
    CliRun r = run_a4d("render --map /nonexistent/map.glb --pose \"0 0 0 0 0 0 1\" --intrinsics \"400 400 160 120\" --out " + out);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/map.glb"), std::string::npos) << r.output;
    r = run_a4d("render --map demo --pose \"0 0 0\" --intrinsics \"400 400 160 120\" --out " + out);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("tx ty tz qx qy qz qw"), std::string::npos) << r.output;
    r = run_a4d("render --map demo --pose \"0 0 0 0 0 0 1\" --intrinsics \"400 400 160 120\" --size big --out " + out);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("640x480"), std::string::npos) << r.output;
    r = run_a4d("render --map demo --pose \"0 0 0 0 0 0 1\" --intrinsics \"400 400 160 120\" --near 0 --out " + out);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("near plane"), std::string::npos) << r.output;
    r = run_a4d("bench no_such_stage");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("no_such_stage"), std::string::npos) << r.output;
}

// The harness itself, on small cases (timing is never asserted: machines here are noisy).
// `a4d tags` on a real multi-tag image with its camera matrix (test_info.yaml), and on bad input.
TEST(Cli, TagsPrintsEveryTagWithItsPose) {
    A4D_REQUIRE_DATA("apriltag-duckietown/test_image_multiple_01.png", image);
    const CliRun r = run_a4d("tags --image '" + image + "' --intrinsics \"338.563 338.939 336.455 230.487\" --tag-size 0.065 --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json tags = json_of(r.output, '[', ']');
    ASSERT_EQ(tags.size(), 6u) << r.output;
    for (const auto& tag : tags) {
        EXPECT_EQ(tag["family"], "tag36h11");
        EXPECT_EQ(tag["corners_px"].size(), 4u);
        EXPECT_GT(tag["translation_m"][2].get<double>(), 0.1);
        const auto& q = tag["quaternion_xyzw"];
        EXPECT_NEAR(std::hypot(std::hypot(q[0].get<double>(), q[1].get<double>()), std::hypot(q[2].get<double>(), q[3].get<double>())), 1.0, 1e-9);
    }
    CliRun bad = run_a4d("tags --image /nonexistent.png --intrinsics \"300 300 320 240\" --tag-size 0.065");
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.output.find("/nonexistent.png: no such image file"), std::string::npos) << bad.output;
    bad = run_a4d("tags --image '" + image + "' --intrinsics \"300 300 320 240\" --tag-size 0.065 --family tag99");
    EXPECT_NE(bad.output.find("unknown AprilTag family 'tag99' (known: tag36h11"), std::string::npos) << bad.output;
    bad = run_a4d("tags --image '" + image + "' --intrinsics \"300 300 320 240\" --tag-size -1");
    EXPECT_NE(bad.output.find("--tag-size must be"), std::string::npos) << bad.output;
    bad = run_a4d("tags --image '" + image + "' --intrinsics \"300 300 320 240\" --tag-size 0.065 --distortion \"0.1 0.2\"");
    EXPECT_NE(bad.output.find("distortion must be 4, 5 or 8"), std::string::npos) << bad.output;
}

// `a4d inspect` on the real Tobii and Pupil data: the keys a user scripts against, with the counts.
TEST(Cli, InspectSaysWhatARecordingHolds) {
    A4D_REQUIRE_DATA("tobii-g3-real", tobii);
    A4D_REQUIRE_DATA("pupil-cloud-export", pupil);
    CliRun r = run_a4d("inspect '" + tobii + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json j = json_of(r.output, '{', '}');
    EXPECT_EQ(j["format"], "tobii_g3");
    EXPECT_EQ(j["gaze_samples"], 6547);
    EXPECT_EQ(j["valid_gaze_samples"], 6135);
    EXPECT_EQ(j["imu_samples"], 7476);
    EXPECT_EQ(j["frames"], 0);  // this folder has no video
    EXPECT_NEAR(j["duration_s"].get<double>(), 65.5786, 1e-3);
    EXPECT_FALSE(j["camera"]["calibrated"].get<bool>());
    EXPECT_FALSE(j["warnings"].empty());
    r = run_a4d("inspect '" + pupil + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    j = json_of(r.output, '{', '}');
    EXPECT_EQ(j["format"], "pupil_cloud");
    EXPECT_EQ(j["frames"], 3617);
    EXPECT_EQ(j["gaze_samples"], 23958);
    EXPECT_EQ(j["valid_gaze_samples"], 19490);
    EXPECT_EQ(j["imu_samples"], 0);
    EXPECT_NEAR(j["duration_s"].get<double>(), 121.747, 1e-9);
    EXPECT_EQ(j["camera"]["model"], "opencv_rational_8");
    r = run_a4d("inspect /nonexistent");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("a4d: error: /nonexistent: not a folder"), std::string::npos) << r.output;
    r = run_a4d("inspect '" + tobii + "'");
    EXPECT_NE(r.output.find("6547: 6135 valid (788 from one eye only), 412 empty"), std::string::npos) << r.output;
}

// The real Tobii Pro Glasses 2 segment: the counts made with zcat | grep and Python (1424 "gp"
// lines, 93 of them with "s" not 0; 2683 gyroscope samples within the accelerometer's span),
// segment.json's length, the nominal camera, and the missing video said.
TEST(Cli, InspectReadsATobiiG2Segment) {
    A4D_REQUIRE_DATA("tobii-g2-real", g2);
    CliRun r = run_a4d("inspect '" + g2 + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json j = json_of(r.output, '{', '}');
    EXPECT_EQ(j["format"], "tobii_g2");
    EXPECT_EQ(j["gaze_samples"], 1424);
    EXPECT_EQ(j["valid_gaze_samples"], 1331);
    EXPECT_EQ(j["empty_gaze_samples"], 93);
    EXPECT_EQ(j["imu_samples"], 2683);
    EXPECT_EQ(j["frames"], 0);  // no fullstream.mp4
    EXPECT_NEAR(j["duration_s"].get<double>(), 28.494205, 1e-9);
    EXPECT_EQ(j["duration_source"], "metadata");
    EXPECT_NEAR(j["gaze_rate_hz"].get<double>(), 1423 / 28.723466, 1e-6);
    EXPECT_EQ(j["camera"]["model"], "pinhole");
    EXPECT_FALSE(j["camera"]["calibrated"].get<bool>());
    EXPECT_EQ(j["camera"]["width"], 1920);
    EXPECT_EQ(j["camera"]["height"], 1080);
    EXPECT_EQ(j["camera"]["fx"], 1130.0);
    EXPECT_EQ(j["camera"]["cx"], 959.5);
    EXPECT_EQ(j["files"]["gaze"], g2 + "/livedata.json.gz");
    EXPECT_EQ(j["files"]["video"], "");
    const std::string warnings = j["warnings"].dump();
    EXPECT_NE(warnings.find("fullstream.mp4 missing"), std::string::npos) << warnings;
    EXPECT_NE(warnings.find("nominal 1920x1080"), std::string::npos) << warnings;
    r = run_a4d("inspect '" + g2 + "'");
    EXPECT_NE(r.output.find("1424: 1331 valid"), std::string::npos) << r.output;
}

// `a4d inspect` on the real Pupil Player export: the keys counted from its files —
//   awk -F, 'NR>1' world_timestamps.csv | wc -l                            → 58 frames
//   awk -F, 'NR>1{n++; if($3>=0.6)v++} END{print n, v}' gaze_positions.csv → 145 145
//   python3: max - min of gaze_timestamp                                  → 1.888032 s
// (no metadata: the duration is the gaze span), and the nominal pinhole camera until --camera.
TEST(Cli, InspectReadsAPupilPlayerExport) {
    A4D_REQUIRE_DATA("pupil-player-export", folder);
    CliRun r = run_a4d("inspect '" + folder + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    nlohmann::json j = json_of(r.output, '{', '}');
    EXPECT_EQ(j["format"], "pupil_player");
    EXPECT_EQ(j["frames"], 58);
    EXPECT_EQ(j["gaze_samples"], 145);
    EXPECT_EQ(j["valid_gaze_samples"], 145);
    EXPECT_EQ(j["empty_gaze_samples"], 0);
    EXPECT_EQ(j["imu_samples"], 0);
    EXPECT_EQ(j["duration_source"], "gaze_span");
    EXPECT_NEAR(j["duration_s"].get<double>(), 1.888032, 1e-9);
    EXPECT_NEAR(j["frame_rate_hz"].get<double>(), 57 / (67.200536 - 65.300018), 1e-6);
    EXPECT_EQ(j["camera"]["model"], "pinhole");
    EXPECT_FALSE(j["camera"]["calibrated"].get<bool>());
    EXPECT_EQ(j["camera"]["width"], 1088);
    EXPECT_EQ(j["camera"]["fx"], 766.0);
    EXPECT_NE(j["warnings"].dump().find("--camera FILE"), std::string::npos) << j.dump(2);
    const std::string camera = test::temporary_folder("inspect_pupil_player") + "/scene_camera.json";
    test::write_text_file(camera, R"({"camera_matrix": [[758.45, 0, 553.2], [0, 758.1, 539.9], [0, 0, 1]],
        "dist_coefs": [[-0.13, 0.11, 0.0002, -0.0004, 0.002, 0.17, 0.05, 0.02]]})");
    r = run_a4d("inspect '" + folder + "' --camera '" + camera + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    j = json_of(r.output, '{', '}');
    EXPECT_EQ(j["camera"]["model"], "opencv_rational_8");
    EXPECT_TRUE(j["camera"]["calibrated"].get<bool>());
    EXPECT_EQ(j["camera"]["fx"], 758.45);
}

// `a4d inspect` on the real Neon native recording: counted with Python's struct module from the
// .raw/.time pairs (1788 gaze records, 100 of them in the two blinks; 969 IMU records; 292 scene
// frame times over 9.682762 s), info.json's duration, calibration.bin's camera.
TEST(Cli, InspectReadsANeonNativeRecording) {
    A4D_REQUIRE_DATA("pupil-neon-native", folder);
    const CliRun r = run_a4d("inspect '" + folder + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json j = json_of(r.output, '{', '}');
    EXPECT_EQ(j["format"], "neon_native");
    EXPECT_EQ(j["gaze_samples"], 1788);
    EXPECT_EQ(j["valid_gaze_samples"], 1688);
    EXPECT_EQ(j["empty_gaze_samples"], 100);
    EXPECT_EQ(j["imu_samples"], 969);
    EXPECT_EQ(j["frames"], 292);
    EXPECT_NEAR(j["frame_rate_hz"].get<double>(), 291 / (11.149680534 - 1.466918534), 1e-6);
    EXPECT_NEAR(j["duration_s"].get<double>(), 12.443, 1e-9);
    EXPECT_EQ(j["duration_source"], "metadata");
    EXPECT_EQ(j["camera"]["model"], "opencv_rational_8");
    EXPECT_TRUE(j["camera"]["calibrated"].get<bool>());
    EXPECT_EQ(j["camera"]["width"], 1600);
    EXPECT_DOUBLE_EQ(j["camera"]["fx"].get<double>(), 888.4111324478924);
}

// `a4d process` reads its options from a --config file; the command line wins over it; a missing
// recording, or a run with no first pose, is refused with the reason.
TEST(Cli, ProcessTakesItsOptionsFromAConfigFile) {
    const std::string folder = test::temporary_folder("process_config");
    test::write_text_file(folder + "/process.json", "{\"recording\": \"" + folder + "/no_such_recording\", \"map\": \"demo\", \"out\": \"" +
                                                        folder + "/out\", \"tracking-width\": 320, \"no-imu\": true}");
    CliRun r = run_a4d("process --config '" + folder + "/process.json' --initial-pose \"0 0 0 0 0 0 1\"");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find(folder + "/no_such_recording: not a folder"), std::string::npos) << r.output;
    r = run_a4d("process --config '" + folder + "/process.json' --recording /elsewhere --initial-pose \"0 0 0 0 0 0 1\"");
    EXPECT_NE(r.output.find("/elsewhere: not a folder"), std::string::npos) << r.output;
    r = run_a4d("process --config '" + folder + "/missing.json'");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("missing.json: cannot open the config file"), std::string::npos) << r.output;
    test::write_text_file(folder + "/typo.json", "{\"traking-width\": 320}");
    r = run_a4d("process --config '" + folder + "/typo.json'");
    EXPECT_NE(r.output.find("typo.json: unknown option \"traking-width\""), std::string::npos) << r.output;
    r = run_a4d("process --map demo --out '" + folder + "/out'");
    EXPECT_NE(r.output.find("--recording is required"), std::string::npos) << r.output;
}

TEST(Cli, BenchRenderReportsItsRecords) {
    const CliRun r = run_a4d("bench render --json --quick --iterations 1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json records = json_of(r.output, '[', ']');
    ASSERT_TRUE(records.is_array());
    std::set<std::string> seen;
    for (const auto& record : records) {
        for (const char* key : {"stage", "case", "metric", "value", "unit"}) ASSERT_TRUE(record.contains(key)) << record.dump();
        EXPECT_EQ(record["stage"], "render");
        // Every figure positive, but a count of clusters culled, which a room seen from inside has none of.
        if (record["unit"] == "clusters") {
            EXPECT_GE(record["value"].get<double>(), 0.0) << record.dump();
        } else {
            EXPECT_GT(record["value"].get<double>(), 0.0) << record.dump();
        }
        seen.insert(record["case"].get<std::string>() + "/" + record["metric"].get<std::string>());
    }
    for (const char* expected : {"bundled_640x480/gpu_ms", "bundled_640x480/wall_ms", "bundled_640x480/speedup_vs_embree",
                                 "tri_10k_640x480/wall_ms"}) {
        EXPECT_TRUE(seen.count(expected)) << expected;
    }
    expect_validation_clean(r);
}

TEST(Cli, BenchGazeAndNidReportTheirRecords) {
    for (const char* stage : {"gaze", "nid"}) {
        const CliRun r = run_a4d(std::string("bench ") + stage + " --json --quick --iterations 1");
        ASSERT_EQ(r.exit_code, 0) << r.output;
        const nlohmann::json records = json_of(r.output, '[', ']');
        ASSERT_FALSE(records.empty()) << stage;
        for (const auto& record : records) {
            EXPECT_EQ(record["stage"], stage);
            EXPECT_GT(record["value"].get<double>(), 0.0) << record.dump();
        }
        expect_validation_clean(r);
    }
}

TEST(Cli, BenchImuReportsItsRecords) {
    const CliRun r = run_a4d("bench imu --json --quick --iterations 1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json records = json_of(r.output, '[', ']');
    std::set<std::string> metrics;
    for (const auto& record : records) {
        EXPECT_EQ(record["stage"], "imu");
        EXPECT_EQ(record["case"], "default");
        EXPECT_GT(record["value"].get<double>(), 0.0) << record.dump();
        metrics.insert(record["metric"].get<std::string>());
    }
    for (const char* metric : {"propagations_per_s", "updates_per_s", "dense_propagations_per_s", "speedup_vs_dense"}) {
        EXPECT_TRUE(metrics.count(metric)) << metric;
    }
}

// The whole job's bench on its quick case (2 s at 640×360): every record of every case, the
// frames tracked, the trajectory near the truth (the field case needs full size: not here).
TEST(Cli, BenchProcessQuickReportsEveryCase) {
    const CliRun r = run_a4d("bench process --json --quick");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // Each run's device reports its validation count on a line of its own before the records.
    std::string records_text;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("[validation]", 0) != 0) records_text += line + "\n";
    const nlohmann::json records = json_of(records_text, '[', ']');
    std::map<std::string, std::map<std::string, double>> by_case;
    for (const auto& record : records) {
        EXPECT_EQ(record["stage"], "process");
        by_case[record["case"].get<std::string>()][record["metric"].get<std::string>()] = record["value"].get<double>();
    }
    ASSERT_TRUE(by_case.count("640x360_2s_track320")) << r.output;
    for (const auto& [name, metrics] : by_case) {
        for (const char* metric :
             {"real_time_factor", "wall_s", "track_ms_per_frame", "evaluations_per_frame", "attention_outputs_s", "overlay_video_s", "peak_rss_mb"})
            EXPECT_GT(metrics.count(metric) ? metrics.at(metric) : 0.0, 0.0) << name << " " << metric;
        EXPECT_EQ(metrics.at("tracked_share"), 1.0) << name;
        EXPECT_LT(metrics.at("trajectory_max_error_mm"), 20.0) << name;
    }
    expect_validation_clean(r);
}

}  // namespace
}  // namespace a4d
