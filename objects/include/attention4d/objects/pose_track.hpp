// An object's pose over time, from whatever measured it (tags seen in frames, a pose stream, a
// motion-capture export): sorted samples, interpolated at any time in between — linear in
// position, spherical-linear in rotation — but never across a gap longer than the source can
// vouch for, and never extrapolated: within half a gap beyond the first or last sample the
// object holds that sample's pose, further out it has no pose (it is absent).
#pragma once

#include <optional>
#include <vector>

#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

class PoseTrack {
public:
    // `max_gap`: the longest interval, seconds, across which two samples are interpolated.
    explicit PoseTrack(double max_gap = 0.5) : max_gap_(max_gap) {}

    // Samples may come in any order; a sample at the time of an existing one replaces it.
    void add(double time, const Eigen::Isometry3d& world_from_object, double confidence = 1.0);

    // The pose at `time`; nullopt inside a gap, or more than half a gap before the first sample or
    // after the last.
    std::optional<Eigen::Isometry3d> at(double time) const;

    // A copy averaged over a centred window of `window` seconds (positions by their mean,
    // rotations by the normalized sum of aligned quaternions), each sample weighted by its
    // confidence: tag poses jitter by a millimetre or two from frame to frame.
    PoseTrack smoothed(double window) const;

    std::size_t size() const { return samples_.size(); }
    bool empty() const { return samples_.empty(); }
    const Trajectory& samples() const { return samples_; }
    double max_gap() const { return max_gap_; }

private:
    Trajectory samples_;  // sorted by time
    std::vector<double> confidence_;
    double max_gap_;
};

}  // namespace a4d
