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
    const auto pose = sample_at(time);
    if (!pose) return std::nullopt;
    return pose->world_from_object;
}

std::optional<TrackPose> PoseTrack::sample_at(double time) const {
    if (samples_.empty()) return std::nullopt;
    // The first sample after `time` (or at it) and the one before.
    const auto after = std::lower_bound(samples_.begin(), samples_.end(), time, [](const StampedPose& s, double t) { return s.time < t; });
    const std::size_t next = static_cast<std::size_t>(after - samples_.begin());
    const bool has_next = next < samples_.size(), has_previous = next > 0;
    if (has_next && std::abs(samples_[next].time - time) <= kSameTime) return TrackPose{samples_[next].pose, PoseOrigin::measured};
    if (has_previous && std::abs(samples_[next - 1].time - time) <= kSameTime) return TrackPose{samples_[next - 1].pose, PoseOrigin::measured};
    if (has_next && has_previous && samples_[next].time - samples_[next - 1].time <= max_gap_) {
        Eigen::Isometry3d pose;
        if (interpolate_pose(samples_, time, pose, max_gap_)) return TrackPose{pose, PoseOrigin::interpolated};
    }
    if (horizon_ <= 0) {
        // No prediction: a sample vouches for half a gap beyond the ends, held.
        if (!has_previous && samples_.front().time - time <= 0.5 * max_gap_) return TrackPose{samples_.front().pose, PoseOrigin::held};
        if (!has_next && time - samples_.back().time <= 0.5 * max_gap_) return TrackPose{samples_.back().pose, PoseOrigin::held};
        return std::nullopt;
    }
    // Outside the samples or inside a long gap: from the nearer sighting, within the horizon.
    const double since = has_previous ? time - samples_[next - 1].time : 1e300;
    const double until = has_next ? samples_[next].time - time : 1e300;
    if (std::min(since, until) > horizon_) return std::nullopt;
    return predict(since <= until ? next - 1 : next, time);
}

TrackPose PoseTrack::predict(std::size_t index, double time) const {
    const StampedPose& from = samples_[index];
    const int side = time >= from.time ? -1 : 1;  // the samples behind the prediction's start
    // The neighbours on that side within the velocity window, not across a gap.
    std::size_t far = index;
    while (true) {
        const std::ptrdiff_t candidate = static_cast<std::ptrdiff_t>(far) + side;
        if (candidate < 0 || candidate >= static_cast<std::ptrdiff_t>(samples_.size())) break;
        const StampedPose& c = samples_[static_cast<std::size_t>(candidate)];
        if (std::abs(c.time - from.time) > kVelocityWindow || std::abs(c.time - samples_[far].time) > max_gap_) break;
        far = static_cast<std::size_t>(candidate);
    }
    const std::size_t lo = std::min(index, far), hi = std::max(index, far);
    if (hi == lo || samples_[hi].time - samples_[lo].time < 0.02) return {from.pose, PoseOrigin::held};
    // Linear velocity: the least-squares slope of the positions over the window (tag poses
    // jitter); angular: the rotation from its first to its last sample.
    double mean_t = 0;
    Eigen::Vector3d mean_p = Eigen::Vector3d::Zero();
    const double n = static_cast<double>(hi - lo + 1);
    for (std::size_t k = lo; k <= hi; ++k) mean_t += samples_[k].time / n, mean_p += samples_[k].pose.translation() / n;
    double stt = 0;
    Eigen::Vector3d stp = Eigen::Vector3d::Zero();
    for (std::size_t k = lo; k <= hi; ++k) {
        const double dt = samples_[k].time - mean_t;
        stt += dt * dt;
        stp += dt * (samples_[k].pose.translation() - mean_p);
    }
    const Eigen::Vector3d velocity = stp / stt;
    const Eigen::AngleAxisd turn(samples_[hi].pose.linear() * samples_[lo].pose.linear().transpose());
    const Eigen::Vector3d angular = turn.axis() * turn.angle() / (samples_[hi].time - samples_[lo].time);  // world frame
    const double dt = time - from.time;
    TrackPose out;
    out.origin = PoseOrigin::predicted;
    out.world_from_object = from.pose;
    out.world_from_object.translation() = from.pose.translation() + velocity * dt;
    const Eigen::Vector3d rotation = angular * dt;
    if (rotation.norm() > 0) {
        out.world_from_object.linear() = Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix() * from.pose.linear();
    }
    return out;
}

PoseTrack PoseTrack::smoothed(double window) const {
    PoseTrack out(max_gap_, horizon_);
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
