// The models report.html draws are copies of the baked ones made for a browser: textures at most
// kDisplayTextureSide on a side (the map's attention pages are up to 4096² and a software WebGL
// uploads them slowly), opaque ones as JPEG (a tenth of the PNG's bytes, decoded faster), the rest
// as PNG; and, for maps of more than kDisplayTriangles triangles, each large primitive's triangles
// simplified (meshoptimizer, its border kept), so a scan of millions still opens. What a click
// names is the object and part, the same in both. The files in attention/ are not touched.
#pragma once

#include <cstdint>
#include <string>

namespace a4d {

inline constexpr int kDisplayTextureSide = 2048;
inline constexpr std::uint64_t kDisplayTriangles = 400000;

struct DisplayModel {
    std::string glb;                    // the copy's bytes
    std::uint64_t triangles = 0;        // the source's
    std::uint64_t shown_triangles = 0;  // the copy's
    int textures_resized = 0;
};

// Throws a4d::Error naming `path` when it is not a GLB this project can read.
DisplayModel display_model(const std::string& path);

}  // namespace a4d
