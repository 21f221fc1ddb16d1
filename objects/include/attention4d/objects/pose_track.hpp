// An object's pose over time, from whatever measured it (tags seen in frames, a pose stream, a
// motion-capture export): sorted samples, interpolated at any time in between — linear in
// position, spherical-linear in rotation — but never across a gap longer than the source can
// vouch for.
//
// Outside the samples (before the first, after the last, or inside a gap too long to
// interpolate) a track with a prediction horizon carries the nearest sample on at the velocity
// of the samples next to it (constant velocity, forward after a sample and backward before one),
// for up to the horizon; without a known velocity (a lone sample) it holds that sample's pose.
// A track without a horizon (0) holds the end samples' poses for half a gap beyond the ends.
// Further out the object has no pose: it is absent.
#pragma once

#include <optional>
#include <vector>

#include "attention4d/objects/pose_origin.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

struct TrackPose {
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    PoseOrigin origin = PoseOrigin::measured;  // measured, interpolated, held or predicted
};

class PoseTrack {
public:
    // `max_gap`: the longest interval, seconds, across which two samples are interpolated.
    // `horizon`: how far, seconds, from the nearest sample a pose is predicted (0: none).
    explicit PoseTrack(double max_gap = 0.5, double horizon = 0) : max_gap_(max_gap), horizon_(horizon) {}

    // Samples may come in any order; a sample at the time of an existing one replaces it.
    void add(double time, const Eigen::Isometry3d& world_from_object, double confidence = 1.0);

    // The pose at `time` and how it was had; nullopt where the track cannot vouch for one.
    std::optional<TrackPose> sample_at(double time) const;
    std::optional<Eigen::Isometry3d> at(double time) const;

    // A copy averaged over a centred window of `window` seconds (positions by their mean,
    // rotations by the normalized sum of aligned quaternions), each sample weighted by its
    // confidence: tag poses jitter by a millimetre or two from frame to frame.
    PoseTrack smoothed(double window) const;

    std::size_t size() const { return samples_.size(); }
    bool empty() const { return samples_.empty(); }
    const Trajectory& samples() const { return samples_; }
    double max_gap() const { return max_gap_; }
    double horizon() const { return horizon_; }

    // Samples closer in time than this to `time` count as the measurement itself.
    static constexpr double kSameTime = 1e-3;
    // The velocity a prediction carries on: from the samples within this many seconds of the
    // sample it starts from (on that side, not across a gap).
    static constexpr double kVelocityWindow = 0.25;

private:
    // The pose `index`'s sample predicts `time` to be in, and whether a velocity carried it.
    TrackPose predict(std::size_t index, double time) const;

    Trajectory samples_;  // sorted by time
    std::vector<double> confidence_;
    double max_gap_;
    double horizon_;
};

}  // namespace a4d
