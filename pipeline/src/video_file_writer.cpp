#include "attention4d/pipeline/video_file_writer.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

// Whether a program of that name is on PATH (popen would only say so by the shell's exit code).
bool on_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        std::error_code error;
        const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
        if (std::filesystem::is_regular_file(candidate, error) && access(candidate.c_str(), X_OK) == 0) return true;
    }
    return false;
}

std::string shell_quoted(const std::string& text) {
    std::string quoted = "'";
    for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

}  // namespace

VideoCodec video_codec(const std::string& name) {
    if (name == "h264") return VideoCodec::h264;
    if (name == "mpeg4") return VideoCodec::mpeg4;
    throw Error("--codec must be h264 or mpeg4, got '" + name + "'");
}

std::string to_string(VideoCodec codec) { return codec == VideoCodec::h264 ? "h264" : "mpeg4"; }

struct VideoFileWriter::OpenCv {
    cv::VideoWriter video;
};

bool ffmpeg_available() { return on_path("ffmpeg"); }

VideoFileWriter::VideoFileWriter(const std::string& path, VideoCodec codec, double fps, int width, int height, const H264Settings& h264)
    : path_(path), width_(width), height_(height), convert_here_(h264.convert_here) {
    const int b_frames = h264.b_frames, crf = h264.crf;
    const std::string& preset = h264.preset;
    if (codec == VideoCodec::mpeg4) {
        if (b_frames != 0) throw Error(path + ": B-frames are for H.264 (OpenCV's MPEG-4 writer has none)");
        opencv_ = std::make_unique<OpenCv>();
        opencv_->video.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, cv::Size(width, height));
        if (!opencv_->video.isOpened()) throw Error(path + ": OpenCV's FFmpeg backend cannot write MPEG-4 video here");
        return;
    }
    if (b_frames < 0 || b_frames > 16) throw Error(path + ": B-frames must be 0 to 16 (H.264's limit), got " + std::to_string(b_frames));
    if (width % 2 != 0 || height % 2 != 0)
        throw Error(path + ": H.264 in yuv420p (what players take) needs an even width and height, got " + std::to_string(width) + "x" +
                    std::to_string(height));
    if (crf < 0 || crf > 51) throw Error(path + ": libx264's crf must be 0 to 51, got " + std::to_string(crf));
    const char* const presets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"};
    if (std::find(std::begin(presets), std::end(presets), preset) == std::end(presets))
        throw Error(path + ": '" + preset + "' is not one of libx264's presets (ultrafast … veryslow)");
    if (h264.threads < 0) throw Error(path + ": libx264's threads must be 0 (its own choice) or more, got " + std::to_string(h264.threads));
    if (!ffmpeg_available())
        throw Error(path + ": H.264 needs the ffmpeg command-line tool (Debian package ffmpeg, installed by scripts/setup), "
                           "and there is no ffmpeg on PATH; or write MPEG-4 Part 2 (a4d synth --codec mpeg4)");
    // Constant frame rate, timestamps frame index / fps. At crf 15 visually lossless: the codec's
    // block structure, chroma subsampling and frame reordering, little more.
    std::ostringstream command;
    command.precision(17);
    command << "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt " << (convert_here_ ? "yuv420p" : "bgr24") << " -s " << width << 'x'
            << height << " -r " << fps
            << " -i - -an -c:v libx264 -threads " << h264.threads << " -preset " << preset << " -crf " << crf << " -bf " << b_frames
            << " -pix_fmt yuv420p -movflags +faststart "
            << shell_quoted(path);
    // A failing ffmpeg closes the pipe: the next write must return an error, not kill a4d.
    std::signal(SIGPIPE, SIG_IGN);
    ffmpeg_ = popen(command.str().c_str(), "w");
    if (!ffmpeg_) throw Error(path + ": could not start ffmpeg");
    // A frame in a few large writes: with stdio's 4 KB buffer a 1080p frame took 1,500 of them.
    std::setvbuf(ffmpeg_, nullptr, _IOFBF, std::size_t(1) << 20);
}

VideoFileWriter::~VideoFileWriter() {
    if (ffmpeg_) pclose(ffmpeg_);
}

void VideoFileWriter::write(const cv::Mat& bgr) {
    if (bgr.type() != CV_8UC3 || bgr.cols != width_ || bgr.rows != height_) throw Error(path_ + ": a frame of another size or type than the video's");
    if (opencv_) {
        opencv_->video.write(bgr);
        return;
    }
    const auto put = [&](const void* data, std::size_t bytes) {
        if (std::fwrite(data, 1, bytes, ffmpeg_) != bytes) throw Error(path_ + ": ffmpeg stopped taking frames (its message above)");
    };
    if (convert_here_) {
        cv::cvtColor(bgr, yuv_, cv::COLOR_BGR2YUV_I420);
        put(yuv_.data, yuv_.total());
        return;
    }
    if (bgr.isContinuous()) {
        put(bgr.data, bgr.total() * 3);
        return;
    }
    for (int v = 0; v < bgr.rows; ++v) put(bgr.ptr(v), std::size_t(bgr.cols) * 3);
}

void VideoFileWriter::finish() {
    if (opencv_) {
        opencv_->video.release();
        return;
    }
    if (!ffmpeg_) return;
    const int status = pclose(ffmpeg_);
    ffmpeg_ = nullptr;
    if (status != 0) throw Error(path_ + ": ffmpeg could not encode the video (exit status " + std::to_string(status) + ", its message above)");
}

}  // namespace a4d
