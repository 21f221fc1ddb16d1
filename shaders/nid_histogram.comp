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
    uint lane = gl_LocalInvocationID.x;
    for (uint i = lane; i < 7u * kBins2; i += gl_WorkGroupSize.x) local_histograms[i] = 0.0;
    if (lane == 0u) local_count = 0u;
    barrier();

    uint index = gl_GlobalInvocationID.x;
    if (index < pc.point_count) {
        vec4 entry = key[index].point_and_intensity;
        vec3 p = entry.xyz;
        vec3 q = vec3(dot(pc.rotation_row0.xyz, p) + pc.rotation_row0.w,
                      dot(pc.rotation_row1.xyz, p) + pc.rotation_row1.w,
                      dot(pc.rotation_row2.xyz, p) + pc.rotation_row2.w);
        if (q.z > 1e-6) {
            float inv_z = 1.0 / q.z;
            float u = pc.intrinsics.x * q.x * inv_z + pc.skew * q.y * inv_z + pc.intrinsics.z;
            float v = pc.intrinsics.y * q.y * inv_z + pc.intrinsics.w;
            if (u >= 0.0 && v >= 0.0 && u < float(pc.width) - 1.0 && v < float(pc.height) - 1.0) {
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
                vec4 ref_weight, live_weight, ref_unused, live_derivative;
                spline(entry.w, ref_first, ref_weight, ref_unused);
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
        }
    }
    barrier();
    for (uint i = lane; i < 7u * kBins2; i += gl_WorkGroupSize.x) {
        float value = local_histograms[i];
        if (value != 0.0) atomicAdd(histograms[i], value);
    }
    if (lane == 0u && local_count > 0u) atomicAdd(histograms[7u * kBins2], float(local_count));
}
