// Recordings as other tools leave them: the scene video re-encoded by ffmpeg with B-frames
// (libx264's default) or at a variable frame rate, and gaze at 50 Hz. Each is made from one
// synthetic recording and processed like the original: the frame times must be the container's
// presentation times, the poses the original's, every sample accounted for, and the warnings true.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/mp4_frame_times.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace a4d {
namespace {

int shell(const std::string& command, std::string& output) {
    output.clear();
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return -1;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    return WEXITSTATUS(pclose(pipe));
}

class RecordingVariants : public ::testing::Test {
protected:
    // One walk, made once for the suite: 3 s at 320×180 (the synth's default video), re-encoded by each test.
    static void SetUpTestSuite() {
        original_ = new std::string(test::temporary_folder("variants_original"));
        std::string output;
        ASSERT_EQ(test::run_a4d("synth --scenario walk --duration 3 --size 320x180 --out '" + *original_ + "'", output), 0) << output;
    }
    static void TearDownTestSuite() { delete original_; }

    // A copy of the original recording whose scene video ffmpeg re-encodes with `options`.
    static std::string reencoded(const std::string& name, const std::string& options) {
        const std::string folder = test::temporary_folder("variants_" + name);
        fs::copy(*original_, folder, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        std::string output;
        const std::string command = "ffmpeg -v error -y -i '" + *original_ + "/scenevideo.mp4' " + options + " '" + folder + "/scenevideo.mp4'";
        EXPECT_EQ(shell(command, output), 0) << "ffmpeg (scripts/setup installs it): " << output;
        return folder;
    }

    static std::string process(const std::string& folder, const std::string& name) {
        const std::string out = test::temporary_folder("variants_out_" + name);
        std::string pose, output;
        std::getline(std::ifstream(folder + "/truth/initial_pose.txt"), pose);
        const int status = test::run_a4d("process --recording '" + folder + "' --map '" + folder + "/map.glb' --initial-pose \"" + pose +
                                             "\" --tracking-width 160 --no-overlay --quiet --out '" + out + "'",
                                         output);
        EXPECT_EQ(status, 0) << output;
        EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
        return out;
    }

    static int b_frames(const std::string& video) {
        std::string output;
        EXPECT_EQ(shell("ffprobe -v error -select_streams v:0 -show_entries frame=pict_type -of csv=p=0 '" + video + "'", output), 0) << output;
        return static_cast<int>(std::count(output.begin(), output.end(), 'B'));
    }

    static std::string warnings(const nlohmann::json& summary) {
        std::string text;
        for (const auto& w : summary["warnings"]) text += w.get<std::string>() + "\n";
        return text;
    }

    static std::string* original_;
};

std::string* RecordingVariants::original_ = nullptr;

TEST_F(RecordingVariants, BFramesProcessLikeTheOriginal) {
    // The re-encode (libx264's defaults: B-frames), and that video's own frames encoded
    // again losslessly without B-frames (libx264 -qp 0 makes none): the same pixels, frame for
    // frame, so the runs must be the same run — only the container's timing differs.
    const std::string folder = reencoded("bframes", "-c:v libx264 -bf 3 -x264-params b-adapt=0 -crf 16 -pix_fmt yuv420p");
    ASSERT_GT(b_frames(folder + "/scenevideo.mp4"), 10) << "no B-frames: the test would test nothing";
    const std::string plain = test::temporary_folder("variants_bframes_plain");
    fs::copy(folder, plain, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    std::string output;
    ASSERT_EQ(shell("ffmpeg -v error -y -i '" + folder + "/scenevideo.mp4' -c:v libx264 -qp 0 -pix_fmt yuv420p '" + plain + "/scenevideo.mp4'", output), 0)
        << output;
    ASSERT_EQ(b_frames(plain + "/scenevideo.mp4"), 0);
    const std::string ours = process(folder, "bframes"), theirs = process(plain, "bframes_plain");
    const Trajectory a = read_tum(theirs + "/trajectory.tum"), b = read_tum(ours + "/trajectory.tum");
    ASSERT_EQ(b.size(), a.size());
    ASSERT_EQ(a.size(), 75u);
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(b[i].time, a[i].time, 1e-9) << i;
        EXPECT_LT((b[i].pose.translation() - a[i].pose.translation()).norm(), 1e-6) << i;
    }
    EXPECT_NEAR(b.back().time, 74 / 25.0, 1e-9) << "the last frames' times are the container's, not 0";
    const nlohmann::json summary = read_json_file(ours + "/summary.json", "summary"), original = read_json_file(theirs + "/summary.json", "summary");
    EXPECT_EQ(summary["gaze_rows_by_status"], original["gaze_rows_by_status"]);
    EXPECT_EQ(summary["gaze_rows_by_status"].value("no_pose", 0), 0) << summary.dump(2);
    EXPECT_EQ(summary["gaze_samples_after_video_without_pose"].get<int>(), 0);
    EXPECT_EQ(warnings(summary).find("after the scene video's last frame"), std::string::npos) << warnings(summary);
}

TEST_F(RecordingVariants, VariableFrameRateTimesAreTheContainers) {
    // Every fourth frame dropped after the first second (a camera that skipped frames): the
    // remaining frames keep their original times.
    const std::string folder = reencoded("vfr", "-vf \"select='lt(n,25)+gt(mod(n,4),0)'\" -fps_mode vfr -c:v libx264 -qp 0 -bf 2 -pix_fmt yuv420p");
    const std::vector<double> listed = mp4_frame_times(folder + "/scenevideo.mp4").value();
    const std::string out = process(folder, "vfr");
    CsvRows rows(out + "/tracking.csv");
    const std::size_t time = rows.column("time_s"), status = rows.column("status");
    std::vector<std::string> fields;
    std::vector<double> times;
    int tracked = 0;
    while (rows.next(fields)) {
        times.push_back(rows.number(fields, time));
        tracked += fields[status] == "tracked";
    }
    ASSERT_EQ(times.size(), listed.size());
    ASSERT_EQ(times.size(), 25u + 38u);  // 25 + the other 50 but the 12 multiples of 4 among them
    for (std::size_t i = 0; i < times.size(); ++i) {
        EXPECT_NEAR(times[i], listed[i], 1e-9) << i;
        const double frames = times[i] * 25.0;
        EXPECT_NEAR(frames, std::round(frames), 1e-6) << "frame " << i << " is not at one of the original's times";
        EXPECT_FALSE(std::lround(frames) % 4 == 0 && std::lround(frames) >= 25) << "a dropped frame's time at " << i;
    }
    EXPECT_GE(tracked, int(times.size()) - 2);
}

TEST_F(RecordingVariants, GazeAt50HzYieldsFixations) {
    const std::string folder = test::temporary_folder("variants_50hz");
    std::string output;
    ASSERT_EQ(test::run_a4d("synth --scenario static-walk --duration 3 --size 320x180 --gaze-rate 50 --out '" + folder + "'", output), 0) << output;
    const std::string out = process(folder, "50hz");
    const nlohmann::json summary = read_json_file(out + "/summary.json", "summary");
    EXPECT_GE(summary["fixations"].get<int>(), 2) << warnings(summary);
    EXPECT_EQ(warnings(summary).find("no fixations"), std::string::npos) << warnings(summary);
    EXPECT_EQ(summary["gaze_samples"].get<int>(), 150);
}

}  // namespace
}  // namespace a4d
