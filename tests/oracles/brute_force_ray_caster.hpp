// Exact, double-precision ray casting against every triangle of a model (Möller–Trumbore): the
// analytic prediction the ID render pass is checked against on small scenes. It also gives the
// UV of the hit, so the expected texel id follows from the model's ID-texture page.
#pragma once

#include <cstdint>
#include <optional>

#include <Eigen/Geometry>

#include "attention4d/engine/scene_data.hpp"

namespace a4d::oracle {

struct ExactHit {
    double distance = 0;           // along the normalized ray
    std::uint32_t primitive = 0;   // model-wide triangle index
    double b1 = 0, b2 = 0;         // barycentrics of corners 1 and 2
    Eigen::Vector2d uv{0, 0};
    std::uint32_t texel = 0;       // expected texel id
    double edge_margin = 0;        // smallest barycentric: how far the hit is from an edge
};

std::optional<ExactHit> cast_exact(const SceneData& model, const Eigen::Isometry3d& world_from_model,
                                   const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

// The texel id the ID pass writes for a UV on a page (same wrap and clamp as the shader).
std::uint32_t texel_of(const TexelPage& page, const Eigen::Vector2d& uv);

}  // namespace a4d::oracle
