#version 460
#extension GL_GOOGLE_include_directive : require
#include "nid_chunks.h"

// The atomic-free NID path, pass 2: one invocation per output value (7 × bins × bins, plus one
// for the count) sums the bands of the chunks that cover its reference bin. Chunks are sorted
// by their first reference bin, so those are a contiguous range (row_chunks gives, for each
// first reference bin f, where its chunks begin; f ranges over [a − 3, a] for bin a).
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kBins = 16;

layout(std430, set = 0, binding = 0) readonly buffer Bands { float bands[]; };
layout(std430, set = 0, binding = 1) readonly buffer Counts { float counts[]; };
layout(std430, set = 0, binding = 2) readonly buffer RowChunks { uint row_chunks[]; };  // bins + 1 entries
layout(std430, set = 0, binding = 3) writeonly buffer Histograms { float histograms[]; };
layout(push_constant) uniform Push { NidReducePush pc; };

const uint kBins2 = kBins * kBins;
const uint kBand = 4u * kBins;

void main() {
    uint index = gl_GlobalInvocationID.x;
    if (index > 7u * kBins2) return;
    if (index == 7u * kBins2) {
        float total = 0.0;
        for (uint c = 0u; c < pc.chunk_count; ++c) total += counts[c];
        histograms[index] = total;
        return;
    }
    uint value = index / kBins2;
    uint a = (index % kBins2) / kBins;
    uint b = index % kBins;
    float sum = 0.0;
    uint lowest = a >= 3u ? a - 3u : 0u;
    for (uint first = lowest; first <= a; ++first) {
        uint row = a - first;  // the band row of bin a in chunks starting at `first`
        for (uint c = row_chunks[first]; c < row_chunks[first + 1u]; ++c) {
            sum += bands[c * 7u * kBand + value * kBand + row * kBins + b];
        }
    }
    histograms[index] = sum;
}
