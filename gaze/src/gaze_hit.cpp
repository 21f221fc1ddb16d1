#include "attention4d/gaze/gaze_hit.hpp"

#include <algorithm>
#include <cmath>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/skinning.hpp"
#include "id_pass.h"

namespace a4d {

Eigen::Vector2d normalized_to_pixel(const Eigen::Vector2d& normalized, std::uint32_t width, std::uint32_t height) {
    // (0, 0) is the image's top-left corner, pixel (0, 0)'s centre is half a pixel inside it.
    return {normalized.x() * width - 0.5, normalized.y() * height - 0.5};
}

bool prepare_gaze_ray(const CalibratedCamera& camera, const GazeQuery& query, GazeHit& hit, Eigen::Vector3d& ray_camera) {
    if (!query.valid_gaze || !query.pixel.allFinite()) {
        hit.status = GazeStatus::invalid_gaze;
        return false;
    }
    if (!query.has_pose) {
        hit.status = GazeStatus::no_pose;
        return false;
    }
    const PinholeIntrinsics& k = camera.intrinsics;
    if (query.pixel.x() < -0.5 || query.pixel.y() < -0.5 || query.pixel.x() > k.width - 0.5 || query.pixel.y() > k.height - 0.5) {
        hit.status = GazeStatus::outside_image;
        return false;
    }
    ray_camera = pixel_to_ray(camera, query.pixel);
    hit.ray = (query.world_from_camera.linear() * ray_camera).normalized();
    hit.status = GazeStatus::miss;  // until the render says otherwise
    return true;
}

GazeHitLookup::GazeHitLookup(OffscreenRenderer& renderer, CalibratedCamera camera, double near, std::uint32_t batch)
    : renderer_(renderer), camera_(std::move(camera)), near_(near), batch_(std::max<std::uint32_t>(1, batch)) {}

void GazeHitLookup::set_aois(ModelHandle model, AoiLabels labels) {
    labels.check_against(*renderer_.scene().model(model).data, "gaze lookup");
    aois_[model] = std::move(labels);
}

std::vector<GazeHit> GazeHitLookup::lookup(std::span<const GazeQuery> queries, const DrawList& draws) {
    std::vector<GazeHit> hits(queries.size());
    std::vector<std::size_t> pending;  // queries that need a render
    std::vector<PlacedView> views;
    const PinholeIntrinsics& k = camera_.intrinsics;
    auto flush = [&] {
        if (views.empty()) return;
        const RenderResult result = renderer_.render_batch(views, batch_, 1, draws);
        const IdPatch& strip = result.patches.front();
        for (std::size_t j = 0; j < pending.size(); ++j) {
            if (strip.object[j] == gpu::kNoId) continue;  // miss
            const GazeQuery& query = queries[pending[j]];
            intersect(query, query.draws ? *query.draws : draws, strip.object[j], strip.primitive[j], strip.texel[j],
                      strip.category[j], hits[pending[j]]);
        }
        views.clear();
        pending.clear();
    };
    for (std::size_t i = 0; i < queries.size(); ++i) {
        Eigen::Vector3d ray_camera;
        if (!prepare_gaze_ray(camera_, queries[i], hits[i], ray_camera)) continue;
        // A 1×1 pinhole window whose pixel centre (0, 0) lies on the ray: u = fx·x + cx = 0.
        PlacedView placed;
        placed.view.intrinsics = {k.fx, k.fy, -k.fx * ray_camera.x(), -k.fy * ray_camera.y(), 0, 1, 1};
        placed.view.world_from_camera = queries[i].world_from_camera;
        placed.view.near = near_;
        placed.draws = queries[i].draws;
        placed.x = static_cast<std::uint32_t>(views.size());
        views.push_back(placed);
        pending.push_back(i);
        if (views.size() == batch_) flush();
    }
    flush();
    return hits;
}

void GazeHitLookup::intersect(const GazeQuery& query, const DrawList& draws, std::uint32_t object, std::uint32_t primitive,
                              std::uint32_t texel, std::uint8_t category, GazeHit& hit) const {
    hit.object_id = object;
    hit.category = category;
    hit.texel = texel;
    // Which draw: the instance with that object id (ids are the caller's; the first match wins).
    std::size_t d = 0;
    while (d < draws.size() && draws[d].object_id != object) ++d;
    if (d == draws.size()) throw Error("gaze lookup: object id " + std::to_string(object) + " is not in the draw list");
    const auto aoi = aois_.find(draws[d].model);
    intersect_gaze_triangle(renderer_.scene().model(draws[d].model), draws[d], static_cast<std::uint32_t>(d), primitive, query,
                            aoi != aois_.end() ? &aoi->second : nullptr, hit);
}

void intersect_gaze_triangle(const GpuModel& gpu_model, const DrawInstance& draw, std::uint32_t draw_index, std::uint32_t primitive,
                             const GazeQuery& query, const AoiLabels* labels, GazeHit& hit) {
    hit.primitive = primitive;
    hit.draw = draw_index;
    const SceneData& model = *gpu_model.data;
    // A skinned instance: the triangle where its pose put it, skinned as the vertex shader did.
    const SkinPose* pose = draw.pose ? draw.pose.get() : gpu_model.rest_pose.get();
    Eigen::Vector3d corners[3];
    const Part* part = nullptr;
    if (!posed_triangle(model, pose, primitive, corners, &part)) throw Error("gaze hit: triangle " + std::to_string(primitive) + " is not in the model");

    // Exact intersection with the triangle's plane (Möller–Trumbore, in the world frame). At a
    // silhouette pixel the ray may pass just outside the triangle; the barycentrics say so.
    const Eigen::Isometry3d& world_from_model = draw.world_from_model;
    Eigen::Vector3d world[3];
    for (int c = 0; c < 3; ++c) world[c] = world_from_model * corners[c];
    const Eigen::Vector3d origin = query.world_from_camera.translation();
    const Eigen::Vector3d e1 = world[1] - world[0], e2 = world[2] - world[0];
    const Eigen::Vector3d p = hit.ray.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) return;  // the ray grazes the triangle's plane: a miss
    const Eigen::Vector3d s = origin - world[0];
    const double b1 = s.dot(p) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double b2 = hit.ray.dot(q) / det;
    hit.distance = e2.dot(q) / det;
    hit.barycentric = {1 - b1 - b2, b1, b2};
    hit.world_point = origin + hit.distance * hit.ray;
    hit.model_point = world_from_model.inverse() * hit.world_point;
    const std::uint32_t local = primitive - part->triangle_offset;
    hit.part = static_cast<std::uint32_t>(part - model.parts.data());
    hit.source_triangle = model.source_triangle(primitive);
    hit.uv.setZero();
    for (int c = 0; c < 3; ++c) {
        const Vertex& v = model.vertices[model.indices[part->first_index + local * 3 + c] + static_cast<std::uint32_t>(part->vertex_offset)];
        hit.uv += hit.barycentric[c] * Eigen::Vector2d(v.uv[0], v.uv[1]);
    }
    if (labels) hit.aoi = labels->label(model, primitive, hit.uv);
    hit.status = GazeStatus::hit;
}

}  // namespace a4d
