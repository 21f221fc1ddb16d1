#version 460
#extension GL_GOOGLE_include_directive : require
#include "nid.h"
#include "nid_chunks.h"

// The atomic-free NID path's gradient, once the joint histogram is known. NID's gradient is
// linear in the derivative histograms, with coefficients C that the joint histogram alone sets
// (nid_gradient_coefficients in localization/src/nid.cpp); so each point adds
// ∂l/∂ξ · Σ_a,c C[r + a][l + c] · w_r[a] · w'_l[c] to six sums, where the histogram kernel keeps
// 6 × 4 × bins of them an invocation (private arrays that a CPU driver keeps in memory).
// One invocation per chunk of nid_chunks.comp; the host adds the chunks' six sums.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kBins = 16;

layout(std430, set = 0, binding = 0) readonly buffer Key { NidKeyPoint key[]; };
layout(std430, set = 0, binding = 1) readonly buffer Live { float live[]; };
layout(std430, set = 0, binding = 2) readonly buffer Chunks { NidChunk chunks[]; };
layout(std430, set = 0, binding = 3) readonly buffer Coefficients { float coefficients[]; };  // bins × bins
layout(std430, set = 0, binding = 4) writeonly buffer Gradients { float gradients[]; };     // 6 a chunk
layout(push_constant) uniform Push { NidPush pc; };

#include "nid_common.glsl"

void main() {
    uint chunk_index = gl_GlobalInvocationID.x;
    if (chunk_index >= pc.point_count) return;  // point_count carries the chunk count here
    NidChunk chunk = chunks[chunk_index];
    uint row = chunk.first_reference_bin * kBins;  // the chunk's points share their reference bins
    float sum[6] = float[6](0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (uint n = 0u; n < chunk.point_count; ++n) {
        vec4 entry = key[chunk.first_point + n].point_and_intensity;
        float intensity;
        float dl[6];
        if (!sample_live(entry.xyz, intensity, dl)) continue;
        int ref_first, live_first;
        vec4 ref_weight, live_weight, unused, live_derivative;
        spline(entry.w, ref_first, ref_weight, unused);
        spline(intensity, live_first, unused, live_derivative);
        float g = 0.0;
        for (uint c = 0u; c < 4u; ++c) {
            uint at = row + uint(live_first) + c;
            vec4 column = vec4(coefficients[at], coefficients[at + kBins], coefficients[at + 2u * kBins], coefficients[at + 3u * kBins]);
            g += live_derivative[c] * dot(ref_weight, column);
        }
        for (uint k = 0u; k < 6u; ++k) sum[k] += g * dl[k];
    }
    for (uint k = 0u; k < 6u; ++k) gradients[chunk_index * 6u + k] = sum[k];
}
