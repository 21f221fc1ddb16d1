#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : require
#include "nid.h"

// One invocation per key-frame pixel: transform, project, sample the live image bilinearly with
// the exact derivative of the interpolant, spread (reference, live) over 4×4 bins with cubic
// B-spline weights, and add the joint histogram and its six pose derivatives into a workgroup
// copy in shared memory; the workgroup then adds its copy to the global one. The CPU turns the
// 7 small histograms into NID and its gradient (nid.cpp, nid_from_histograms).
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kBins = 16;

layout(std430, set = 0, binding = 0) readonly buffer Key { NidKeyPoint key[]; };
layout(std430, set = 0, binding = 1) readonly buffer Live { float live[]; };
// [0, 7·bins²): joint then derivatives 0..5, each bins² (reference-major); then the count.
layout(std430, set = 0, binding = 2) buffer Histograms { float histograms[]; };
layout(push_constant) uniform Push { NidPush pc; };

const uint kBins2 = kBins * kBins;
shared float local_histograms[7 * kBins2];
shared uint local_count;

#include "nid_common.glsl"

void main() {
    camera = pc;
    uint lane = gl_LocalInvocationID.x;
    for (uint i = lane; i < 7u * kBins2; i += gl_WorkGroupSize.x) local_histograms[i] = 0.0;
    if (lane == 0u) local_count = 0u;
    barrier();

    uint index = gl_GlobalInvocationID.x;
    float intensity;
    float dl[6];
    if (index < pc.point_count && sample_live(key[index].point_and_intensity.xyz, intensity, dl)) {
        int ref_first, live_first;
        vec4 ref_weight, live_weight, ref_unused, live_derivative;
        spline(key[index].point_and_intensity.w, ref_first, ref_weight, ref_unused);
        spline(intensity, live_first, live_weight, live_derivative);
        atomicAdd(local_count, 1u);
        for (int a = 0; a < 4; ++a) {
            uint row = uint(ref_first + a) * kBins;
            for (int c = 0; c < 4; ++c) {
                uint bin = row + uint(live_first + c);
                atomicAdd(local_histograms[bin], ref_weight[a] * live_weight[c]);
                float d = ref_weight[a] * live_derivative[c];
                for (int k = 0; k < 6; ++k) atomicAdd(local_histograms[(1u + uint(k)) * kBins2 + bin], d * dl[k]);
            }
        }
    }
    barrier();
    for (uint i = lane; i < 7u * kBins2; i += gl_WorkGroupSize.x) {
        float value = local_histograms[i];
        if (value != 0.0) atomicAdd(histograms[i], value);
    }
    if (lane == 0u && local_count > 0u) atomicAdd(histograms[7u * kBins2], float(local_count));
}
