// GLSL shared by the NID kernels (nid_histogram.comp, nid_chunks.comp, nid_gradient_chunks.comp):
// the cubic B-spline Parzen weights and the projection/bilinear sampling of one key-frame point.
// Expects kBins and the `live` image to be declared by the includer, and its main() to set
// `camera` from the push constants before sampling.
#ifndef A4D_NID_COMMON_GLSL
#define A4D_NID_COMMON_GLSL

// The pose and camera, copied from the push constants once: lavapipe reads a push constant as
// eight loads, one a lane, every time the code names it (inside the kernels' point loops, a
// tenth of the chunk pass's instructions and a fifth of its time).
NidPush camera;

// Weights of a value in [0, 1] over bins first..first+3, and their derivatives (same as
// spline_weights() in localization/src/nid.cpp).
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

// The live image's pixels (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1). `live` is a storage
// buffer of pixels, or where the includer defines A4D_NID_TEXEL_BUFFERS (the chunk kernels) a
// texel buffer holding those four at every pixel: lavapipe loads from a storage buffer at a
// different address in every lane one lane at a time behind a branch, and fetches a texel buffer
// as a gather, four values at once.
#ifdef A4D_NID_TEXEL_BUFFERS
vec4 live_quad(uint x, uint y) { return texelFetch(live, int(y * camera.width + x)); }
#else
vec4 live_quad(uint x, uint y) {
    uint at = y * camera.width + x;
    return vec4(live[at], live[at + 1u], live[at + camera.width], live[at + camera.width + 1u]);
}
#endif

// Transforms a key-frame point into the live frame, projects it and samples the live image
// bilinearly; false when it falls behind the camera or outside the image. dl receives ∂l/∂ξ
// for a left increment ξ = [ρ; φ], from the exact derivative of the bilinear interpolant.
bool sample_live(vec3 p, out float intensity, out float dl[6]) {
    vec3 q = vec3(dot(camera.rotation_row0.xyz, p) + camera.rotation_row0.w,
                  dot(camera.rotation_row1.xyz, p) + camera.rotation_row1.w,
                  dot(camera.rotation_row2.xyz, p) + camera.rotation_row2.w);
    if (q.z <= 1e-6) return false;
    float inv_z = 1.0 / q.z;
    float u = camera.intrinsics.x * q.x * inv_z + camera.skew * q.y * inv_z + camera.intrinsics.z;
    float v = camera.intrinsics.y * q.y * inv_z + camera.intrinsics.w;
    if (!(u >= 0.0 && v >= 0.0 && u < float(camera.width) - 1.0 && v < float(camera.height) - 1.0)) return false;
    uint x0 = uint(u), y0 = uint(v);
    float fx = u - float(x0), fy = v - float(y0);
    vec4 quad = live_quad(x0, y0);
    float i00 = quad.x, i10 = quad.y, i01 = quad.z, i11 = quad.w;
    intensity = (1.0 - fy) * ((1.0 - fx) * i00 + fx * i10) + fy * ((1.0 - fx) * i01 + fx * i11);
    float du = (1.0 - fy) * (i10 - i00) + fy * (i11 - i01);
    float dv = (1.0 - fx) * (i01 - i00) + fx * (i11 - i10);
    vec3 dl_dq = vec3(du * camera.intrinsics.x * inv_z,
                      du * camera.skew * inv_z + dv * camera.intrinsics.y * inv_z,
                      -(du * (camera.intrinsics.x * q.x + camera.skew * q.y) + dv * camera.intrinsics.y * q.y) * inv_z * inv_z);
    vec3 dl_dphi = cross(q, dl_dq);  // ∂l/∂φ = −∂l/∂qᵀ [q]×
    dl = float[6](dl_dq.x, dl_dq.y, dl_dq.z, dl_dphi.x, dl_dphi.y, dl_dphi.z);
    return true;
}

#endif
