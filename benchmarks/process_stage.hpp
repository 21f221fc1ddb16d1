// `a4d bench process`: the whole job on synthetic recordings (`a4d synth`, 25 fps, 100 Hz gaze):
// the walk round the demo room at the bundled demo's resolution (1920×1080) at two tracking
// widths; and the field case (1280×720): photographs on the walls, floor and poster, a scanned
// map, the board carried, a person walking, looks away at up to ~200°/s — where photographs are
// found (--photos, the shared data). Reports the real-time factor (recording duration / wall
// time — its baseline is the recording itself), each stage's share, NID evaluations a frame, and
// the trajectory's error against the truth, so speed is never bought with accuracy unseen.
#pragma once

#include <vector>

#include "bench_record.hpp"

namespace a4d::bench {

std::vector<BenchRecord> run_process_stage(const BenchOptions& options);

}  // namespace a4d::bench
