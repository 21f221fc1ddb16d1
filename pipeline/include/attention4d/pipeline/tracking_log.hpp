// tracking.csv: one row per scene video frame, written as the frame is done — the run's record of
// what each frame gave, and what `a4d process --resume` continues from. Columns:
//   frame, time_s                     the frame (0-based, in decode order) and its time
//   status                            tracked, lost, blank (nothing to see: a covered lens),
//                                     not_located (before anchor tags were seen), undecodable
//                                     (the decoder gave no picture)
//   recovered, new_key_frame          0/1: the tracker's recovery search found it; a key frame was rendered
//   final_nid, overlap, iterations, evaluations   the match (empty/0 unless tracked or lost)
//   tx, ty, tz, qx, qy, qz, qw        camera → world of tracked frames (empty otherwise), in numbers
//                                     that read back to the same doubles: a resumed run replays the
//                                     poses as they were tracked
//   key_frame_due                     0/1: the localizer will render a new key frame for the next frame
//   key_tx … key_qw                   the pose the localizer rendered its key frame at in this frame
//                                     (empty: it kept the one it had) — with key_frame_due, what a
//                                     resumed run restores it to
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/row_file.hpp"
#include "attention4d/pipeline/frame_status.hpp"

namespace a4d {

struct TrackingRow {
    std::uint64_t frame = 0;
    double time = 0;
    FrameStatus status = FrameStatus::lost;
    bool recovered = false, new_key_frame = false;
    std::optional<double> final_nid, overlap;  // empty: no match was tried
    int iterations = 0, evaluations = 0;
    std::optional<Eigen::Isometry3d> world_from_camera;  // tracked frames
    bool key_frame_due = false;
    std::optional<Eigen::Isometry3d> key_frame_pose;     // rendered in this frame
};

class TrackingLog {
public:
    // A new tracking.csv (header only).
    explicit TrackingLog(const std::string& path);
    // An existing one to continue: its whole rows go to `done` (checked: frames 0, 1, 2, … in
    // order, known statuses, a pose on each tracked row); a part row at its end is cut off.
    // Throws a4d::Error naming the file and line when it is not one this version wrote.
    static TrackingLog resume(const std::string& path, std::vector<TrackingRow>& done);

    // Writes the row through to the file (throws a4d::Error naming it when the disk refuses).
    void append(const TrackingRow& row);

private:
    explicit TrackingLog(RowFile file) : file_(std::move(file)) {}
    RowFile file_;
};

}  // namespace a4d
