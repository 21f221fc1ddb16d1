// Where a camera may be in a map it has not been placed in: the poses a map-wide search tries
// (map_search.hpp). A wearer stands or sits on the floor, so candidates stand at eye height over
// it — the floor found as the largest level, upward-facing area in the lower part of the map —
// on a grid of cells the floor covers; a map without one gets a grid through its bounds. Each
// position looks every way: headings all around and a few pitches, or, when the camera's up is
// known (the IMU's gravity), every heading with that pitch and roll.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/engine/gpu_scene.hpp"

namespace a4d {

struct SearchGrid {
    Eigen::Vector3d up = Eigen::Vector3d::UnitY();  // the map's up, against gravity (glTF: +y)
    std::vector<double> eye_heights = {1.6};         // metres above the floor
    double spacing = 0.5;                            // between positions, metres
    // More positions than this and the spacing grows until they fit: the search's time is
    // positions × orientations renders.
    std::size_t max_positions = 400;
    int headings = 12;
    std::vector<double> pitches_deg = {-20, -10, 0, 10, 20};  // positive: looking up
    // The map's up in camera coordinates (x right, y down, z forward), when known: each
    // candidate then has this pitch and roll.
    std::optional<Eigen::Vector3d> camera_up;
};

// The floor: its height along `up` (metres), or none (no level upward-facing area of at least a
// square metre in the lower part of the map).
std::optional<double> floor_height(const GpuScene& scene, const DrawList& map, const Eigen::Vector3d& up);

// Candidate camera positions (world) for `map`.
std::vector<Eigen::Vector3d> search_positions(const GpuScene& scene, const DrawList& map, const SearchGrid& grid);

// Two unit vectors across `up` (unit), the plane the positions' grid and the headings lie in.
std::pair<Eigen::Vector3d, Eigen::Vector3d> horizontal_basis(const Eigen::Vector3d& up);

// Camera orientations (world_from_camera rotations) tried at every position.
std::vector<Eigen::Matrix3d> search_orientations(const SearchGrid& grid);

}  // namespace a4d
