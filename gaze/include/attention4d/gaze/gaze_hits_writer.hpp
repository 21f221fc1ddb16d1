// gaze_hits.csv: one row for every input gaze sample, streamed as samples are answered (an hour
// at 200 Hz is 720,000 rows; none is held back). Units are in the header names:
//   time_s, gaze_x_px, gaze_y_px      the sample (pixel in the distorted scene image; empty when invalid)
//   status                            hit, miss, invalid_gaze, no_pose, outside_image
//   pose_source                       what gave the camera pose at the sample's time (e.g. tracked, imu, none)
//   object_id, object, category, aoi  what was hit (empty unless hit)
//   part, primitive, source_triangle, texel   the triangle (model numbering, glTF file order) and ID texel
//   world_x_m … world_z_m, model_x_m … model_z_m, distance_m   the exact hit point
//   object_pose_source                how the hit object's pose was known then (objects/pose_origin.hpp:
//                                     measured, interpolated, held, predicted, stream, fixed, …; empty unless hit)
//   absent_wearers                    with the other wearers of a joint recording in the scene: those
//                                     with no pose at the sample's time (their own tracking lost),
//                                     ';'-separated — the sample could not have hit them
// Rows are whole lines written in order (a RowFile), so a run that stops — an error, a signal, a
// full disk — leaves a valid table.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "attention4d/core/row_file.hpp"
#include "attention4d/gaze/gaze_hit.hpp"

namespace a4d {

class GazeHitsWriter {
public:
    // Names an object id and a category value (the objects file's names); empty: the number.
    using Namer = std::function<std::string(std::uint32_t)>;

    // Throws a4d::Error naming the file when it cannot be created.
    GazeHitsWriter(const std::string& path, Namer object_name = {}, Namer category_name = {}, bool absent_wearers_column = false);

    // One row; `object_pose_source` is written for hits only. Throws a4d::Error naming the file when the disk refuses it (rows are written in
    // chunks: the error may come a few rows later, or at flush()).
    void write(double time, const GazeQuery& query, const GazeHit& hit, const std::string& pose_source,
               const std::string& object_pose_source = "", const std::string& absent_wearers = "");
    void flush();

    std::uint64_t rows() const { return rows_; }
    const std::string& path() const { return out_.path(); }

private:
    RowFile out_;
    Namer object_name_, category_name_;
    std::uint64_t rows_ = 0;
    bool absent_wearers_column_ = false;
};

}  // namespace a4d
