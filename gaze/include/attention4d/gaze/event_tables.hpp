// fixations.csv and aoi_metrics.csv, the tables researchers open first. Units are in the header
// names; durations are in milliseconds as Pupil Cloud and Tobii Pro Lab report them.
//   fixations.csv:   fixation_id, start_s, end_s, duration_ms, dir_x, dir_y, dir_z (unit, the
//                    frame the filter ran in), dispersion_deg, status (hit or miss), object_id,
//                    object, aoi, point_x_m, point_y_m, point_z_m (mean hit point; empty: none)
//   aoi_metrics.csv: object_id, object, aoi ("*": the whole object), time_to_first_fixation_ms,
//                    first_fixation_duration_ms, total_fixation_duration_ms, fixation_count,
//                    average_fixation_duration_ms, visits, revisits, total_visit_duration_ms,
//                    percent_time_seen (empty: never fixated)
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "attention4d/gaze/aoi_metrics.hpp"
#include "attention4d/gaze/fixation_filter.hpp"

namespace a4d {

using ObjectNamer = std::function<std::string(std::uint32_t)>;

// `mean_points`: per fixation, the mean world point of its samples' hits (NaN: none). Throws
// a4d::Error naming the file when it cannot be written.
void write_fixations_csv(const std::string& path, const IvtResult& fixations, std::span<const Target> targets,
                         std::span<const Eigen::Vector3d> mean_points, const ObjectNamer& object_name = {});

void write_aoi_metrics_csv(const std::string& path, std::span<const AoiMetrics> metrics, const ObjectNamer& object_name = {});

}  // namespace a4d
