#include "attention4d/pipeline/top_view_plot.hpp"

#include <algorithm>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"

namespace a4d {

void write_top_view_plot(const SceneData& map, const std::vector<PlotPath>& paths, const std::string& png_path, int width) {
    const Eigen::AlignedBox3d box = map.bounds();
    if (box.isEmpty()) throw Error(png_path + ": the map is empty, there is no floor plan to draw");
    const Eigen::Vector3d centre = box.center();
    // Just below the top (a ceiling would hide everything), looking down; the floor fills the view.
    const double height = std::max(0.5, box.max().y() - 0.05 - box.min().y());
    const double margin = 1.08;
    const double half_x = 0.5 * box.sizes().x() * margin, half_z = 0.5 * box.sizes().z() * margin;
    PinholeIntrinsics k;
    k.fx = k.fy = 0.5 * width * height / half_x;
    k.width = static_cast<std::uint32_t>(width);
    k.height = static_cast<std::uint32_t>(std::ceil(2 * k.fy * half_z / height));
    k.cx = 0.5 * k.width - 0.5, k.cy = 0.5 * k.height - 0.5;
    const Eigen::Vector3d eye(centre.x(), box.min().y() + height, centre.z());
    RenderView view;
    view.intrinsics = k;
    view.world_from_camera = look_at(eye, eye - Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());

    auto context = Context::create();
    OffscreenRenderer renderer(*context);
    DrawInstance instance;
    instance.model = renderer.add_model(std::make_shared<SceneData>(map));
    view.colour = true;
    const IdPatch rendered = renderer.render_full(view, {instance});
    cv::Mat rgba(static_cast<int>(k.height), static_cast<int>(k.width), CV_8UC4, const_cast<std::uint32_t*>(rendered.colour.data()));
    cv::Mat plot;
    cv::cvtColor(rgba, plot, cv::COLOR_RGBA2BGR);
    plot.convertTo(plot, -1, 0.55, 40);  // faded, so that the paths stand out

    const Pose camera_from_world = view.world_from_camera.inverse();
    const auto on_plan = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d c = camera_from_world * Eigen::Vector3d(p.x(), box.min().y(), p.z());
        return cv::Point2d(k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy);
    };
    int legend_row = 0;
    for (const PlotPath& path : paths) {
        const cv::Scalar colour(path.bgr.x(), path.bgr.y(), path.bgr.z());
        if (path.dots) {
            for (const Eigen::Vector3d& p : path.points) cv::circle(plot, on_plan(p), 2, colour, cv::FILLED, cv::LINE_AA);
        } else {
            std::vector<cv::Point> line;
            for (const Eigen::Vector3d& p : path.points) {
                const cv::Point2d q = on_plan(p);
                line.emplace_back(static_cast<int>(std::lround(q.x * 8)), static_cast<int>(std::lround(q.y * 8)));  // 3 fractional bits
            }
            if (line.size() >= 2) cv::polylines(plot, line, false, colour, 2, cv::LINE_AA, 3);
            if (!path.points.empty()) cv::circle(plot, on_plan(path.points.front()), 5, colour, 2, cv::LINE_AA);
        }
        if (!path.label.empty()) {
            const cv::Point at(12, 24 + 22 * legend_row++);
            cv::rectangle(plot, at + cv::Point(0, -10), at + cv::Point(18, 2), colour, cv::FILLED);
            cv::putText(plot, path.label, at + cv::Point(26, 0), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
            cv::putText(plot, path.label, at + cv::Point(26, 0), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
        }
    }
    if (!cv::imwrite(png_path, plot)) throw Error(png_path + ": could not write the plot");
}

}  // namespace a4d
