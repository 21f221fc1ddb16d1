// What to draw in one ID pass: every object, static or dynamic, as an instance of a model with
// its own world transform, instance id and category. The renderer groups instances of the same
// model part into one instanced draw.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/enum_names.hpp"
#include "attention4d/engine/gpu_scene.hpp"

namespace a4d {

struct SkinPose;

// Values of the R8_UINT category target. 0 means nothing was drawn; labels above `human` are
// free for users (any category name maps to one of them).
enum class Category : std::uint8_t { none = 0, map = 1, object = 2, human = 3 };
template <>
struct EnumNames<Category> {
    static constexpr std::pair<Category, const char*> names[] = {
        {Category::none, "none"}, {Category::map, "map"}, {Category::object, "object"}, {Category::human, "human"}};
};
inline const char* to_string(Category category) { return enum_name(category); }
// A category value as the output tables write it: the engine's own by name, a user's label (a
// value above `human`) by its number.
inline std::string category_name(std::uint32_t value) {
    const bool named = value >= std::uint32_t(Category::map) && value <= std::uint32_t(Category::human);
    return named ? to_string(Category(value)) : std::to_string(value);
}

struct DrawInstance {
    ModelHandle model = 0;
    Eigen::Isometry3d world_from_model = Eigen::Isometry3d::Identity();
    std::uint32_t object_id = 0;  // any 32-bit value except 0xFFFFFFFF (the "nothing" marker)
    std::uint8_t category = static_cast<std::uint8_t>(Category::map);
    // Skinned models: the pose to draw (skinning.hpp); null draws the rest pose.
    std::shared_ptr<const SkinPose> pose;
};

using DrawList = std::vector<DrawInstance>;

}  // namespace a4d
