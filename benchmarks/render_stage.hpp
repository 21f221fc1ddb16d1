// Stage "render": the ID render pass at 640×480 on the bundled scene and on generated meshes of
// 100k and 1M triangles. Metrics per case:
//   gpu_ms              the pass on the GPU (timestamps)
//   wall_ms             render + readback of a 9×9 gaze patch, submit to results on the CPU
//   wall_full_readback_ms  render + readback of every target, whole image
//   tile32_wall_ms      render + readback of only a 32×32 window around the centre (cropped
//                       intrinsics): what one gaze lookup costs when it renders just its tile
//   embree_ms           baseline: Embree casting one ray per pixel (1 thread), same view
//   speedup_vs_embree   embree_ms / wall_full_readback_ms (both give a whole primitive-id image)
#pragma once

#include <vector>

#include "bench_record.hpp"

namespace a4d {
class Context;
}

namespace a4d::bench {

std::vector<BenchRecord> run_render_stage(Context& context, const BenchOptions& options);

}  // namespace a4d::bench
