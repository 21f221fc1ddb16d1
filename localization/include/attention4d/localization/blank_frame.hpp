// A frame with nothing to match against the map: black (a hand over the lens, a lens cap), white
// (saturated) or one flat colour. Tracking it can only fail — slowly, through the whole recovery
// search, its NID flat at 1 — so the pipeline says "blank" and leaves the pose to the IMU.
#pragma once

#include "attention4d/localization/nid.hpp"

namespace a4d {

// True when the middle 96% of the frame's intensities (pixels in [0, 1]) spans less than
// `min_spread`. The default, 8 grey levels of 255, is four times a covered lens's sensor noise
// (σ ≈ 2) and a tenth of what vignetting alone spreads a plain lit wall over.
bool is_blank_frame(const GreyImage& frame, double min_spread = 8.0 / 255.0);

}  // namespace a4d
