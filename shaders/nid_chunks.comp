#version 460
#extension GL_GOOGLE_include_directive : require
#include "nid.h"
#include "nid_chunks.h"

// The atomic-free NID path, pass 1: one invocation per chunk of key-frame points that share their
// four reference bins (the key frame is sorted by reference bin once, since its intensities do
// not change while the pose does). The invocation accumulates its points privately into a band
// of 4 reference bins × all live bins × 7 values and writes the band out; nid_reduce.comp sums
// the bands. On a CPU driver an atomic costs ~3.6 ns and was ~97% of the atomic kernel's time.
// kValues 7: the joint and the six derivative histograms; 1: the joint alone, the first pass of
// an evaluation whose gradient nid_gradient_chunks.comp sums after it.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kBins = 16;
layout(constant_id = 2) const uint kValues = 7;

#define A4D_NID_TEXEL_BUFFERS
layout(set = 0, binding = 0) uniform samplerBuffer key;   // NidKeyPoint as RGBA32F texels
layout(set = 0, binding = 1) uniform samplerBuffer live;  // the live image's 2 × 2 neighbourhoods, RGBA32F
layout(std430, set = 0, binding = 2) readonly buffer Chunks { NidChunk chunks[]; };
// Per chunk: kValues values × 4 band rows × bins, then (separately) the chunk's point count.
layout(std430, set = 0, binding = 3) writeonly buffer Bands { float bands[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Counts { float counts[]; };
layout(push_constant) uniform Push { NidPush pc; };

const uint kBand = 4u * kBins;

#include "nid_common.glsl"

void main() {
    uint chunk_index = gl_GlobalInvocationID.x;
    if (chunk_index >= pc.point_count) return;  // point_count carries the chunk count here
    NidChunk chunk = chunks[chunk_index];
    float acc[kValues * kBand];
    for (uint i = 0u; i < kValues * kBand; ++i) acc[i] = 0.0;
    uint valid = 0u;
    for (uint n = 0u; n < chunk.point_count; ++n) {
        vec4 entry = texelFetch(key, int(chunk.first_point + n));
        float intensity;
        float dl[6];
        if (!sample_live(entry.xyz, intensity, dl)) continue;
        int ref_first, live_first;
        vec4 ref_weight, live_weight, unused, live_derivative;
        spline(entry.w, ref_first, ref_weight, unused);  // ref_first == chunk.first_reference_bin
        spline(intensity, live_first, live_weight, live_derivative);
        ++valid;
        for (uint a = 0u; a < 4u; ++a) {
            for (uint c = 0u; c < 4u; ++c) {
                uint slot = a * kBins + uint(live_first) + c;
                acc[slot] += ref_weight[a] * live_weight[c];
                if (kValues == 1u) continue;
                float d = ref_weight[a] * live_derivative[c];
                for (uint k = 0u; k < 6u; ++k) acc[(1u + k) * kBand + slot] += d * dl[k];
            }
        }
    }
    uint base = chunk_index * kValues * kBand;
    for (uint i = 0u; i < kValues * kBand; ++i) bands[base + i] = acc[i];
    counts[chunk_index] = float(valid);
}
