#include "attention4d/objects/pose_track.hpp"

#include <algorithm>
#include <cmath>

namespace a4d {

void PoseTrack::add(double time, const Eigen::Isometry3d& world_from_object, double confidence) {
    const auto it = std::lower_bound(samples_.begin(), samples_.end(), time,
                                     [](const StampedPose& s, double t) { return s.time < t; });
    const auto index = it - samples_.begin();
    if (it != samples_.end() && it->time == time) {
        it->pose = world_from_object;
        confidence_[static_cast<std::size_t>(index)] = confidence;
        return;
    }
    samples_.insert(it, {time, world_from_object});
    confidence_.insert(confidence_.begin() + index, confidence);
}

std::optional<Eigen::Isometry3d> PoseTrack::at(double time) const {
    if (samples_.empty()) return std::nullopt;
    // A sample vouches for half a gap around it: held, not extrapolated, just beyond the ends.
    if (time < samples_.front().time) {
        return samples_.front().time - time <= 0.5 * max_gap_ ? std::optional(samples_.front().pose) : std::nullopt;
    }
    if (time > samples_.back().time) {
        return time - samples_.back().time <= 0.5 * max_gap_ ? std::optional(samples_.back().pose) : std::nullopt;
    }
    Eigen::Isometry3d pose;
    if (!interpolate_pose(samples_, time, pose, max_gap_)) return std::nullopt;  // inside a gap
    return pose;
}

PoseTrack PoseTrack::smoothed(double window) const {
    PoseTrack out(max_gap_);
    if (!(window > 0)) {
        out.samples_ = samples_;
        out.confidence_ = confidence_;
        return out;
    }
    std::size_t first = 0, last = 0;  // the window [first, last) around sample i
    for (std::size_t i = 0; i < samples_.size(); ++i) {
        const double t = samples_[i].time;
        while (samples_[first].time < t - 0.5 * window) ++first;
        while (last < samples_.size() && samples_[last].time <= t + 0.5 * window) ++last;
        const Eigen::Quaterniond reference(samples_[i].pose.linear());
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        Eigen::Vector4d rotation = Eigen::Vector4d::Zero();
        double weight = 0;
        for (std::size_t j = first; j < last; ++j) {
            // Never average across a gap: the object may have been moved while unseen.
            if (std::abs(samples_[j].time - t) > max_gap_) continue;
            const double w = std::max(confidence_[j], 1e-9);
            Eigen::Quaterniond q(samples_[j].pose.linear());
            if (q.dot(reference) < 0) q.coeffs() = -q.coeffs();
            position += w * samples_[j].pose.translation();
            rotation += w * q.coeffs();
            weight += w;
        }
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = Eigen::Quaterniond(rotation / weight).normalized().toRotationMatrix();
        pose.translation() = position / weight;
        out.samples_.push_back({t, pose});
        out.confidence_.push_back(confidence_[i]);
    }
    return out;
}

}  // namespace a4d
