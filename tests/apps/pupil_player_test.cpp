// `a4d process` on Pupil Player exports, end to end: the real export runs through (the demo map is
// not the place it was recorded, so it is not expected to track) with every gaze sample a row and
// every frame at its world_timestamps.csv time, its report.html opening in Chromium with the real
// footage's overlay; a synthetic Tobii recording rewritten as a Pupil
// Player export (the same video, the same gaze, its calibration given with --camera) gives the
// same trajectory and the same hits as the original; damaged exports end in a clear error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/core/json_file.hpp"
#include "attention4d/pipeline/pupil_player_export.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

// A column of a CSV file, as text (rows in file order).
std::vector<std::string> column_of(const std::string& path, const std::string& name) {
    CsvRows rows(path);
    const std::size_t column = rows.column(name);
    std::vector<std::string> values, fields;
    while (rows.next(fields)) values.push_back(fields[column]);
    return values;
}

TEST(PupilPlayerProcess, TheRealExportRunsThroughWithEveryRowAndFrameTime) {
    A4D_REQUIRE_DATA("pupil-player-export", folder);
    const std::string out = test::temporary_folder("pupil_player_real_out");
    std::string output;
    // The demo room is not the place this was filmed in: every frame is lost. The feature
    // baseline says so in a few milliseconds a frame, where C*'s recovery search would spend
    // seconds on each, and so would the map-wide search after the loss; what is checked here is
    // the reading, not the tracking.
    const int status = test::run_a4d("process --recording '" + folder +
                                         "' --map demo --initial-pose \"0 1.6 0 0 0 0 1\" --no-imu --localizer features --no-map-search --quiet --out '" +
                                         out + "'",
                                     output);
    ASSERT_EQ(status, 0) << output;
    EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
    // The books: 145 gaze rows in gaze_positions.csv (awk -F, 'NR>1' | wc -l), each one row.
    const nlohmann::json summary = read_json_file(out + "/summary.json", "summary");
    EXPECT_TRUE(summary["accounted"].get<bool>()) << summary.dump(2);
    EXPECT_EQ(summary["gaze_samples"], 145);
    EXPECT_EQ(summary["gaze_rows"], 145);
    EXPECT_EQ(summary["frames"], 58);
    EXPECT_EQ(column_of(out + "/gaze_hits.csv", "time_s").size(), 145u);
    // The nominal camera is said in the run's notes.
    EXPECT_NE(summary.dump().find("--camera FILE"), std::string::npos) << summary.dump(2);
    // Every frame at its world_timestamps.csv time, after the first (65.300018 s).
    const std::vector<std::string> pupil_times = column_of(folder + "/world_timestamps.csv", "# timestamps [seconds]");
    const std::vector<std::string> tracked_times = column_of(out + "/tracking.csv", "time_s");
    ASSERT_EQ(pupil_times.size(), 58u);
    ASSERT_EQ(tracked_times.size(), 58u);
    for (std::size_t i = 0; i < pupil_times.size(); ++i) {
        EXPECT_NEAR(std::stod(tracked_times[i]), std::stod(pupil_times[i]) - 65.300018, 1e-6) << "frame " << i;
    }
    // overlay.mp4: one frame per scene frame.
    cv::VideoCapture overlay(out + "/overlay.mp4", cv::CAP_FFMPEG);
    ASSERT_TRUE(overlay.isOpened());
    int frames = 0;
    for (cv::Mat frame; overlay.read(frame);) ++frames;
    EXPECT_EQ(frames, 58);
    // report.html of real footage in Chromium: the real camera's overlay plays and seeks, no
    // frustum anywhere (no frame tracked), no hit to click.
    std::string browser;
    EXPECT_EQ(test::check_report_in_browser(out, browser), 0) << browser;
    EXPECT_NE(browser.find("no frustum (no frame was tracked)"), std::string::npos) << browser;
    EXPECT_NE(browser.find("video at "), std::string::npos) << browser;
}

TEST(PupilPlayerProcess, DamagedExportsEndInAClearError) {
    A4D_REQUIRE_DATA("pupil-player-export", folder);
    const std::string copy = test::temporary_folder("pupil_player_short_frames");
    fs::copy_file(folder + "/world.mp4", copy + "/world.mp4");
    fs::copy_file(folder + "/gaze_positions.csv", copy + "/gaze_positions.csv");
    // world_timestamps.csv cut to 30 of its 58 rows: the 31st frame has no time.
    std::ifstream in(folder + "/world_timestamps.csv");
    std::ofstream cut(copy + "/world_timestamps.csv");
    std::string line;
    for (int i = 0; i <= 30 && std::getline(in, line); ++i) cut << line << "\n";
    cut.close();
    // The feature baseline: the 30 frames before the damage are lost quickly (see above).
    const std::string arguments =
        "process --recording '" + copy + "' --map demo --initial-pose \"0 1.6 0 0 0 0 1\" --no-imu --localizer features --no-map-search --quiet --no-overlay";
    std::string output;
    EXPECT_EQ(test::run_a4d(arguments + " --out '" + copy + "/out'", output), 1) << output;
    EXPECT_NE(output.find(copy + "/world_timestamps.csv: fewer rows than the video has frames"), std::string::npos) << output;
    // A camera file that is not there: named, before anything is done.
    output.clear();
    EXPECT_EQ(test::run_a4d("process --recording '" + folder + "' --camera '" + copy + "/absent.json' --map demo --initial-pose \"0 1.6 0 0 0 0 1\" --quiet --out '" +
                                copy + "/out2'",
                            output),
              1)
        << output;
    EXPECT_NE(output.find(copy + "/absent.json: no such camera calibration file"), std::string::npos) << output;
    output.clear();
    EXPECT_EQ(test::run_a4d("inspect '" + folder + "' --camera '" + copy + "/absent.json'", output), 1) << output;
    EXPECT_NE(output.find(copy + "/absent.json: no such camera calibration file"), std::string::npos) << output;
}

// The same recording through both readers: a4d synth's Tobii folder, and that folder rewritten as
// a Pupil Player export. Same video, same calibration (--camera), same gaze: the same run.
TEST(PupilPlayerProcess, ASyntheticExportGivesTheSameRunAsItsTobiiOriginal) {
    const std::string tobii = test::temporary_folder("pupil_player_synth_tobii");
    std::string output;
    // Sharp frames (one render a frame): the layout is under test, not the picture.
    ASSERT_EQ(test::run_a4d("synth --scenario static-walk --size 480x270 --duration 2 --motion-blur 0 --out '" + tobii + "'", output), 0) << output;
    const std::string player = test::temporary_folder("pupil_player_synth_export");
    write_pupil_player_export(tobii, player);
    for (const char* name : {"world.mp4", "world_timestamps.csv", "gaze_positions.csv", "camera.json"}) EXPECT_TRUE(fs::exists(player + "/" + name)) << name;

    std::string pose;
    std::getline(std::ifstream(tobii + "/truth/initial_pose.txt"), pose);
    const std::string common = " --map '" + tobii + "/map.glb' --initial-pose \"" + pose + "\" --no-imu --quiet --no-overlay";
    const std::string tobii_out = test::temporary_folder("pupil_player_synth_tobii_out");
    const std::string player_out = test::temporary_folder("pupil_player_synth_export_out");
    output.clear();
    ASSERT_EQ(test::run_a4d("process --recording '" + tobii + "'" + common + " --out '" + tobii_out + "'", output), 0) << output;
    output.clear();
    ASSERT_EQ(test::run_a4d("process --recording '" + player + "' --camera '" + player + "/camera.json'" + common + " --out '" + player_out + "'", output), 0)
        << output;
    const nlohmann::json summary = read_json_file(player_out + "/summary.json", "summary");
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["settings"]["camera_file"], player + "/camera.json");

    // The trajectory: every tracked frame at the same time, within 1 mm and 0.01°.
    const Trajectory a = read_tum(tobii_out + "/trajectory.tum"), b = read_tum(player_out + "/trajectory.tum");
    ASSERT_GT(a.size(), 40u) << "2 s at 25 fps, tracked";
    ASSERT_EQ(a.size(), b.size());
    double worst_m = 0, worst_deg = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_NEAR(a[i].time, b[i].time, 1e-9) << i;
        worst_m = std::max(worst_m, (a[i].pose.translation() - b[i].pose.translation()).norm());
        worst_deg = std::max(worst_deg, Eigen::AngleAxisd(a[i].pose.linear().transpose() * b[i].pose.linear()).angle() * 180 / M_PI);
    }
    // The hits: row for row (the same samples in the same order), the same status and object,
    // the same point.
    CsvRows ra(tobii_out + "/gaze_hits.csv"), rb(player_out + "/gaze_hits.csv");
    const std::size_t time = ra.column("time_s"), status = ra.column("status"), object = ra.column("object"), x = ra.column("world_x_m");
    std::vector<std::string> fa, fb;
    std::size_t rows = 0, hits = 0;
    double worst_hit_m = 0;
    while (ra.next(fa)) {
        ASSERT_TRUE(rb.next(fb)) << "fewer rows from the export";
        ++rows;
        ASSERT_NEAR(ra.number(fa, time), rb.number(fb, time), 1e-9) << "row " << rows;
        ASSERT_EQ(fa[status], fb[status]) << "row " << rows;
        ASSERT_EQ(fa[object], fb[object]) << "row " << rows;
        if (fa[x].empty()) continue;
        ++hits;
        const Eigen::Vector3d pa(ra.number(fa, x), ra.number(fa, x + 1), ra.number(fa, x + 2));
        const Eigen::Vector3d pb(rb.number(fb, x), rb.number(fb, x + 1), rb.number(fb, x + 2));
        worst_hit_m = std::max(worst_hit_m, (pa - pb).norm());
    }
    EXPECT_FALSE(rb.next(fb)) << "more rows from the export";
    std::printf("%zu frames tracked: poses within %.3g mm, %.3g deg; %zu gaze rows, %zu hits within %.3g mm\n", a.size(), 1e3 * worst_m, worst_deg,
                rows, hits, 1e3 * worst_hit_m);
    EXPECT_LT(worst_m, 1e-3);
    EXPECT_LT(worst_deg, 0.01);
    EXPECT_EQ(rows, summary["gaze_rows"].get<std::size_t>());
    EXPECT_GT(hits, rows / 2);
    EXPECT_LT(worst_hit_m, 1e-3);
}

}  // namespace
}  // namespace a4d
