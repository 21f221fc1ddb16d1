// Push constants of depth_to_z.comp, shared with engine/src/depth_to_z.cpp.
#ifndef A4D_DEPTH_TO_Z_H
#define A4D_DEPTH_TO_Z_H

#include "shared_types.h"

A4D_GPU_NAMESPACE_BEGIN

struct DepthToZPush {
    uint width;
    uint height;
    float near_plane;
    uint pad;
};

A4D_GPU_NAMESPACE_END

#endif
