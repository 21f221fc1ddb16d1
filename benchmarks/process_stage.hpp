// `a4d bench process`: the whole job on a synthetic recording at the bundled demo's resolution
// (1920×1080, 25 fps, 100 Hz gaze; `a4d synth`), at two tracking widths. Reports the real-time
// factor (recording duration / wall time — its baseline is the recording itself), the share of
// each stage, and the trajectory's error against the truth, so speed is never bought with
// accuracy unseen.
#pragma once

#include <vector>

#include "bench_record.hpp"

namespace a4d::bench {

std::vector<BenchRecord> run_process_stage(const BenchOptions& options);

}  // namespace a4d::bench
