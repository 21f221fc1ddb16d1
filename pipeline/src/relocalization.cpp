#include "attention4d/pipeline/relocalization.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "attention4d/core/error.hpp"
#include "attention4d/localization/nid_tracker.hpp"

namespace a4d {

namespace {

// Two candidates ended at the same pose: within this of each other.
constexpr double kSameTranslation = 0.03;  // metres
constexpr double kSameAngle = 2.0;          // degrees
// A pose elsewhere (beyond these) scoring within kCloseNid of the best makes the best doubtful.
constexpr double kElsewhereTranslation = 0.10, kElsewhereAngle = 5.0, kCloseNid = 0.01;

double angle_deg(const Pose& a, const Pose& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / 3.14159265358979323846;
}

}  // namespace

Relocalization relocalize(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& intrinsics,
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
    std::vector<TrackingResult> tracked;
    double best_nid_seen = 1.0;
    const int candidates = std::max(1, o.hint_candidates);
    for (int c = 0; c < candidates; ++c) {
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
        config.kernel = nid_kernel_named(o.nid_kernel);
        NidTracker tracker(context, renderer, map, intrinsics, config);
        const TrackingResult result = tracker.track(frame, time, guess);
        best_nid_seen = std::min(best_nid_seen, result.quality.final_nid);
        if (result.status != TrackingStatus::tracked) continue;
        tracked.push_back(result);
        if (!best || result.quality.final_nid < best->quality.final_nid) best = result;
    }
    if (!best) {
        char message[320];
        std::snprintf(message, sizeof message,
                      "relocalization: none of %d poses within the hint's bounds matches the first frame (best NID %.3f): try more "
                      "--hint-candidates, a closer --initial-pose, or wider --hint-radius/--hint-angle",
                      candidates, best_nid_seen);
        throw Error(message);
    }
    Relocalization answer;
    answer.world_from_camera = best->world_from_camera;
    answer.final_nid = best->quality.final_nid;
    answer.candidates = candidates;
    answer.tracked = static_cast<int>(tracked.size());
    std::optional<TrackingResult> elsewhere;  // the best pose that is not the best's
    for (const TrackingResult& r : tracked) {
        const double apart = (r.world_from_camera.translation() - best->world_from_camera.translation()).norm();
        const double turned = angle_deg(r.world_from_camera, best->world_from_camera);
        if (apart <= kSameTranslation && turned <= kSameAngle) ++answer.agreeing;
        if ((apart > kElsewhereTranslation || turned > kElsewhereAngle) && (!elsewhere || r.quality.final_nid < elsewhere->quality.final_nid)) elsewhere = r;
    }
    char doubt[400] = "";
    if (elsewhere && elsewhere->quality.final_nid - best->quality.final_nid < kCloseNid) {
        std::snprintf(doubt, sizeof doubt,
                      "the first frame's pose is doubtful: a pose %.2f m and %.1f deg from it scores nearly as well (NID %.3f against "
                      "%.3f): give a closer --initial-pose",
                      (elsewhere->world_from_camera.translation() - best->world_from_camera.translation()).norm(),
                      angle_deg(elsewhere->world_from_camera, best->world_from_camera), elsewhere->quality.final_nid, best->quality.final_nid);
    } else if (candidates > 1 && answer.agreeing < 2) {
        std::snprintf(doubt, sizeof doubt,
                      "the first frame's pose is doubtful: only one of %d candidates (%d matched) ended there (NID %.3f): try more "
                      "--hint-candidates or a closer --initial-pose",
                      candidates, answer.tracked, best->quality.final_nid);
    }
    answer.doubt = doubt;
    if (!o.quiet) {
        std::printf("relocalized the first frame %.3f m and %.2f deg from the hint (final NID %.3f)\n",
                    (best->world_from_camera.translation() - hint.translation()).norm(),
                    Eigen::AngleAxisd(hint.linear().transpose() * best->world_from_camera.linear()).angle() * 180.0 / 3.14159265358979323846,
                    best->quality.final_nid);
    }
    return answer;
}

}  // namespace a4d
