#version 460
#extension GL_GOOGLE_include_directive : require
#include "depth_to_z.h"

// Reversed infinite depth (near / z) → camera-frame z per pixel, +inf where nothing was drawn.
// Key frames need metric depth for back-projection; converting on the GPU keeps the readback a
// plain float image. One invocation per pixel (lavapipe cuts long loops).
layout(local_size_x_id = 0, local_size_y_id = 1) in;

layout(set = 0, binding = 0) uniform sampler2D depth_image;
layout(std430, set = 0, binding = 1) writeonly buffer Out { float z[]; };
layout(push_constant) uniform Push { DepthToZPush pc; };

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    float d = texelFetch(depth_image, ivec2(p), 0).r;
    z[p.y * pc.width + p.x] = d > 0.0 ? pc.near_plane / d : uintBitsToFloat(0x7F800000u);
}
