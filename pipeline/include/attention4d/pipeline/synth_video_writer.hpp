// The synthetic recording's scene video file. H.264 with B-frames is what users' videos are
// (ffmpeg/libx264's default, and the glasses' own encoders reorder frames too); MPEG-4 Part 2
// without B-frames is what OpenCV writes on its own. OpenCV 4.6's FFmpeg writer does write
// libx264 with x264's B-frames (fourcc avc1), but its OPENCV_FFMPEG_WRITER_OPTIONS do not reach
// the encoder (bf, x264-params: no effect), so the number of B-frames could not be chosen: H.264
// frames are piped raw to the ffmpeg command-line tool instead, which takes -bf.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include <opencv2/core/mat.hpp>

namespace a4d {

enum class SynthCodec { h264, mpeg4 };

SynthCodec synth_codec(const std::string& name);  // "h264" or "mpeg4"; else a4d::Error
std::string to_string(SynthCodec codec);

class SynthVideoWriter {
public:
    // Throws a4d::Error naming the file, or naming ffmpeg where H.264 needs it and it is absent.
    SynthVideoWriter(const std::string& path, SynthCodec codec, int b_frames, double fps, int width, int height);
    ~SynthVideoWriter();
    SynthVideoWriter(const SynthVideoWriter&) = delete;
    SynthVideoWriter& operator=(const SynthVideoWriter&) = delete;

    void write(const cv::Mat& bgr);  // 8-bit BGR of the writer's size
    void finish();                   // flushes and closes; throws where the encoder failed

private:
    struct OpenCv;
    std::string path_;
    int width_, height_;
    std::unique_ptr<OpenCv> opencv_;
    std::FILE* ffmpeg_ = nullptr;
};

}  // namespace a4d
