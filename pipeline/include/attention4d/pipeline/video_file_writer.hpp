// A video file written frame by frame: the synthetic recording's scene video and the overlay.
// H.264 is what users' videos are (ffmpeg/libx264's default with B-frames, and the glasses' own
// encoders reorder frames too) and what browsers play (report.html); MPEG-4 Part 2 without
// B-frames is what OpenCV writes on its own, and no browser plays it. OpenCV 4.6's FFmpeg writer does write
// libx264 with x264's B-frames (fourcc avc1), but its OPENCV_FFMPEG_WRITER_OPTIONS do not reach
// the encoder (bf, x264-params: no effect), so the number of B-frames could not be chosen: H.264
// frames are piped raw to the ffmpeg command-line tool instead, which takes -bf.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

namespace a4d {

enum class VideoCodec { h264, mpeg4 };

VideoCodec video_codec(const std::string& name);  // "h264" or "mpeg4"; else a4d::Error naming the option
std::string to_string(VideoCodec codec);

// Whether the ffmpeg command-line tool, which H.264 goes through, is on PATH.
bool ffmpeg_available();

// How libx264 encodes (H.264 only).
struct H264Settings {
    int b_frames = 0;                 // 0 to 16
    int crf = 15;                     // constant rate factor: 15 visually lossless, 23 its default
    std::string preset = "veryfast";  // ultrafast … veryslow: each step faster costs bytes, not quality
    int threads = 0;                  // 0: libx264's own choice (1.5 a core)
    // Frames converted to yuv420p here (OpenCV: BT.601, limited range, as ffmpeg's default; 2×2
    // chroma means, where ffmpeg filters) and piped at half the bytes: the overlay's way, a third
    // cheaper at 1080p. false: BGR piped, ffmpeg converts (the synth's videos, kept as they were).
    bool convert_here = false;
};

class VideoFileWriter {
public:
    // H.264 needs an even width and height (yuv420p). Throws a4d::Error naming the file, or naming
    // ffmpeg where H.264 needs it and it is absent.
    VideoFileWriter(const std::string& path, VideoCodec codec, double fps, int width, int height, const H264Settings& h264 = {});
    ~VideoFileWriter();
    VideoFileWriter(const VideoFileWriter&) = delete;
    VideoFileWriter& operator=(const VideoFileWriter&) = delete;

    void write(const cv::Mat& bgr);  // 8-bit BGR of the writer's size
    void finish();                   // flushes and closes; throws where the encoder failed

private:
    struct OpenCv;
    std::string path_;
    int width_, height_;
    std::unique_ptr<OpenCv> opencv_;
    std::FILE* ffmpeg_ = nullptr;
    bool convert_here_ = false;
    cv::Mat yuv_;  // the frame converted, when convert_here
};

}  // namespace a4d
