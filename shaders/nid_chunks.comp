#version 460
#extension GL_GOOGLE_include_directive : require
#include "nid.h"
#include "nid_chunks.h"

// The atomic-free NID path, pass 1: one invocation per chunk of key-frame points that share their
// four reference bins (the key frame is sorted by reference bin once, since its intensities do
// not change while the pose does). The invocation accumulates its points privately into a band
// of 4 reference bins × all live bins × 7 values and writes the band out; nid_reduce.comp sums
// the bands. On a CPU driver an atomic costs ~3.6 ns and was ~97% of the atomic kernel's time.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kBins = 16;

layout(std430, set = 0, binding = 0) readonly buffer Key { NidKeyPoint key[]; };
layout(std430, set = 0, binding = 1) readonly buffer Live { float live[]; };
layout(std430, set = 0, binding = 2) readonly buffer Chunks { NidChunk chunks[]; };
// Per chunk: 7 values × 4 band rows × bins, then (separately) the chunk's point count.
layout(std430, set = 0, binding = 3) writeonly buffer Bands { float bands[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Counts { float counts[]; };
layout(push_constant) uniform Push { NidPush pc; };

const uint kBand = 4u * kBins;

void spline(float value, out int first, out vec4 weight, out vec4 derivative) {
    float scale = float(kBins - 3u);
    float c = clamp(value, 0.0, 1.0) * scale + 1.0;
    float whole = min(floor(c), float(kBins - 3u));
    float f = c - whole;
    float g = 1.0 - f;
    first = int(whole) - 1;
    weight = vec4(g * g * g, 3.0 * f * f * f - 6.0 * f * f + 4.0, -3.0 * f * f * f + 3.0 * f * f + 3.0 * f + 1.0, f * f * f) / 6.0;
    derivative = vec4(-0.5 * g * g, 1.5 * f * f - 2.0 * f, -1.5 * f * f + f + 0.5, 0.5 * f * f) * scale;
}

float pixel(uint x, uint y) { return live[y * pc.width + x]; }

void main() {
    uint chunk_index = gl_GlobalInvocationID.x;
    if (chunk_index >= pc.point_count) return;  // point_count carries the chunk count here
    NidChunk chunk = chunks[chunk_index];
    float acc[7u * kBand];
    for (uint i = 0u; i < 7u * kBand; ++i) acc[i] = 0.0;
    uint valid = 0u;
    for (uint n = 0u; n < chunk.point_count; ++n) {
        vec4 entry = key[chunk.first_point + n].point_and_intensity;
        vec3 p = entry.xyz;
        vec3 q = vec3(dot(pc.rotation_row0.xyz, p) + pc.rotation_row0.w,
                      dot(pc.rotation_row1.xyz, p) + pc.rotation_row1.w,
                      dot(pc.rotation_row2.xyz, p) + pc.rotation_row2.w);
        if (q.z <= 1e-6) continue;
        float inv_z = 1.0 / q.z;
        float u = pc.intrinsics.x * q.x * inv_z + pc.skew * q.y * inv_z + pc.intrinsics.z;
        float v = pc.intrinsics.y * q.y * inv_z + pc.intrinsics.w;
        if (!(u >= 0.0 && v >= 0.0 && u < float(pc.width) - 1.0 && v < float(pc.height) - 1.0)) continue;
        uint x0 = uint(u), y0 = uint(v);
        float fx = u - float(x0), fy = v - float(y0);
        float i00 = pixel(x0, y0), i10 = pixel(x0 + 1u, y0), i01 = pixel(x0, y0 + 1u), i11 = pixel(x0 + 1u, y0 + 1u);
        float intensity = (1.0 - fy) * ((1.0 - fx) * i00 + fx * i10) + fy * ((1.0 - fx) * i01 + fx * i11);
        float du = (1.0 - fy) * (i10 - i00) + fy * (i11 - i01);
        float dv = (1.0 - fx) * (i01 - i00) + fx * (i11 - i10);
        vec3 dl_dq = vec3(du * pc.intrinsics.x * inv_z,
                          du * pc.skew * inv_z + dv * pc.intrinsics.y * inv_z,
                          -(du * (pc.intrinsics.x * q.x + pc.skew * q.y) + dv * pc.intrinsics.y * q.y) * inv_z * inv_z);
        vec3 dl_dphi = cross(q, dl_dq);
        float dl[6] = float[6](dl_dq.x, dl_dq.y, dl_dq.z, dl_dphi.x, dl_dphi.y, dl_dphi.z);
        int ref_first, live_first;
        vec4 ref_weight, live_weight, unused, live_derivative;
        spline(entry.w, ref_first, ref_weight, unused);  // ref_first == chunk.first_reference_bin
        spline(intensity, live_first, live_weight, live_derivative);
        ++valid;
        for (uint a = 0u; a < 4u; ++a) {
            for (uint c = 0u; c < 4u; ++c) {
                uint slot = a * kBins + uint(live_first) + c;
                acc[slot] += ref_weight[a] * live_weight[c];
                float d = ref_weight[a] * live_derivative[c];
                for (uint k = 0u; k < 6u; ++k) acc[(1u + k) * kBand + slot] += d * dl[k];
            }
        }
    }
    uint base = chunk_index * 7u * kBand;
    for (uint i = 0u; i < 7u * kBand; ++i) bands[base + i] = acc[i];
    counts[chunk_index] = float(valid);
}
