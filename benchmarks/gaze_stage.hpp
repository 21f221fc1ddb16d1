// Stage "gaze": gaze samples per second end to end (pose and gaze pixel in, exact hit out) on the
// bundled room and on 100k- and 1M-triangle meshes, with Embree casting the same rays on one
// thread as the baseline. Metrics per case (bundled, tri_100k, tri_1m):
//   samples_per_s      gaze samples looked up per second (batches of 256)
//   foveal_samples_per_s  foveal attention (σ = 1°, 31×31 windows, 64 per batch) per second,
//                      over the same samples (the hit lookup not included)
//   embree_rays_per_s  Embree single-ray throughput on the same rays
//   embree_build_ms    Embree's BVH build
//   agreement          share of samples whose hit (object and triangle, or a miss) equals Embree's
#pragma once

#include <vector>

#include "bench_record.hpp"

namespace a4d {
class Context;
}

namespace a4d::bench {

std::vector<BenchRecord> run_gaze_stage(Context& context, const BenchOptions& options);

}  // namespace a4d::bench
