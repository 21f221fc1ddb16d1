#include "attention4d/objects/tag_family.hpp"

#include <apriltag.h>
#include <common/image_u8.h>
#include <tag16h5.h>
#include <tag25h9.h>
#include <tag36h10.h>
#include <tag36h11.h>
#include <tagCircle21h7.h>
#include <tagCircle49h12.h>
#include <tagCustom48h12.h>
#include <tagStandard41h12.h>
#include <tagStandard52h13.h>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

struct FamilyEntry {
    const char* name;
    apriltag_family_t* (*create)();
    void (*destroy)(apriltag_family_t*);
};

constexpr FamilyEntry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

}  // namespace

std::vector<std::string> tag_family_names() {
    std::vector<std::string> names;
    for (const FamilyEntry& entry : kFamilies) names.emplace_back(entry.name);
    return names;
}

TagFamily::TagFamily(const std::string& name) : name_(name) {
    for (const FamilyEntry& entry : kFamilies) {
        if (name == entry.name) {
            family_ = entry.create();
            destroy_ = entry.destroy;
            return;
        }
    }
    std::string known;
    for (const std::string& n : tag_family_names()) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown AprilTag family '" + name + "' (known: " + known + ")");
}

TagFamily::~TagFamily() {
    if (family_) destroy_(family_);
}

int TagFamily::code_count() const { return static_cast<int>(family_->ncodes); }
int TagFamily::border_cells() const { return family_->width_at_border; }
int TagFamily::total_cells() const { return family_->total_width; }

TextureImage TagFamily::image(int id, int pixels_per_cell) const {
    if (id < 0 || id >= code_count()) {
        throw Error(name_ + " has ids 0.." + std::to_string(code_count() - 1) + ", not " + std::to_string(id));
    }
    if (pixels_per_cell < 1) throw Error("a tag image needs at least one pixel a cell");
    image_u8_t* cells = apriltag_to_image(family_, id);
    TextureImage out;
    out.name = name_ + " id " + std::to_string(id);
    out.width = out.height = static_cast<std::uint32_t>(cells->width * pixels_per_cell);
    out.rgba.resize(std::size_t(out.width) * out.height * 4);
    for (std::uint32_t y = 0; y < out.height; ++y) {
        for (std::uint32_t x = 0; x < out.width; ++x) {
            const std::uint8_t v = cells->buf[(y / pixels_per_cell) * cells->stride + x / pixels_per_cell];
            std::uint8_t* p = out.rgba.data() + (std::size_t(y) * out.width + x) * 4;
            p[0] = p[1] = p[2] = v;
            p[3] = 255;
        }
    }
    image_u8_destroy(cells);
    return out;
}

}  // namespace a4d
