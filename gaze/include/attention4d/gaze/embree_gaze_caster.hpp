// Gaze hits by ray casting on the CPU, the way the feature baseline (Paletta et al. 2013) maps
// gaze: each gaze ray is cast with Embree against the triangles of every instance of the sample's
// scene — the map, rigid objects where they were at the sample's time, and people in their pose
// then — instead of being rendered through the ID pass (gaze_hit.hpp). It answers the same
// GazeHit fields as GazeHitLookup: the nearest triangle is then intersected exactly in double
// precision by the same code, and its texel is computed as the ID pass's fragment shader does.
//
// Rigid models are built once into a scene of their own, in model coordinates, and each ray is
// carried into every instance's frame. Skinned people are cast against their CPU-posed triangles
// (posed_copy, the same skinning the vertex shader does); a person's pose changes with every
// sample, so each pose seen costs a BVH build (the poses of one lookup() call are kept).
#pragma once

#include <map>
#include <memory>
#include <span>
#include <vector>

#include "attention4d/engine/draw_list.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/gaze/aoi_labels.hpp"
#include "attention4d/gaze/gaze_hit.hpp"

namespace a4d {

class EmbreeScene;
class GpuScene;
struct SkinPose;

class EmbreeGazeCaster : public GazeCaster {
public:
    // The draw lists' models must be in `scene` (the renderer's: the models are read, nothing is
    // drawn). Surfaces closer than `near` to the camera along its axis are skipped, as the ID
    // pass's near plane clips them.
    EmbreeGazeCaster(const GpuScene& scene, CalibratedCamera camera, double near = 0.02);
    ~EmbreeGazeCaster() override;

    // AOI definitions for the instances of a model: every hit on them carries its label.
    void set_aois(ModelHandle model, AoiLabels labels) override;

    // One hit per query, in order, every one with a status (query.draws, else `draws`, is the scene).
    std::vector<GazeHit> lookup(std::span<const GazeQuery> queries, const DrawList& draws) override;

private:
    const EmbreeScene& rigid_scene(ModelHandle model);
    const EmbreeScene& posed_scene(ModelHandle model, const std::shared_ptr<const SkinPose>& pose);

    const GpuScene& scene_;
    CalibratedCamera camera_;
    double near_;
    std::map<ModelHandle, AoiLabels> aois_;
    std::map<ModelHandle, std::unique_ptr<EmbreeScene>> rigid_;
    struct Posed {
        std::shared_ptr<const SkinPose> pose;  // held, so that its address is not reused while cached
        std::unique_ptr<EmbreeScene> scene;
    };
    std::map<const SkinPose*, Posed> posed_;  // of the current lookup() call
};

}  // namespace a4d
