#include "attention4d/gaze/embree_scene.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <embree3/rtcore.h>

namespace a4d {

namespace {

// The device of the scenes alive, made by the first and released with the last.
std::shared_ptr<void> shared_device() {
    static std::mutex mutex;
    static std::weak_ptr<void> current;
    const std::lock_guard lock(mutex);
    if (std::shared_ptr<void> device = current.lock()) return device;
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("Embree: rtcNewDevice failed");
    std::shared_ptr<void> shared(device, [](void* d) { rtcReleaseDevice(static_cast<RTCDevice>(d)); });
    current = shared;
    return shared;
}

RTCDevice device_of(const std::shared_ptr<void>& device) { return static_cast<RTCDevice>(device.get()); }

}  // namespace

EmbreeScene::EmbreeScene() : device_(shared_device()), scene_(rtcNewScene(device_of(device_))) {}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(static_cast<RTCScene>(scene_)); }

void EmbreeScene::add(const SceneData& model, const Eigen::Isometry3d& world_from_model) {
    const std::uint32_t instance = instances_++;
    for (const Part& part : model.parts) {
        RTCGeometry geometry = rtcNewGeometry(device_of(device_), RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                     3 * sizeof(float), part.vertex_count));
        const Eigen::Matrix4d world_from_part = world_from_model.matrix() * part.model_from_part;
        for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
            const float* p = model.vertices[static_cast<std::size_t>(part.vertex_offset) + v].position;
            const Eigen::Vector4d w = world_from_part * Eigen::Vector4d(p[0], p[1], p[2], 1.0);
            for (int c = 0; c < 3; ++c) vertices[v * 3 + c] = static_cast<float>(w[c]);
        }
        const std::uint32_t triangles = part.index_count / 3;
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(unsigned), triangles));
        for (std::uint32_t i = 0; i < part.index_count; ++i) indices[i] = model.indices[part.first_index + i];
        rtcCommitGeometry(geometry);
        const unsigned id = rtcAttachGeometry(static_cast<RTCScene>(scene_), geometry);
        rtcReleaseGeometry(geometry);
        if (id >= geometries_.size()) geometries_.resize(id + 1);
        geometries_[id] = {instance, part.triangle_offset};
    }
}

void EmbreeScene::commit() { rtcCommitScene(static_cast<RTCScene>(scene_)); }

RayHit EmbreeScene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double near) const {
    const Eigen::Vector3d d = direction.normalized();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit query{};
    query.ray.org_x = static_cast<float>(origin.x());
    query.ray.org_y = static_cast<float>(origin.y());
    query.ray.org_z = static_cast<float>(origin.z());
    query.ray.dir_x = static_cast<float>(d.x());
    query.ray.dir_y = static_cast<float>(d.y());
    query.ray.dir_z = static_cast<float>(d.z());
    query.ray.tnear = static_cast<float>(near);
    query.ray.tfar = std::numeric_limits<float>::infinity();
    query.ray.mask = 0xFFFFFFFFu;
    query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(static_cast<RTCScene>(scene_), &context, &query);
    RayHit hit;
    if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    const GeometryInfo& info = geometries_[query.hit.geomID];
    hit.hit = true;
    hit.distance = query.ray.tfar;
    hit.instance = info.instance;
    hit.primitive = info.triangle_offset + query.hit.primID;
    hit.u = query.hit.u;
    hit.v = query.hit.v;
    return hit;
}

RayHit EmbreeScene::cast_pixel(const PinholeIntrinsics& k, const Pose& world_from_camera, double column, double row) const {
    const Eigen::Vector3d direction = world_from_camera.linear() * pixel_direction(k, column, row);
    return cast(world_from_camera.translation(), direction);
}

}  // namespace a4d
