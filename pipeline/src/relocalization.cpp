#include "attention4d/pipeline/relocalization.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>

#include "attention4d/core/error.hpp"
#include "attention4d/localization/nid_tracker.hpp"

namespace a4d {

Pose relocalize(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& intrinsics,
                const GreyImage& frame, double time, const Pose& hint, const ProcessOptions& o) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto in_ball = [&] {
        Eigen::Vector3d v;
        do v = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        while (v.squaredNorm() > 1.0);
        return v;
    };
    std::optional<TrackingResult> best;
    for (int c = 0; c < std::max(1, o.hint_candidates); ++c) {
        Pose guess = hint;
        if (c > 0) {
            const Eigen::Vector3d axis_angle = in_ball() * (o.hint_angle_deg * 3.14159265358979323846 / 180.0);
            Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
            if (axis_angle.norm() > 0) turn.linear() = Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
            guess = hint * turn;
            guess.translation() += in_ball() * o.hint_radius_m;
        }
        // Each start alone (its own key frame at its guess), without the tracker's own recovery
        // search: the scatter is the search.
        NidTrackerConfig config;
        config.recover = false;
        NidTracker tracker(context, renderer, map, intrinsics, config);
        const TrackingResult result = tracker.track(frame, time, guess);
        if (result.status == TrackingStatus::tracked && (!best || result.quality.final_nid < best->quality.final_nid)) best = result;
    }
    if (!best) throw Error("relocalization: no pose within the hint's bounds matches the first frame (widen --hint-radius/--hint-angle?)");
    if (!o.quiet) {
        std::printf("relocalized the first frame %.3f m and %.2f deg from the hint (final NID %.3f)\n",
                    (best->world_from_camera.translation() - hint.translation()).norm(),
                    Eigen::AngleAxisd(hint.linear().transpose() * best->world_from_camera.linear()).angle() * 180.0 / 3.14159265358979323846,
                    best->quality.final_nid);
    }
    return best->world_from_camera;
}

}  // namespace a4d
