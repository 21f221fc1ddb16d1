// Stage "nid": one NID + 6-DoF gradient evaluation at 16 bins on a key frame of the bundled room
// at 160×120, 320×240 and 640×480 (every pixel with depth). Metrics per case:
//   gpu_ms            the histogram kernel between GPU timestamps
//   wall_ms           push, dispatch, wait, read back the histograms, NID and gradient on the CPU
//   cpu_ref_ms        baseline: the double-precision CPU reference, 2 threads, same data
//   ratio_gpu_to_cpu  wall_ms / cpu_ref_ms (below 1: the GPU path is faster)
//   native_cpu_ms     baseline: the single-precision CPU kernel (nid_native.hpp), 2 threads —
//                     the fastest CPU code for the same histograms, what a CPU driver competes with
//   ratio_to_native   wall_ms / native_cpu_ms (on lavapipe, how far the shader is from the CPU's best)
// and at 320×240, tracking a walk of frames 1 cm / 0.5° apart from the previous pose:
//   evals_per_frame   NID + gradient evaluations per tracked frame (both pyramid levels)
//   track_fps         tracked frames per second (key-frame renders, pyramid, BFGS included), with
//                     the device's default kernel (nid_evaluator.hpp: native-cpu on a CPU device)
//   evals_per_frame_shader, track_fps_shader   the same with the Vulkan kernel, where that is not
//                     the default
#pragma once

#include <vector>

#include "bench_record.hpp"

namespace a4d {
class Context;
}

namespace a4d::bench {

std::vector<BenchRecord> run_nid_stage(Context& context, const BenchOptions& options);

}  // namespace a4d::bench
