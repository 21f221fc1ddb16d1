#include "attention4d/pipeline/overlay_video.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/core/bounded_queue.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/image_export.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/pipeline/video_file_writer.hpp"

namespace a4d {

namespace {

struct DecodedFrame {
    double time = 0;
    cv::Mat image;
};

// Each video pixel's nearest pixel of the (undistorted) render, row-major; −1 outside it.
std::vector<std::int32_t> render_pixel_of_video_pixels(const CalibratedCamera& camera, const PinholeIntrinsics& render) {
    const PinholeIntrinsics& k = camera.intrinsics;
    std::vector<std::int32_t> source(std::size_t(k.width) * k.height, -1);
    for (std::uint32_t row = 0; row < k.height; ++row) {
        for (std::uint32_t column = 0; column < k.width; ++column) {
            const Eigen::Vector2d p = project(render, pixel_to_ray(camera, Eigen::Vector2d(column, row)));
            const long x = std::lround(p.x()), y = std::lround(p.y());
            if (!p.allFinite() || x < 0 || y < 0 || x >= long(render.width) || y >= long(render.height)) continue;
            source[std::size_t(row) * k.width + column] = static_cast<std::int32_t>(y * long(render.width) + x);
        }
    }
    return source;
}

// Joins a pipeline's threads however its owner leaves: closing both queues first lets a thread
// blocked on either return.
template <typename Queue>
struct ClosesOnExit {
    Queue& a;
    Queue& b;
    ~ClosesOnExit() {
        a.close();
        b.close();
    }
};

}  // namespace

void write_overlay_video(const std::string& video, const std::vector<double>& frame_times, const std::string& path,
                         const CalibratedCamera& camera, const PinholeIntrinsics& render_intrinsics, const Trajectory& tracked,
                         const ObjectScene& scene, OffscreenRenderer& renderer, const std::vector<OverlaySample>& samples) {
    cv::VideoCapture input(video, cv::CAP_FFMPEG);
    if (!input.isOpened()) throw Error(video + ": cannot open the scene video (FFmpeg)");
    const double fps = input.get(cv::CAP_PROP_FPS) > 0 ? input.get(cv::CAP_PROP_FPS) : 25.0;
    const PinholeIntrinsics& k = camera.intrinsics;
    // H.264 where ffmpeg is there: what browsers play, report.html among them (MPEG-4 Part 2
    // plays in none). libx264's default quality (crf 23) at preset ultrafast, for MPEG-4 Part 2's
    // bytes: the attention outputs run beside it on the same cores (720p, 300 frames: 1.4 CPU-s
    // against veryfast's 3.9 and MPEG-4 Part 2's 1.0). Frames converted here and two encoder
    // threads: on the 1080p bench walk, overlay 4.97 s against 6.41 s with one thread, 6.12 s
    // with ffmpeg converting, MPEG-4 Part 2's 4.22 s. yuv420p needs an even size: an odd side
    // gets one black row or column.
    const int even_width = static_cast<int>(k.width + k.width % 2), even_height = static_cast<int>(k.height + k.height % 2);
    H264Settings h264;
    h264.crf = 23;
    h264.preset = "ultrafast";
    h264.threads = 2;
    h264.convert_here = true;
    VideoFileWriter output(path, ffmpeg_available() ? VideoCodec::h264 : VideoCodec::mpeg4, fps, even_width, even_height, h264);
    // Where each pixel of the (distorted) video lies in the undistorted render: once.
    const std::vector<std::int32_t> source = render_pixel_of_video_pixels(camera, render_intrinsics);
    std::map<double, Eigen::Isometry3d> pose_at_frame;
    for (const StampedPose& p : tracked) pose_at_frame[p.time] = p.pose;

    // Three stages on their own threads, frames in order: FFmpeg decodes ahead, this thread
    // renders and draws, FFmpeg encodes behind (decoding and encoding are most of the time).
    BoundedQueue<DecodedFrame> decoded(4), drawn(4);
    std::exception_ptr decoder_failure, encoder_failure;
    std::jthread encoder, decoder;
    const ClosesOnExit<BoundedQueue<DecodedFrame>> closes{decoded, drawn};  // before the threads' joins: declared after them
    decoder = std::jthread([&] {
        try {
            for (std::size_t index = 0;; ++index) {
                DecodedFrame frame;
                if (!input.read(frame.image)) break;
                frame.time = index < frame_times.size() ? frame_times[index] : input.get(cv::CAP_PROP_POS_MSEC) * 1e-3;
                if (!decoded.push(std::move(frame))) break;
            }
        } catch (...) {
            decoder_failure = std::current_exception();
        }
        decoded.close();
    });
    encoder = std::jthread([&] {
        try {
            while (std::optional<DecodedFrame> frame = drawn.pop()) {
                if (frame->image.cols != even_width || frame->image.rows != even_height)
                    cv::copyMakeBorder(frame->image, frame->image, 0, even_height - frame->image.rows, 0, even_width - frame->image.cols,
                                       cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
                output.write(frame->image);
            }
        } catch (...) {
            encoder_failure = std::current_exception();
            drawn.close();
        }
    });

    std::size_t next_sample = 0;
    while (std::optional<DecodedFrame> next = decoded.pop()) {
        cv::Mat& frame = next->image;
        const double time = next->time;
        if (frame.channels() == 4) cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);
        const auto pose = pose_at_frame.find(time);
        if (pose != pose_at_frame.end()) {
            RenderView view;
            view.intrinsics = render_intrinsics;
            view.world_from_camera = pose->second;
            view.max_pixel_error = 1.0;  // a tint by category: simplified maps draw the same outlines
            const IdPatch ids = renderer.render_full(view, scene.draws_at(time));
            // Tint: a third of the category's colour over the frame (BGR), nothing where nothing was drawn.
            for (int row = 0; row < frame.rows; ++row) {
                cv::Vec3b* pixel = frame.ptr<cv::Vec3b>(row);
                const std::int32_t* from = source.data() + std::size_t(row) * std::size_t(frame.cols);
                for (int column = 0; column < frame.cols; ++column) {
                    if (from[column] < 0) continue;
                    const std::uint8_t c = ids.category[static_cast<std::size_t>(from[column])];
                    if (c == 0) continue;
                    const std::uint8_t* rgb = category_colour(c);
                    for (int ch = 0; ch < 3; ++ch) pixel[column][ch] = static_cast<std::uint8_t>((2 * pixel[column][ch] + rgb[2 - ch]) / 3);
                }
            }
        }
        // The gaze samples of this frame's interval, and the label of the latest hit.
        const double half = 0.5 / fps;
        while (next_sample < samples.size() && samples[next_sample].time < time - half) ++next_sample;
        std::string label;
        for (std::size_t s = next_sample; s < samples.size() && samples[s].time < time + half; ++s) {
            const OverlaySample& g = samples[s];
            const auto status = static_cast<GazeStatus>(g.status);
            const cv::Scalar colour = status == GazeStatus::hit ? cv::Scalar(60, 220, 60)
                                      : status == GazeStatus::miss ? cv::Scalar(60, 60, 230)
                                                                   : cv::Scalar(160, 160, 160);
            if (std::isfinite(g.x) && std::isfinite(g.y)) cv::circle(frame, cv::Point(std::lround(g.x), std::lround(g.y)), 12, colour, 2, cv::LINE_AA);
            if (status == GazeStatus::hit) label = g.label;
        }
        char header[96];
        std::snprintf(header, sizeof header, "%.3f s  %s", time, pose != pose_at_frame.end() ? "tracked" : "lost");
        cv::putText(frame, header, cv::Point(12, 28), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
        if (!label.empty()) cv::putText(frame, label, cv::Point(12, 58), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(60, 220, 60), 2, cv::LINE_AA);
        if (!drawn.push(std::move(*next))) break;  // the encoder failed
    }
    drawn.close();
    decoded.close();
    encoder.join();
    decoder.join();
    if (decoder_failure) std::rethrow_exception(decoder_failure);
    if (encoder_failure) std::rethrow_exception(encoder_failure);
    output.finish();
}

}  // namespace a4d
