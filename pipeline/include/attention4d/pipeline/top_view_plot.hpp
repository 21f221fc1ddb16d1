// A floor plan with paths on it: the map rendered from just below its top looking down (north —
// +z — at the bottom, x to the right, as seen from above a y-up map), and trajectories and
// points drawn over it, each put down on the floor (y = 0) before it is projected, so that it
// lies where it is in the plan. `a4d eval --plot` draws the true and the estimated camera path,
// the objects' paths and the mapped gaze points.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct PlotPath {
    std::vector<Eigen::Vector3d> points;
    Eigen::Vector3i bgr = {255, 255, 255};
    std::string label;
    bool dots = false;  // draw each point as a dot instead of a line through them
};

// Throws a4d::Error naming the file when it cannot be written.
void write_top_view_plot(const SceneData& map, const std::vector<PlotPath>& paths, const std::string& png_path, int width = 640);

}  // namespace a4d
