// Stage 3 of `a4d process`: what a researcher reads. events.csv (the recording's events on the
// video's clock), then from the mapped gaze: fixations in the world frame and their targets
// (fixations.csv), the AOI metrics (aoi_metrics.csv), attention as float pages, heatmaps and
// baked models (attention/), the overlay video, and summary.json with the books: every sample
// that went in came out with a status. docs/outputs.md lists every file and column.
#pragma once

#include <cstdint>

#include "attention4d/pipeline/map_gaze.hpp"

namespace a4d {

// events.csv from the recording's events (none: no file is written); returns how many.
std::uint64_t copy_events(const Recording& recording, const ProcessOptions& options, RunState& run);

// Everything after the gaze rows, then summary.json and profile.json. Throws AccountingError when
// the rows do not add up to the samples read (the outputs are written by then). The gaze's
// attention is taken out of it as its files are written (held once at the end of a long run).
void write_outputs(const Recording& recording, RunScene& scene, const FrameTrack& frames, GazeMapping& gaze, std::uint64_t events,
                   const ProcessOptions& options, RunState& run);

}  // namespace a4d
