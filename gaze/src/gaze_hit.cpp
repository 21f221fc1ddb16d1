#include "attention4d/gaze/gaze_hit.hpp"

#include <cmath>

#include "attention4d/engine/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "id_pass.h"

namespace a4d {

const char* to_string(GazeStatus status) {
    switch (status) {
    case GazeStatus::hit: return "hit";
    case GazeStatus::miss: return "miss";
    case GazeStatus::invalid_gaze: return "invalid_gaze";
    case GazeStatus::no_pose: return "no_pose";
    case GazeStatus::outside_image: return "outside_image";
    }
    return "unknown";
}

Eigen::Vector2d normalized_to_pixel(const Eigen::Vector2d& normalized, std::uint32_t width, std::uint32_t height) {
    // (0, 0) is the image's top-left corner, pixel (0, 0)'s centre is half a pixel inside it.
    return {normalized.x() * width - 0.5, normalized.y() * height - 0.5};
}

GazeHitLookup::GazeHitLookup(OffscreenRenderer& renderer, CalibratedCamera camera, double near)
    : renderer_(renderer), camera_(std::move(camera)), near_(near) {}

std::vector<GazeHit> GazeHitLookup::lookup(std::span<const GazeQuery> queries, const DrawList& draws) {
    std::vector<GazeHit> hits;
    hits.reserve(queries.size());
    for (const GazeQuery& query : queries) hits.push_back(lookup_one(query, draws));
    return hits;
}

GazeHit GazeHitLookup::lookup_one(const GazeQuery& query, const DrawList& draws) {
    GazeHit hit;
    if (!query.valid_gaze || !query.pixel.allFinite()) {
        hit.status = GazeStatus::invalid_gaze;
        return hit;
    }
    if (!query.has_pose) {
        hit.status = GazeStatus::no_pose;
        return hit;
    }
    const PinholeIntrinsics& k = camera_.intrinsics;
    if (query.pixel.x() < -0.5 || query.pixel.y() < -0.5 || query.pixel.x() > k.width - 0.5 || query.pixel.y() > k.height - 0.5) {
        hit.status = GazeStatus::outside_image;
        return hit;
    }
    const Eigen::Vector3d ray_camera = pixel_to_ray(camera_, query.pixel);
    const Pose& pose = query.world_from_camera;
    hit.ray = (pose.linear() * ray_camera).normalized();

    // A 1×1 pinhole window whose pixel centre (0, 0) lies on the ray: u = fx·x + cx = 0.
    RenderView view;
    view.intrinsics = {k.fx, k.fy, -k.fx * ray_camera.x(), -k.fy * ray_camera.y(), 0, 1, 1};
    view.world_from_camera = pose;
    view.near = near_;
    view.colour = false;
    const PixelRect centre{0, 0, 1, 1};
    const RenderResult result = renderer_.render(view, draws, {&centre, 1});
    const IdPatch& patch = result.patches.front();
    if (patch.object[0] == gpu::kNoId) {
        hit.status = GazeStatus::miss;
        return hit;
    }
    hit.object_id = patch.object[0];
    hit.category = patch.category[0];
    hit.primitive = patch.primitive[0];
    hit.texel = patch.texel[0];

    // Which draw: the instance with that object id (ids are the caller's; first match wins).
    std::size_t d = 0;
    while (d < draws.size() && draws[d].object_id != hit.object_id) ++d;
    if (d == draws.size()) throw Error("gaze lookup: object id " + std::to_string(hit.object_id) + " is not in the draw list");
    hit.draw = static_cast<std::uint32_t>(d);
    const SceneData& model = *renderer_.scene().model(draws[d].model).data;
    Eigen::Vector3d corners[3];
    const Part* part = nullptr;
    if (!model.triangle(hit.primitive, corners, &part)) throw Error("gaze lookup: the render named a triangle the model lacks");

    // Exact intersection with the triangle's plane (Möller–Trumbore, in the world frame). At a
    // silhouette pixel the ray may pass just outside the triangle; the barycentrics say so.
    const Eigen::Isometry3d& world_from_model = draws[d].world_from_model;
    Eigen::Vector3d world[3];
    for (int c = 0; c < 3; ++c) world[c] = world_from_model * corners[c];
    const Eigen::Vector3d origin = pose.translation();
    const Eigen::Vector3d e1 = world[1] - world[0], e2 = world[2] - world[0];
    const Eigen::Vector3d p = hit.ray.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) {
        hit.status = GazeStatus::miss;  // the ray grazes the triangle's plane
        return hit;
    }
    const Eigen::Vector3d s = origin - world[0];
    const double b1 = s.dot(p) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double b2 = hit.ray.dot(q) / det;
    hit.distance = e2.dot(q) / det;
    hit.barycentric = {1 - b1 - b2, b1, b2};
    hit.world_point = origin + hit.distance * hit.ray;
    hit.model_point = world_from_model.inverse() * hit.world_point;
    const std::uint32_t local = hit.primitive - part->triangle_offset;
    for (int c = 0; c < 3; ++c) {
        const Vertex& v = model.vertices[model.indices[part->first_index + local * 3 + c] + static_cast<std::uint32_t>(part->vertex_offset)];
        hit.uv += hit.barycentric[c] * Eigen::Vector2d(v.uv[0], v.uv[1]);
    }
    hit.status = GazeStatus::hit;
    return hit;
}

}  // namespace a4d
