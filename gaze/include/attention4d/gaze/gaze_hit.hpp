// What a gaze sample hits: the ID render pass answers which object, triangle and texel lie under
// the gaze ray; the exact ray–triangle intersection with that triangle then gives the point.
//
// Each sample is rendered through a 1×1 window whose pixel centre lies exactly on the gaze ray
// (so distortion, sub-pixel gaze and the pose of that very sample are all honoured), with the
// whole scene — map and every object in place — in the draw list. Windows of many samples are
// rendered side by side in one submission, and culling leaves each only the clusters its ray
// can meet.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/enum_names.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/gaze/aoi_labels.hpp"

namespace a4d {

class OffscreenRenderer;

enum class GazeStatus {
    hit,            // the ray meets a surface
    miss,           // the ray leaves the scene (sky, open door)
    invalid_gaze,   // the eye tracker had no gaze (blink, tracking loss)
    no_pose,        // no camera pose at the sample's time
    outside_image,  // the gaze point lies outside the scene camera's image
    malformed,      // the input line could not be read (the row keeps its place and line number)
};
template <>
struct EnumNames<GazeStatus> {
    static constexpr std::pair<GazeStatus, const char*> names[] = {
        {GazeStatus::hit, "hit"},         {GazeStatus::miss, "miss"},
        {GazeStatus::invalid_gaze, "invalid_gaze"}, {GazeStatus::no_pose, "no_pose"},
        {GazeStatus::outside_image, "outside_image"}, {GazeStatus::malformed, "malformed"}};
};
inline const char* to_string(GazeStatus status) { return enum_name(status); }

// Tobii gaze2d (normalized, origin at the top-left image corner) → pixel with centres at integers.
Eigen::Vector2d normalized_to_pixel(const Eigen::Vector2d& normalized, std::uint32_t width, std::uint32_t height);

struct GazeQuery {
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // in the distorted scene-camera image
    bool valid_gaze = true;
    bool has_pose = true;
    Pose world_from_camera = Pose::Identity();
    // The scene at this sample's time (objects where they were then); null: the lookup's list.
    const DrawList* draws = nullptr;
};

struct GazeHit {
    GazeStatus status = GazeStatus::miss;
    std::uint32_t draw = 0;        // index of the hit instance in the draw list
    std::uint32_t object_id = 0;
    std::uint8_t category = 0;
    std::uint32_t primitive = 0;   // triangle index in the model (the ID pass's numbering)
    std::uint32_t part = 0;        // the model part (a glTF mesh primitive placed by its node) hit
    std::uint32_t source_triangle = 0;  // the triangle's index in its glTF primitive, in the file's order
    std::uint32_t texel = 0;       // ID-texture texel
    Eigen::Vector3d world_point = Eigen::Vector3d::Zero();
    Eigen::Vector3d model_point = Eigen::Vector3d::Zero();  // in the hit model's own frame
    Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // of the triangle's corners 0, 1, 2
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    double distance = 0;           // from the camera centre along the ray, metres
    std::string aoi;               // AOI label of the hit surface ("" when its model has none)
    Eigen::Vector3d ray = Eigen::Vector3d::UnitZ();  // unit gaze direction, world frame
};

struct GpuModel;

// The checks every gaze caster makes first: false (with the status set) when the sample has
// nothing to cast; else true, `ray_camera` the camera-frame ray (z = 1), hit.ray the unit world
// ray and the status miss until something is hit.
bool prepare_gaze_ray(const CalibratedCamera& camera, const GazeQuery& query, GazeHit& hit, Eigen::Vector3d& ray_camera);

// The exact hit of hit.ray (from the query's camera centre) on triangle `primitive` of draw
// `draw_index` — where the draw's skin pose (or the model's rest pose) puts it: draw, primitive,
// part, source triangle, points, barycentrics, UV, distance and AOI label (labels: null for
// none). Status hit, unless the ray grazes the triangle's plane. Object id, category and texel
// are left to the caller (the ID pass reads them; a ray caster knows them otherwise).
void intersect_gaze_triangle(const GpuModel& model, const DrawInstance& draw, std::uint32_t draw_index, std::uint32_t primitive,
                             const GazeQuery& query, const AoiLabels* labels, GazeHit& hit);

// Anything that answers gaze queries with hits: the ID-pass lookup below (the default), or the
// feature baseline's Embree ray caster (embree_gaze_caster.hpp).
class GazeCaster {
public:
    virtual ~GazeCaster() = default;
    // AOI definitions for the instances of a model: every hit on them carries its label.
    virtual void set_aois(ModelHandle model, AoiLabels labels) = 0;
    // One hit per query, in order, every one with a status (query.draws, else `draws`, is the scene).
    virtual std::vector<GazeHit> lookup(std::span<const GazeQuery> queries, const DrawList& draws) = 0;
};

class GazeHitLookup : public GazeCaster {
public:
    // The draw list's models must have been added to `renderer`. Samples are rendered in batches
    // of up to `batch` 1×1 windows per submission.
    GazeHitLookup(OffscreenRenderer& renderer, CalibratedCamera camera, double near = 0.02, std::uint32_t batch = 256);

    // AOI definitions for the instances of a model: every hit on them carries its label.
    void set_aois(ModelHandle model, AoiLabels labels) override;

    // One hit per query, in order, every one with a status.
    std::vector<GazeHit> lookup(std::span<const GazeQuery> queries, const DrawList& draws) override;

private:
    void intersect(const GazeQuery& query, const DrawList& draws, std::uint32_t object, std::uint32_t primitive,
                   std::uint32_t texel, std::uint8_t category, GazeHit& hit) const;

    OffscreenRenderer& renderer_;
    CalibratedCamera camera_;
    double near_;
    std::uint32_t batch_;
    std::map<ModelHandle, AoiLabels> aois_;
};

}  // namespace a4d
