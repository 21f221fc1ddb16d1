#include "attention4d/gaze/gaze_hits_writer.hpp"

#include <cstdio>

#include "attention4d/engine/error.hpp"
#include "csv_text.hpp"

namespace a4d {

namespace {

// Shortest text that reads back to the same double.
std::string number(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    double back = 0;
    for (int precision = 6; precision < 17; ++precision) {
        char shorter[32];
        std::snprintf(shorter, sizeof shorter, "%.*g", precision, v);
        std::sscanf(shorter, "%lf", &back);
        if (back == v) return shorter;
    }
    return buffer;
}


}  // namespace

GazeHitsWriter::GazeHitsWriter(const std::string& path, Namer object_name, Namer category_name)
    : path_(path), out_(path), object_name_(std::move(object_name)), category_name_(std::move(category_name)) {
    if (!out_) throw Error(path + ": cannot create the gaze hits file");
    out_ << "time_s,gaze_x_px,gaze_y_px,status,pose_source,object_id,object,category,aoi,part,primitive,source_triangle,texel,"
            "world_x_m,world_y_m,world_z_m,model_x_m,model_y_m,model_z_m,distance_m\n";
    if (!out_) throw Error(path + ": cannot write the gaze hits file");
}

void GazeHitsWriter::write(double time, const GazeQuery& query, const GazeHit& hit, const std::string& pose_source) {
    std::string row = number(time) + ",";
    if (query.valid_gaze && query.pixel.allFinite()) {
        row += number(query.pixel.x()) + "," + number(query.pixel.y()) + ",";
    } else {
        row += ",,";
    }
    row += std::string(to_string(hit.status)) + "," + csv_text::field(pose_source) + ",";
    if (hit.status == GazeStatus::hit) {
        row += std::to_string(hit.object_id) + "," + csv_text::field(object_name_ ? object_name_(hit.object_id) : std::to_string(hit.object_id)) +
               "," + csv_text::field(category_name_ ? category_name_(hit.category) : std::to_string(hit.category)) + "," + csv_text::field(hit.aoi) + "," +
               std::to_string(hit.part) + "," + std::to_string(hit.primitive) + "," + std::to_string(hit.source_triangle) + "," +
               std::to_string(hit.texel);
        for (int c = 0; c < 3; ++c) row += "," + number(hit.world_point[c]);
        for (int c = 0; c < 3; ++c) row += "," + number(hit.model_point[c]);
        row += "," + number(hit.distance);
    } else {
        row += ",,,,,,,,,,,,,,";
    }
    row += "\n";
    out_ << row;
    if (!out_) throw Error(path_ + ": the disk refused a gaze hits row (" + std::to_string(rows_) + " rows written)");
    ++rows_;
}

void GazeHitsWriter::flush() {
    out_.flush();
    if (!out_) throw Error(path_ + ": cannot flush the gaze hits file");
}

}  // namespace a4d
