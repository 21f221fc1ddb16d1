// The camera found anywhere in the map: one frame's pose searched over the whole map, for a first
// frame nobody gave a pose for and for a camera lost longer than the tracker's local recovery
// reaches. Coarse to fine: every candidate of search_candidates.hpp is rendered at a tiny size
// (side by side, one submission for many) and scored by NID against the frame shrunk to that
// size; the neighbourhoods of the best distinct ones are scored again, finer; the best few of
// those are tracked at the tracking size (NidTracker, its absolute and relative loss tests). The
// answer is trusted only when it is tracked and clearly better than the best pose elsewhere —
// never a silent wrong start: a bland or repeating view is named ambiguous instead.
#pragma once

#include <optional>
#include <string>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_evaluator.hpp"
#include "attention4d/localization/search_candidates.hpp"

namespace a4d {

class Context;
class OffscreenRenderer;

struct MapSearchOptions {
    SearchGrid grid;
    std::uint32_t coarse_width = 64;  // every candidate is scored at this width
    std::uint32_t fine_width = 128;   // and the neighbourhoods of the best at this one
    // Distinct best coarse candidates whose neighbourhoods are scored; 0: two an orientation
    // (24 with the camera's up known, 72 without). At 64 px NID tells places apart only roughly:
    // on the synth's static walk without the IMU the candidate nearest the truth (0.36 m, 7°
    // off) ranked 56th of 3,456.
    int kept_coarse = 0;
    // Distinct best of those tracked at the tracking size (three times as many at most while none
    // of them is tracked).
    int refined = 6;
    double neighbourhood_step = 0.2;  // metres across `up` ...
    double neighbourhood_turn_deg = 10;  // ... and degrees of heading and pitch
    // Poses farther apart than this are different poses (the runner-up must be one).
    double distinct_translation = 0.10;
    double distinct_angle_deg = 5;
    // The best's final NID must be below the best other pose's by at least this.
    double margin = 0.01;
    // The tracked stage at this width at most: a wider tracking size (the feature baseline's
    // 960 px) is the run's own tracker's to refine, from the pose found here.
    std::uint32_t max_track_width = 320;
    std::optional<NidKernel> kernel;  // the tracker's (none: the device's default)
};

struct MapSearchResult {
    bool found = false;  // tracked, and clearly better than any other pose
    Pose world_from_camera = Pose::Identity();  // the best tracked pose (also when not found)
    double nid = 1;                             // its final NID
    std::optional<double> runner_up_nid;        // the best different pose's
    double runner_up_distance_m = 0, runner_up_angle_deg = 0;
    std::size_t positions = 0, candidates = 0;  // positions; candidates scored coarse (× orientations)
    int refined = 0, tracked = 0;               // tracked at full size; that passed the loss tests
    double seconds = 0;
    std::string why;  // when not found: what was seen
};

// `live`: the frame, undistorted to `tracking` and grey, as the tracker takes it.
MapSearchResult search_map(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& tracking,
                           const GreyImage& live, double time, const MapSearchOptions& options = {});

}  // namespace a4d
