#include "attention4d/gaze/event_tables.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_text.hpp"

namespace a4d {

namespace {


std::string name_of(const ObjectNamer& namer, std::uint32_t id) { return csv_field(namer ? namer(id) : std::to_string(id)); }

void finish(std::ofstream& out, const std::string& path) {
    out.flush();
    if (!out) throw Error(path + ": could not write the table (disk full?)");
}

}  // namespace

void write_fixations_csv(const std::string& path, const IvtResult& fixations, std::span<const Target> targets,
                         std::span<const Eigen::Vector3d> mean_points, const ObjectNamer& object_name) {
    if (targets.size() != fixations.fixations.size() || mean_points.size() != fixations.fixations.size()) {
        throw Error(path + ": one target and one mean point per fixation are needed");
    }
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot create the fixations table");
    out << "fixation_id,start_s,end_s,duration_ms,dir_x,dir_y,dir_z,dispersion_deg,status,object_id,object,aoi,point_x_m,point_y_m,point_z_m\n";
    for (std::size_t i = 0; i < fixations.fixations.size(); ++i) {
        const Fixation& f = fixations.fixations[i];
        const Target& t = targets[i];
        out << i + 1 << ',' << ten_digit_decimal(f.start) << ',' << ten_digit_decimal(f.end) << ',' << ten_digit_decimal(1e3 * f.duration) << ','
            << ten_digit_decimal(f.direction.x()) << ',' << ten_digit_decimal(f.direction.y()) << ',' << ten_digit_decimal(f.direction.z()) << ','
            << ten_digit_decimal(f.dispersion_deg) << ',' << (t.hit ? "hit" : "miss") << ',';
        if (t.hit) out << t.object_id << ',' << name_of(object_name, t.object_id) << ',' << csv_field(t.aoi);
        else out << ",,";
        for (int c = 0; c < 3; ++c) out << ',' << ten_digit_decimal(mean_points[i][c]);
        out << '\n';
    }
    finish(out, path);
}

void write_aoi_metrics_csv(const std::string& path, std::span<const AoiMetrics> metrics, const ObjectNamer& object_name) {
    std::ofstream out(path);
    if (!out) throw Error(path + ": cannot create the AOI metrics table");
    out << "object_id,object,aoi,time_to_first_fixation_ms,first_fixation_duration_ms,total_fixation_duration_ms,fixation_count,"
           "average_fixation_duration_ms,visits,revisits,total_visit_duration_ms,percent_time_seen\n";
    for (const AoiMetrics& m : metrics) {
        out << m.object_id << ',' << name_of(object_name, m.object_id) << ',' << csv_field(m.aoi) << ','
            << ten_digit_decimal(1e3 * m.time_to_first_fixation_s) << ',' << ten_digit_decimal(1e3 * m.first_fixation_duration_s) << ','
            << ten_digit_decimal(1e3 * m.total_fixation_duration_s) << ',' << m.fixation_count << ','
            << ten_digit_decimal(1e3 * m.average_fixation_duration_s) << ',' << m.visits << ',' << m.revisits << ','
            << ten_digit_decimal(1e3 * m.total_visit_duration_s) << ',' << ten_digit_decimal(m.percent_time_seen) << '\n';
    }
    finish(out, path);
}

}  // namespace a4d
