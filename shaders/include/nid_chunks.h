// The contract of nid_chunks.comp / nid_reduce.comp (the atomic-free NID path), shared with
// localization/src/nid_gpu.cpp.
#ifndef A4D_NID_CHUNKS_H
#define A4D_NID_CHUNKS_H

#include "shared_types.h"

A4D_GPU_NAMESPACE_BEGIN

// A run of key-frame points (sorted by reference bin) whose reference weights all fall in bins
// first_reference_bin .. first_reference_bin + 3.
struct NidChunk {
    uint first_point;
    uint point_count;
    uint first_reference_bin;
    uint pad;
};

struct NidReducePush {
    uint chunk_count;
    uint pad0;
    uint pad1;
    uint pad2;
};

A4D_GPU_NAMESPACE_END

#endif
