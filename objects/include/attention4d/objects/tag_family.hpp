// AprilTag families from Debian's libapriltag, by name: what the detector decodes and what the
// synthetic scenes print. Owns the library's family object (its code tables are large: create
// one per detector, not per image).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "attention4d/engine/scene_data.hpp"

struct apriltag_family;

namespace a4d {

class TagFamily {
public:
    // Throws a4d::Error listing the known names when `name` is not one of them.
    explicit TagFamily(const std::string& name);
    ~TagFamily();
    TagFamily(const TagFamily&) = delete;
    TagFamily& operator=(const TagFamily&) = delete;

    const std::string& name() const { return name_; }
    apriltag_family* get() const { return family_; }
    int code_count() const;
    // Cells across the black border (the "tag size" of a pose is this square's edge) and across
    // the whole printed tag including its white margin.
    int border_cells() const;
    int total_cells() const;

    // The printed tag as an RGBA texture, `pixels_per_cell` pixels a cell, white margin included:
    // a texture of total_cells() cells spans tag_size · total_cells() / border_cells() metres.
    TextureImage image(int id, int pixels_per_cell) const;

private:
    std::string name_;
    apriltag_family* family_ = nullptr;
    void (*destroy_)(apriltag_family*) = nullptr;
};

// The family names libapriltag ships.
std::vector<std::string> tag_family_names();

}  // namespace a4d
