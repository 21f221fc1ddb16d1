// Frame times from the container's tables (mp4_frame_times.hpp) against FFmpeg's own reading
// (ffprobe, an independent parser), on the videos users have: H.264 with B-frames, fragmented
// MP4, variable frame rate, QuickTime, and the real Pupil Player export's MPEG-4.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/mp4_frame_times.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

std::string command_output(const std::string& command, int& status) {
    std::string text;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return text;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
    status = WEXITSTATUS(pclose(pipe));
    return text;
}

// A test pattern encoded by the ffmpeg command line (scripts/setup installs it) with `options`.
std::string make_video(const std::string& name, const std::string& options, double seconds = 3.0) {
    const std::string path = test::temporary_folder("mp4_frame_times") + "/" + name;
    int status = -1;
    const std::string output = command_output("ffmpeg -v error -y -f lavfi -i testsrc=size=160x120:rate=25 -t " + std::to_string(seconds) + " " +
                                                  options + " '" + path + "' 2>&1",
                                              status);
    EXPECT_EQ(status, 0) << "ffmpeg (scripts/setup installs it): " << output;
    return path;
}

// ffprobe's presentation times of every frame it decodes, sorted, from the first.
std::vector<double> ffprobe_times(const std::string& path) {
    int status = -1;
    const std::string output =
        command_output("ffprobe -v error -select_streams v:0 -show_entries frame=pts_time -of csv=p=0 '" + path + "'", status);
    EXPECT_EQ(status, 0) << output;
    std::vector<double> times;
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);)
        if (!line.empty()) times.push_back(std::stod(line));
    std::sort(times.begin(), times.end());
    const double first = times.empty() ? 0 : times.front();
    for (double& t : times) t -= first;
    return times;
}

int b_frames(const std::string& path) {
    int status = -1;
    const std::string output = command_output("ffprobe -v error -select_streams v:0 -show_entries frame=pict_type -of csv=p=0 '" + path + "'", status);
    return static_cast<int>(std::count(output.begin(), output.end(), 'B'));
}

void expect_same_times(const std::vector<double>& ours, const std::vector<double>& reference) {
    ASSERT_EQ(ours.size(), reference.size());
    ASSERT_FALSE(ours.empty());
    for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_NEAR(ours[i], reference[i], 1e-6) << "frame " << i;
}

TEST(Mp4FrameTimes, H264WithBFramesInPresentationOrder) {
    const std::string path = make_video("bframes.mp4", "-c:v libx264 -bf 3 -x264-params b-adapt=0 -pix_fmt yuv420p");
    ASSERT_GT(b_frames(path), 10) << "the encoder made no B-frames: the test would test nothing";
    const auto times = mp4_frame_times(path);
    ASSERT_TRUE(times.has_value());
    EXPECT_EQ(times->size(), 75u);
    expect_same_times(*times, ffprobe_times(path));
    for (std::size_t i = 0; i < times->size(); ++i) EXPECT_NEAR((*times)[i], i / 25.0, 1e-9);  // constant rate: i / 25 exactly
}

TEST(Mp4FrameTimes, FragmentedMp4) {
    const std::string path = make_video("fragmented.mp4", "-c:v libx264 -bf 2 -g 12 -movflags frag_keyframe+empty_moov");
    const auto times = mp4_frame_times(path);
    ASSERT_TRUE(times.has_value());
    EXPECT_EQ(times->size(), 75u);
    expect_same_times(*times, ffprobe_times(path));
}

TEST(Mp4FrameTimes, VariableFrameRate) {
    // 25 frames/s for a second, then every third frame dropped: the times are not i / rate.
    const std::string path = make_video("vfr.mp4", "-vf \"select='lt(n,25)+not(eq(mod(n,3),0))'\" -fps_mode vfr -c:v libx264 -bf 3");
    const auto times = mp4_frame_times(path);
    ASSERT_TRUE(times.has_value());
    const std::vector<double> reference = ffprobe_times(path);
    expect_same_times(*times, reference);
    // Frame 25 (n = 25, mod 3 = 1, kept) follows frame 24 by one period, frame 26 (n = 26) by
    // one more, and n = 27 is dropped: a gap of two periods.
    ASSERT_GT(times->size(), 28u);
    EXPECT_NEAR((*times)[27] - (*times)[26], 2 / 25.0, 1e-6);
}

TEST(Mp4FrameTimes, QuickTimeAndMpeg4Part2) {
    const std::string mov = make_video("bframes.mov", "-c:v libx264 -bf 3", 2.0);
    const auto mov_times = mp4_frame_times(mov);
    ASSERT_TRUE(mov_times.has_value());
    expect_same_times(*mov_times, ffprobe_times(mov));
    const std::string mp4v = make_video("mpeg4.mp4", "-c:v mpeg4", 2.0);
    const auto mp4v_times = mp4_frame_times(mp4v);
    ASSERT_TRUE(mp4v_times.has_value());
    expect_same_times(*mp4v_times, ffprobe_times(mp4v));
}

TEST(Mp4FrameTimes, RealPupilPlayerExport) {
    A4D_REQUIRE_DATA("pupil-player-export/world.mp4", video);
    const auto times = mp4_frame_times(video);
    ASSERT_TRUE(times.has_value());
    EXPECT_EQ(times->size(), 58u);  // ffprobe -count_frames: 58
    expect_same_times(*times, ffprobe_times(video));
}

TEST(Mp4FrameTimes, OtherContainersAreNotRead) {
    const std::string avi = make_video("video.avi", "-c:v mpeg4", 1.0);
    EXPECT_FALSE(mp4_frame_times(avi).has_value());
    const std::string text = test::temporary_folder("mp4_frame_times") + "/not_a_video.mp4";
    test::write_text_file(text, "this is not a video at all");
    EXPECT_FALSE(mp4_frame_times(text).has_value());
    EXPECT_NE(test::error_message([] { mp4_frame_times("/nonexistent/scenevideo.mp4"); }).find("/nonexistent/scenevideo.mp4: cannot open"),
              std::string::npos);
}

// The index of `type`'s box header in `bytes` (the first), for damaging it.
std::size_t box_at(const std::string& bytes, const std::string& type) {
    const std::size_t at = bytes.find(type);
    EXPECT_NE(at, std::string::npos) << type;
    return at - 4;
}

TEST(Mp4FrameTimes, DamagedTablesAreNamed) {
    const std::string path = make_video("damaged.mp4", "-c:v libx264 -bf 3", 1.0);
    const std::string good = test::read_text_file(path);
    ASSERT_TRUE(mp4_frame_times_from_bytes(good, "good.mp4").has_value());
    {
        // stts's entry count far beyond what the box holds.
        std::string bytes = good;
        const std::size_t stts = box_at(bytes, "stts");
        bytes[stts + 12] = '\x7f';
        const std::string message = test::error_message([&] { mp4_frame_times_from_bytes(bytes, "scenevideo.mp4"); });
        EXPECT_NE(message.find("scenevideo.mp4: MP4 box 'stts' lists"), std::string::npos) << message;
        EXPECT_NE(message.find("damaged file"), std::string::npos) << message;
    }
    {
        // A box inside moov claiming to run past it.
        std::string bytes = good;
        const std::size_t trak = box_at(bytes, "trak");
        bytes[trak] = '\x7f';
        const std::string message = test::error_message([&] { mp4_frame_times_from_bytes(bytes, "scenevideo.mp4"); });
        EXPECT_NE(message.find("scenevideo.mp4: MP4 box 'trak'"), std::string::npos) << message;
        EXPECT_NE(message.find("runs past its parent"), std::string::npos) << message;
    }
    {
        // The file cut inside moov (libx264's moov comes last): the recording stopped mid-write.
        const std::size_t moov = box_at(good, "moov");
        const std::string message = test::error_message([&] { mp4_frame_times_from_bytes(good.substr(0, moov + 100), "cut.mp4"); });
        EXPECT_NE(message.find("cut.mp4: MP4 box 'moov' runs past the end of the file"), std::string::npos) << message;
    }
    {
        // ctts and stts disagree on the frame count.
        std::string bytes = good;
        const std::size_t ctts = box_at(bytes, "ctts");
        bytes[ctts + 16 + 3] = static_cast<char>(bytes[ctts + 16 + 3] + 1);  // the first entry's sample count, one more
        const std::string message = test::error_message([&] { mp4_frame_times_from_bytes(bytes, "scenevideo.mp4"); });
        EXPECT_NE(message.find("'ctts' and 'stts' disagree on the number of frames"), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace a4d
