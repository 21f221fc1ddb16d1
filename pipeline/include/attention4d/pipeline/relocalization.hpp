// The first frame's pose from a hint (--initial-pose with --hint-radius/--hint-angle): the frame is
// tracked from poses scattered around the hint — the hint itself, then seeded random offsets
// within the radius and angle (deterministic) — each with a fresh tracker, and the best match
// (tracked, lowest final NID) is taken.
#pragma once

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/localization/live_frame.hpp"
#include "attention4d/pipeline/process.hpp"

namespace a4d {

// Throws a4d::Error when no candidate is tracked. Prints where it landed unless options.quiet.
Pose relocalize(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& intrinsics,
                const GreyImage& frame, double time, const Pose& hint, const ProcessOptions& options);

}  // namespace a4d
