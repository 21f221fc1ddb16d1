// Reads back small rectangles of the ID targets: the pixels around a gaze point, not whole
// frames (a whole 640×480 R32 image costs ~0.5 ms on lavapipe; a 5×5 patch costs nothing). A
// rectangle covering the image reads the whole frame when a person wants to look at it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/buffer.hpp"

namespace a4d {

class Context;
class IdTargets;

struct PixelRect {
    std::int32_t x = 0, y = 0;
    std::uint32_t width = 0, height = 0;
};

// The pixels of one rectangle, row-major. Pixels of the requested rectangle that fall outside
// the image are reported as nothing (kNoId / category 0 / infinite depth).
struct IdPatch {
    PixelRect rect;
    std::vector<std::uint32_t> texel, object, primitive;
    std::vector<std::uint8_t> category;
    std::vector<double> depth_z;       // camera-frame z in metres; +infinity where nothing was drawn
    std::vector<std::uint32_t> colour;  // RGBA8 (empty unless asked for)

    std::size_t index(std::uint32_t column, std::uint32_t row) const { return std::size_t(row) * rect.width + column; }
};

class IdReadback {
public:
    explicit IdReadback(Context& context);

    // Records copies of the rectangles (after IdRenderer::record, in the same command buffer).
    void record(VkCommandBuffer cmd, const IdTargets& targets, std::span<const PixelRect> rects, bool with_colour = false);
    // After the submission's fence.
    std::vector<IdPatch> results(double near) const;

private:
    struct Region {
        PixelRect requested;
        PixelRect clipped;  // inside the image; width 0 when nothing of it is
        VkDeviceSize offset[6];
    };
    Context& context_;
    Buffer staging_;
    std::vector<Region> regions_;
    bool with_colour_ = false;
};

}  // namespace a4d
