// The contract of nid_histogram.comp, shared with localization/src/nid_gpu.cpp.
#ifndef A4D_NID_H
#define A4D_NID_H

#include "shared_types.h"

A4D_GPU_NAMESPACE_BEGIN

// One key-frame pixel: its 3D point in the key camera frame and its reference intensity.
struct NidKeyPoint {
    vec4 point_and_intensity;  // xyz metres, w in [0, 1]
};

struct NidPush {
    vec4 rotation_row0;     // live ← key rotation rows and translation in w
    vec4 rotation_row1;
    vec4 rotation_row2;
    vec4 intrinsics;        // fx fy cx cy
    float skew;
    uint width;
    uint height;
    uint point_count;
};

A4D_GPU_NAMESPACE_END

#endif
