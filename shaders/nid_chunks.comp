#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "nid.h"
#include "nid_chunks.h"

// The atomic-free NID path, pass 1: one invocation per chunk of key-frame points that share their
// four reference bins (the key frame is sorted by reference bin once, since its intensities do
// not change while the pose does). The invocation accumulates its points privately into a band
// of 4 reference bins × all live bins × kValues values and writes the band out; nid_reduce.comp
// (or, for the joint histogram alone, the host) sums the bands. On a CPU driver an atomic costs
// ~3.6 ns and was ~97% of the atomic kernel's time.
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

// w[c], and 0 outside 0..3.
float pick(vec4 w, int c) { return c == 0 ? w.x : c == 1 ? w.y : c == 2 ? w.z : c == 3 ? w.w : 0.0; }

void main() {
    camera = pc;
    uint chunk_index = gl_GlobalInvocationID.x;
    if (chunk_index >= pc.point_count) return;  // point_count carries the chunk count here
    NidChunk chunk = chunks[chunk_index];
    // Value v's live bin b: its four reference rows. Every index is a constant once the loops
    // over bins are unrolled (kBins is a specialization constant), so the accumulators are
    // registers and stack slots; indexed by the point's live bin they were an array in memory
    // that lavapipe reads and writes one lane at a time (16 of those a point took a quarter of
    // the pass).
    vec4 columns[kValues * kBins];
    [[unroll]] for (uint i = 0u; i < kValues * kBins; ++i) columns[i] = vec4(0.0);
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
        [[unroll]] for (uint b = 0u; b < kBins; ++b) {
            int c = int(b) - live_first;  // the point's weights reach live bins live_first .. + 3
            columns[b] += ref_weight * pick(live_weight, c);
            if (kValues == 1u) continue;
            vec4 d = ref_weight * pick(live_derivative, c);
            [[unroll]] for (uint k = 0u; k < 6u; ++k) columns[(1u + k) * kBins + b] += d * dl[k];
        }
    }
    uint base = chunk_index * kValues * kBand;
    [[unroll]] for (uint v = 0u; v < kValues; ++v)
        [[unroll]] for (uint b = 0u; b < kBins; ++b)
            [[unroll]] for (uint a = 0u; a < 4u; ++a) bands[base + v * kBand + a * kBins + b] = columns[v * kBins + b][a];
    counts[chunk_index] = float(valid);
}
