// The first frame's pose from a hint (--initial-pose with --hint-radius/--hint-angle): the frame is
// tracked from poses scattered around the hint — the hint itself, then seeded random offsets
// within the radius and angle (deterministic) — each with a fresh tracker, and the best match
// (tracked, lowest final NID) is taken. A match is doubtful when it is alone — no other
// candidate ended at it — or when a pose elsewhere scores nearly as well: a bland or repetitive
// view, or a hint too far off.
#pragma once

#include <string>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/localization/live_frame.hpp"
#include "attention4d/pipeline/process.hpp"

namespace a4d {

// The search's answer, and why it may be wrong: empty `doubt` when several candidates agree on
// the best pose and no other pose scores nearly as well; else what was seen (for the run's
// warnings), with what to do about it.
struct Relocalization {
    Pose world_from_camera = Pose::Identity();
    double final_nid = 1;
    int candidates = 0, tracked = 0, agreeing = 0;  // tried; that passed the loss test; that ended at the best pose
    std::string doubt;
};

// Throws a4d::Error when no candidate is tracked (with the best NID seen and what to try). Prints
// where it landed unless options.quiet.
Relocalization relocalize(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& intrinsics,
                          const GreyImage& frame, double time, const Pose& hint, const ProcessOptions& options);

}  // namespace a4d
