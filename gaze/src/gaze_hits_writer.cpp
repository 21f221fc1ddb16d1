#include "attention4d/gaze/gaze_hits_writer.hpp"

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_text.hpp"

namespace a4d {

GazeHitsWriter::GazeHitsWriter(const std::string& path, Namer object_name, Namer category_name, bool absent_wearers_column)
    : out_(path, std::string("time_s,gaze_x_px,gaze_y_px,status,pose_source,object_id,object,category,aoi,part,primitive,source_triangle,texel,"
                             "world_x_m,world_y_m,world_z_m,model_x_m,model_y_m,model_z_m,distance_m,object_pose_source") +
                     (absent_wearers_column ? ",absent_wearers\n" : "\n")),
      object_name_(std::move(object_name)), category_name_(std::move(category_name)), absent_wearers_column_(absent_wearers_column) {}

void GazeHitsWriter::write(double time, const GazeQuery& query, const GazeHit& hit, const std::string& pose_source,
                           const std::string& object_pose_source, const std::string& absent_wearers) {
    std::string row = shortest_decimal(time) + ",";
    if (query.valid_gaze && query.pixel.allFinite()) {
        row += shortest_decimal(query.pixel.x()) + "," + shortest_decimal(query.pixel.y()) + ",";
    } else {
        row += ",,";
    }
    row += std::string(to_string(hit.status)) + "," + csv_field(pose_source) + ",";
    if (hit.status == GazeStatus::hit) {
        row += std::to_string(hit.object_id) + "," + csv_field(object_name_ ? object_name_(hit.object_id) : std::to_string(hit.object_id)) +
               "," + csv_field(category_name_ ? category_name_(hit.category) : std::to_string(hit.category)) + "," + csv_field(hit.aoi) + "," +
               std::to_string(hit.part) + "," + std::to_string(hit.primitive) + "," + std::to_string(hit.source_triangle) + "," +
               std::to_string(hit.texel);
        for (const double v : {hit.world_point.x(), hit.world_point.y(), hit.world_point.z(), hit.model_point.x(), hit.model_point.y(),
                               hit.model_point.z(), hit.distance}) {
            row += ',';
            row += shortest_decimal(v);
        }
        row += "," + csv_field(object_pose_source);
    } else {
        row += ",,,,,,,,,,,,,,,";
    }
    if (absent_wearers_column_) row += "," + csv_field(absent_wearers);
    row += "\n";
    out_.append(row);
    ++rows_;
}

void GazeHitsWriter::flush() { out_.flush(); }

}  // namespace a4d
