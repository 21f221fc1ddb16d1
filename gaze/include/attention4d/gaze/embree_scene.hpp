// Embree ray casts on the same triangles the engine renders. Three users: the feature baseline's
// gaze caster (embree_gaze_caster.hpp), the tests (the independent oracle for the ID images) and
// the benchmarks (the CPU baseline for the render stage).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct RayHit {
    bool hit = false;
    double distance = 0;          // along the (normalized) ray
    std::uint32_t instance = 0;   // index of the instance in the order added
    std::uint32_t primitive = 0;  // model-wide triangle index, as the primitive-id target
    double u = 0, v = 0;          // Embree barycentrics
};

class EmbreeScene {
public:
    EmbreeScene();
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // Adds every part of the model, placed by world_from_model (before commit()).
    void add(const SceneData& model, const Eigen::Isometry3d& world_from_model);
    void commit();

    // The nearest hit along the ray at a distance of at least `near` (in units of the normalized
    // direction).
    RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double near = 0.0) const;
    // The ray through pixel (column, row) of a camera, as the renderer samples it.
    RayHit cast_pixel(const PinholeIntrinsics& intrinsics, const Pose& world_from_camera, double column, double row) const;

private:
    struct GeometryInfo {
        std::uint32_t instance;
        std::uint32_t triangle_offset;
    };
    // One Embree device for every scene alive (its thread pool is per device): the gaze caster
    // builds a scene per posed person, and a device each would cost more than the build.
    std::shared_ptr<void> device_;
    void* scene_ = nullptr;
    std::vector<GeometryInfo> geometries_;
    std::uint32_t instances_ = 0;
};

}  // namespace a4d
