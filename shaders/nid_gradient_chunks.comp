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

#define A4D_NID_TEXEL_BUFFERS
layout(set = 0, binding = 0) uniform samplerBuffer key;   // NidKeyPoint as RGBA32F texels
layout(set = 0, binding = 1) uniform samplerBuffer live;  // the live image's 2 × 2 neighbourhoods, RGBA32F
layout(std430, set = 0, binding = 2) readonly buffer Chunks { NidChunk chunks[]; };
// For each first reference bin r and first live bin l (bins − 3 of each), four RGBA32F texels:
// texel c holds C[r + a][l + c] for a = 0..3, the coefficients a point with that support meets.
layout(set = 0, binding = 3) uniform samplerBuffer coefficient_blocks;
layout(std430, set = 0, binding = 4) writeonly buffer Gradients { float gradients[]; };     // 6 a chunk
layout(push_constant) uniform Push { NidPush pc; };

#include "nid_common.glsl"

void main() {
    camera = pc;
    uint chunk_index = gl_GlobalInvocationID.x;
    if (chunk_index >= pc.point_count) return;  // point_count carries the chunk count here
    NidChunk chunk = chunks[chunk_index];
    uint block_row = chunk.first_reference_bin * (kBins - 3u);  // the chunk's points share their reference bins
    float sum[6] = float[6](0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (uint n = 0u; n < chunk.point_count; ++n) {
        vec4 entry = texelFetch(key, int(chunk.first_point + n));
        float intensity;
        float dl[6];
        if (!sample_live(entry.xyz, intensity, dl)) continue;
        int ref_first, live_first;
        vec4 ref_weight, live_weight, unused, live_derivative;
        spline(entry.w, ref_first, ref_weight, unused);
        spline(intensity, live_first, unused, live_derivative);
        int block = int(4u * (block_row + uint(live_first)));
        float g = live_derivative.x * dot(ref_weight, texelFetch(coefficient_blocks, block)) +
                  live_derivative.y * dot(ref_weight, texelFetch(coefficient_blocks, block + 1)) +
                  live_derivative.z * dot(ref_weight, texelFetch(coefficient_blocks, block + 2)) +
                  live_derivative.w * dot(ref_weight, texelFetch(coefficient_blocks, block + 3));
        for (uint k = 0u; k < 6u; ++k) sum[k] += g * dl[k];
    }
    for (uint k = 0u; k < 6u; ++k) gradients[chunk_index * 6u + k] = sum[k];
}
