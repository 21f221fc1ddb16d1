#include "attention4d/pipeline/tracking_log.hpp"

#include <array>
#include <cmath>

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_text.hpp"
#include "attention4d/recordings/csv_rows.hpp"

namespace a4d {

namespace {

const std::string kHeader = "frame,time_s,status,recovered,new_key_frame,final_nid,overlap,iterations,evaluations,tx,ty,tz,qx,qy,qz,qw,key_frame_due,"
                          "key_tx,key_ty,key_tz,key_qx,key_qy,key_qz,key_qw\n";

}  // namespace

TrackingLog::TrackingLog(const std::string& path) : file_(path, kHeader) {}

TrackingLog TrackingLog::resume(const std::string& path, std::vector<TrackingRow>& done) {
    RowFile file = RowFile::resume(path, kHeader);  // first: cuts a part row off
    done.clear();
    CsvRows rows(path);
    const std::size_t frame = rows.column("frame"), time = rows.column("time_s"), status = rows.column("status"),
                      recovered = rows.column("recovered"), key_frame = rows.column("new_key_frame"), nid = rows.column("final_nid"),
                      overlap = rows.column("overlap"), iterations = rows.column("iterations"), evaluations = rows.column("evaluations");
    const std::size_t due = rows.column("key_frame_due");
    const auto pose_columns = [&](const std::string& prefix) {
        std::array<std::size_t, 7> columns{};
        const char* names[] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
        for (std::size_t i = 0; i < columns.size(); ++i) columns[i] = rows.column(prefix + names[i]);
        return columns;
    };
    const std::array<std::size_t, 7> pose = pose_columns(""), key_pose = pose_columns("key_");
    const auto fail = [&](const std::string& problem) -> Error {
        return Error(path + ":" + std::to_string(rows.line_number()) + ": " + problem + " (rerun without --resume to start over)");
    };
    std::vector<std::string> fields;
    const auto read_pose = [&](const std::array<std::size_t, 7>& columns) {
        double v[7];
        for (std::size_t i = 0; i < columns.size(); ++i) v[i] = rows.number(fields, columns[i]);
        const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
        if (std::abs(q.norm() - 1.0) > 1e-6) throw fail("a pose's quaternion is not a unit one");
        Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
        p.linear() = q.toRotationMatrix();
        p.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
        return p;
    };
    while (rows.next(fields)) {
        TrackingRow row;
        row.frame = static_cast<std::uint64_t>(rows.integer(fields, frame));
        if (row.frame != done.size()) throw fail("frame " + std::to_string(row.frame) + " where frame " + std::to_string(done.size()) + " was due");
        row.time = rows.number(fields, time);
        const std::optional<FrameStatus> known = from_string<FrameStatus>(fields[status]);
        if (!known) throw fail("unknown status '" + fields[status] + "'");
        row.status = *known;
        row.recovered = rows.integer(fields, recovered) != 0;
        row.new_key_frame = rows.integer(fields, key_frame) != 0;
        if (!fields[nid].empty()) row.final_nid = rows.number(fields, nid);
        if (!fields[overlap].empty()) row.overlap = rows.number(fields, overlap);
        row.iterations = static_cast<int>(rows.integer(fields, iterations));
        row.evaluations = static_cast<int>(rows.integer(fields, evaluations));
        if (row.status == FrameStatus::tracked) row.world_from_camera = read_pose(pose);
        row.key_frame_due = rows.integer(fields, due) != 0;
        if (!fields[key_pose[0]].empty()) row.key_frame_pose = read_pose(key_pose);
        done.push_back(std::move(row));
    }
    return TrackingLog(std::move(file));
}

void TrackingLog::append(const TrackingRow& row) {
    std::string text = std::to_string(row.frame) + ',' + shortest_decimal(row.time) + ',' + to_string(row.status) + ',' + (row.recovered ? "1," : "0,") +
                       (row.new_key_frame ? "1," : "0,");
    text += (row.final_nid ? shortest_decimal(*row.final_nid) : std::string()) + ',';
    text += (row.overlap ? shortest_decimal(*row.overlap) : std::string()) + ',';
    text += std::to_string(row.iterations) + ',' + std::to_string(row.evaluations);
    const auto add_pose = [&](const std::optional<Eigen::Isometry3d>& pose) {
        if (!pose) {
            text += ",,,,,,,";
            return;
        }
        const Eigen::Vector3d t = pose->translation();
        const Eigen::Quaterniond q(pose->linear());
        for (const double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
            text += ',';
            text += shortest_decimal(v);
        }
    };
    add_pose(row.world_from_camera);
    text += row.key_frame_due ? ",1" : ",0";
    add_pose(row.key_frame_pose);
    text += '\n';
    file_.append(text);
    // Each frame on disk when it is done (a write per frame is nothing next to tracking it): a
    // run killed outright loses at most the frame it was on.
    file_.flush();
}

}  // namespace a4d
