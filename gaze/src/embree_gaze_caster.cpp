#include "attention4d/gaze/embree_gaze_caster.hpp"

#include <cmath>
#include <limits>

#include "attention4d/engine/gpu_scene.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/gaze/embree_scene.hpp"

namespace a4d {

namespace {

bool is_skinned(const SceneData& model) {
    for (const Part& part : model.parts)
        if (part.skin >= 0) return true;
    return false;
}

// The texel the ID pass writes for a point of a triangle (shaders/id_pass.frag).
std::uint32_t texel_of(const SceneData& model, const GazeHit& hit) {
    const Part& part = model.parts[hit.part];
    const TexelPage& page = model.texel_pages[part.texel_page];
    return page.per_triangle ? page.base + (hit.primitive - part.triangle_offset) : page.texel_at(hit.uv);
}

}  // namespace

EmbreeGazeCaster::EmbreeGazeCaster(const GpuScene& scene, CalibratedCamera camera, double near)
    : scene_(scene), camera_(std::move(camera)), near_(near) {}

EmbreeGazeCaster::~EmbreeGazeCaster() = default;

void EmbreeGazeCaster::set_aois(ModelHandle model, AoiLabels labels) {
    labels.check_against(*scene_.model(model).data, "gaze caster");
    aois_[model] = std::move(labels);
}

const EmbreeScene& EmbreeGazeCaster::rigid_scene(ModelHandle model) {
    std::unique_ptr<EmbreeScene>& scene = rigid_[model];
    if (!scene) {
        scene = std::make_unique<EmbreeScene>();
        scene->add(*scene_.model(model).data, Eigen::Isometry3d::Identity());
        scene->commit();
    }
    return *scene;
}

const EmbreeScene& EmbreeGazeCaster::posed_scene(ModelHandle model, const std::shared_ptr<const SkinPose>& pose) {
    Posed& posed = posed_[pose.get()];
    if (!posed.scene) {
        posed.pose = pose;
        posed.scene = std::make_unique<EmbreeScene>();
        posed.scene->add(posed_copy(*scene_.model(model).data, *pose), Eigen::Isometry3d::Identity());
        posed.scene->commit();
    }
    return *posed.scene;
}

std::vector<GazeHit> EmbreeGazeCaster::lookup(std::span<const GazeQuery> queries, const DrawList& draws) {
    posed_.clear();
    std::vector<GazeHit> hits(queries.size());
    for (std::size_t i = 0; i < queries.size(); ++i) {
        const GazeQuery& query = queries[i];
        GazeHit& hit = hits[i];
        Eigen::Vector3d ray_camera;
        if (!prepare_gaze_ray(camera_, query, hit, ray_camera)) continue;
        const DrawList& scene = query.draws ? *query.draws : draws;
        const Eigen::Vector3d origin = query.world_from_camera.translation();
        // The near plane z = near lies this far along the unit ray.
        const double near_distance = near_ * ray_camera.norm();
        double nearest = std::numeric_limits<double>::infinity();
        std::size_t nearest_draw = 0;
        std::uint32_t nearest_primitive = 0;
        for (std::size_t d = 0; d < scene.size(); ++d) {
            const DrawInstance& draw = scene[d];
            const GpuModel& model = scene_.model(draw.model);
            const std::shared_ptr<const SkinPose>& pose = draw.pose ? draw.pose : model.rest_pose;
            const EmbreeScene& triangles = is_skinned(*model.data) && pose ? posed_scene(draw.model, pose) : rigid_scene(draw.model);
            // The ray in the instance's model frame (distances scale by |direction| there).
            const Eigen::Isometry3d model_from_world = draw.world_from_model.inverse();
            const Eigen::Vector3d direction = model_from_world.linear() * hit.ray;
            const double scale = direction.norm();
            const RayHit ray = triangles.cast(model_from_world * origin, direction, near_distance * scale);
            if (!ray.hit || ray.distance / scale >= nearest) continue;
            nearest = ray.distance / scale;
            nearest_draw = d;
            nearest_primitive = ray.primitive;
        }
        if (!std::isfinite(nearest)) continue;  // a miss
        const DrawInstance& draw = scene[nearest_draw];
        const auto labels = aois_.find(draw.model);
        intersect_gaze_triangle(scene_.model(draw.model), draw, static_cast<std::uint32_t>(nearest_draw), nearest_primitive, query,
                                labels != aois_.end() ? &labels->second : nullptr, hit);
        hit.object_id = draw.object_id;
        hit.category = draw.category;
        if (hit.status == GazeStatus::hit) hit.texel = texel_of(*scene_.model(draw.model).data, hit);
    }
    return hits;
}

}  // namespace a4d
