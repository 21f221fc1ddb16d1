// The synthetic wearer's eyes: fixations of 0.2–0.7 s, 40 ms saccades between them, a blink of
// 0.1–0.2 s every 3–6 s. A fixation holds a point of the world — on the board in the Table I
// scenarios (as the paper's subjects looked at its targets), else a point of whatever is in the
// middle of the view, the person now and then; or what the scenario's gaze plan names: another
// wearer's face, the poster — and follows it when it moves (smooth pursuit). A fixation ends
// where the plan changes.
// The written gaze pixel carries angular noise and a constant calibration bias; the truth keeps
// the exact one.
#pragma once

#include <cstdint>
#include <optional>
#include <random>

#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/objects/object_scene.hpp"
#include "attention4d/pipeline/synth_scenarios.hpp"

namespace a4d {

struct SynthGazeSample {
    double time = 0;
    const char* phase = "fixation";          // fixation, saccade, blink
    Eigen::Vector2d truth_pixel = Eigen::Vector2d::Zero();  // where the eye looks, before noise
    std::optional<Eigen::Vector2d> written;   // with noise and bias; none in a blink
    std::optional<Eigen::Vector3d> target;    // the fixated world point (fixations only)
};

struct SynthGazeNoise {
    double sigma_deg = 0.5;  // per axis
    double bias_deg = 0;     // to the right in the image
    std::uint32_t seed = 1;
};

class SynthGazeScript {
public:
    // `board` and `person`: their object ids in `scene` (0: not there).
    SynthGazeScript(GazeHitLookup& lookup, const ObjectScene& scene, const SynthScenario& scenario, std::uint32_t board,
                    std::uint32_t person, const CalibratedCamera& camera, const SynthGazeNoise& noise);

    // Samples must come in time order.
    SynthGazeSample at(double t);

private:
    // A fixated point: in the world (object 0) or on an object, carried with it.
    struct Held {
        std::uint32_t object = 0;  // kOtherHead: in the other wearer's camera frame
        Eigen::Vector3d local = Eigen::Vector3d::Zero();
    };
    static constexpr std::uint32_t kOtherHead = 0xFFFFFFFFu;
    // The plan's target at t, and the stretch it holds for (in_view where the plan says nothing).
    const GazeIntent* intent_at(double t) const;
    std::optional<Held> point_on_face(double t, const Pose& head);
    std::optional<Held> point_on_poster(double t, const Pose& head);
    Eigen::Vector3d world_point(const Held& held, double t) const;
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    Eigen::Vector3d perturbed(const Eigen::Vector3d& ray);
    bool in_view(const Pose& head, const Eigen::Vector3d& world) const;
    std::optional<Held> point_on_board(double t, const Pose& head);
    std::optional<Held> point_in_view(double t, const Pose& head);
    void start_fixation(double t, const Pose& head);

    GazeHitLookup& lookup_;
    const ObjectScene& scene_;
    const SynthScenario& scenario_;
    std::uint32_t board_, person_;
    CalibratedCamera camera_;
    SynthGazeNoise noise_;
    std::mt19937 rng_;
    std::optional<Held> target_, previous_;
    double fixation_end_ = 0, saccade_start_ = 0, saccade_end_ = 0;
    double next_blink_ = 0, blink_length_ = 0.15;
    const GazeIntent* fixation_intent_ = nullptr;
};

}  // namespace a4d
