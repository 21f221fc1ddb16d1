#include "attention4d/pipeline/overlay_video.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/image_export.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/gaze/gaze_hit.hpp"

namespace a4d {

void write_overlay_video(const std::string& video, const std::vector<double>& frame_times, const std::string& path,
                         const CalibratedCamera& camera, const PinholeIntrinsics& render_intrinsics, const Trajectory& tracked,
                         const ObjectScene& scene, OffscreenRenderer& renderer, const std::vector<OverlaySample>& samples) {
    cv::VideoCapture input(video, cv::CAP_FFMPEG);
    if (!input.isOpened()) throw Error(video + ": cannot open the scene video (FFmpeg)");
    const double fps = input.get(cv::CAP_PROP_FPS) > 0 ? input.get(cv::CAP_PROP_FPS) : 25.0;
    const PinholeIntrinsics& k = camera.intrinsics;
    cv::VideoWriter output(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                           cv::Size(static_cast<int>(k.width), static_cast<int>(k.height)));
    if (!output.isOpened()) throw Error(path + ": cannot create the overlay video (FFmpeg, MPEG-4)");
    // Where each pixel of the (distorted) video lies in the undistorted render: once.
    cv::Mat map_x(static_cast<int>(k.height), static_cast<int>(k.width), CV_32F), map_y(map_x.size(), CV_32F);
    for (std::uint32_t row = 0; row < k.height; ++row) {
        for (std::uint32_t column = 0; column < k.width; ++column) {
            const Eigen::Vector2d p = project(render_intrinsics, pixel_to_ray(camera, Eigen::Vector2d(column, row)));
            map_x.at<float>(static_cast<int>(row), static_cast<int>(column)) = static_cast<float>(p.x());
            map_y.at<float>(static_cast<int>(row), static_cast<int>(column)) = static_cast<float>(p.y());
        }
    }
    std::map<double, Eigen::Isometry3d> pose_at_frame;
    for (const StampedPose& p : tracked) pose_at_frame[p.time] = p.pose;
    cv::Mat frame;
    std::size_t next_sample = 0;
    for (std::size_t index = 0; input.read(frame); ++index) {
        const double time = index < frame_times.size() ? frame_times[index] : input.get(cv::CAP_PROP_POS_MSEC) * 1e-3;
        if (frame.channels() == 4) cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);
        const auto pose = pose_at_frame.find(time);
        if (pose != pose_at_frame.end()) {
            RenderView view;
            view.intrinsics = render_intrinsics;
            view.world_from_camera = pose->second;
            const IdPatch ids = renderer.render_full(view, scene.draws_at(time));
            cv::Mat category(static_cast<int>(ids.rect.height), static_cast<int>(ids.rect.width), CV_8UC1,
                             const_cast<std::uint8_t*>(ids.category.data()));
            cv::Mat warped;
            cv::remap(category, warped, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
            // Tint: a third of the category's colour over the frame (BGR), nothing where nothing was drawn.
            for (int row = 0; row < frame.rows; ++row) {
                cv::Vec3b* pixel = frame.ptr<cv::Vec3b>(row);
                const std::uint8_t* c = warped.ptr<std::uint8_t>(row);
                for (int column = 0; column < frame.cols; ++column) {
                    if (c[column] == 0) continue;
                    const std::uint8_t* rgb = category_colour(c[column]);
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
        output.write(frame);
    }
    output.release();
}

}  // namespace a4d
