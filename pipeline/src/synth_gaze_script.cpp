#include "attention4d/pipeline/synth_gaze_script.hpp"

#include <algorithm>
#include <numbers>
#include <string>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {
using std::numbers::pi;
}

SynthGazeScript::SynthGazeScript(GazeHitLookup& lookup, const ObjectScene& scene, const SynthScenario& scenario, std::uint32_t board,
                                 std::uint32_t person, const CalibratedCamera& camera, const SynthGazeNoise& noise)
    : lookup_(lookup), scene_(scene), scenario_(scenario), board_(board), person_(person), camera_(camera), noise_(noise),
      rng_(noise.seed * 7919u + 1) {
    next_blink_ = uniform(3, 6);
}

Eigen::Vector3d SynthGazeScript::world_point(const Held& held, double t) const {
    if (held.object == 0) return held.local;
    if (held.object == kOtherHead) return scenario_.other_head(t) * held.local;
    const ObjectScene::Object* object = scene_.find(held.object);
    const auto pose = object ? scene_.pose_at(*object, t) : std::nullopt;
    // The synth writes every object's poses over the whole recording: a gap is a bug here.
    if (!pose) throw Error("a4d synth: object " + std::to_string(held.object) + " has no pose at t = " + std::to_string(t) + " s");
    return *pose * held.local;
}

SynthGazeSample SynthGazeScript::at(double t) {
    const Pose head = scenario_.head(t);
    if (t >= fixation_end_ || !target_ || intent_at(t) != fixation_intent_) start_fixation(t, head);
    SynthGazeSample s;
    s.time = t;
    const Eigen::Vector3d target = world_point(*target_, t);
    const Eigen::Vector3d to_target = (head.inverse() * target).normalized();
    Eigen::Vector3d ray = to_target;
    if (t < saccade_end_ && previous_) {
        const Eigen::Vector3d from = (head.inverse() * world_point(*previous_, t)).normalized();
        const double f = (t - saccade_start_) / (saccade_end_ - saccade_start_);
        ray = Eigen::Quaterniond::Identity().slerp(f, Eigen::Quaterniond::FromTwoVectors(from, to_target)) * from;
        s.phase = "saccade";
    } else {
        s.target = target;
    }
    s.truth_pixel = point_to_pixel(camera_, ray);
    if (t >= next_blink_ && t < next_blink_ + blink_length_) {
        s.phase = "blink";
        s.target.reset();
        return s;
    }
    if (t >= next_blink_ + blink_length_) {
        next_blink_ = t + uniform(3, 6);
        blink_length_ = uniform(0.1, 0.2);
    }
    s.written = point_to_pixel(camera_, perturbed(ray));
    return s;
}

Eigen::Vector3d SynthGazeScript::perturbed(const Eigen::Vector3d& ray) {
    std::normal_distribution<double> unit(0, 1);
    const Eigen::Vector3d right = Eigen::Vector3d::UnitY().cross(ray).normalized();  // image x
    const Eigen::Vector3d down = ray.cross(right).normalized();
    const double sigma = noise_.sigma_deg * pi / 180, bias = noise_.bias_deg * pi / 180;
    return (ray + right * (bias + sigma * unit(rng_)) + down * (sigma * unit(rng_))).normalized();
}

bool SynthGazeScript::in_view(const Pose& head, const Eigen::Vector3d& world) const {
    const Eigen::Vector3d in_camera = head.inverse() * world;
    if (in_camera.z() <= 0.05) return false;
    const Eigen::Vector2d pixel = point_to_pixel(camera_, in_camera.normalized());
    const PinholeIntrinsics& k = camera_.intrinsics;
    return pixel.x() > 0.1 * k.width && pixel.x() < 0.9 * k.width && pixel.y() > 0.1 * k.height && pixel.y() < 0.9 * k.height;
}

// A point of the board's print, away from its edges (the middle 0.1 m square of the 0.24 m board: 0.5° of noise at 2.5 m is 2.2 cm).
std::optional<SynthGazeScript::Held> SynthGazeScript::point_on_board(double t, const Pose& head) {
    for (int attempt = 0; attempt < 20; ++attempt) {
        const Eigen::Vector3d on_print(uniform(-0.05, 0.05), uniform(-0.05, 0.05), 0);
        Held held;
        if (board_ != 0) {
            held = {board_, on_print};
        } else {
            held = {0, scenario_.board_pose(t) * on_print};  // on its stand, part of the map
        }
        if (in_view(head, world_point(held, t))) return held;
    }
    return std::nullopt;
}

// Whatever is at a pixel near the middle of the view; now and then the person, when in view.
std::optional<SynthGazeScript::Held> SynthGazeScript::point_in_view(double t, const Pose& head) {
    const PinholeIntrinsics& k = camera_.intrinsics;
    const DrawList draws = scene_.draws_at(t);
    std::optional<Eigen::Vector2d> person_pixel;
    if (person_ != 0 && uniform(0, 1) < 0.4) {
        const ObjectScene::Object* person = scene_.find(person_);
        const auto root = person ? scene_.pose_at(*person, t) : std::nullopt;
        const Eigen::Vector3d chest = root ? Eigen::Vector3d(*root * Eigen::Vector3d(0, 1.1, 0)) : Eigen::Vector3d::Zero();
        if (root && in_view(head, chest)) person_pixel = point_to_pixel(camera_, (head.inverse() * chest).normalized());
    }
    for (int attempt = 0; attempt < 20; ++attempt) {
        GazeQuery query;
        query.pixel = person_pixel ? Eigen::Vector2d(*person_pixel + Eigen::Vector2d(uniform(-0.02, 0.02) * k.width, uniform(-0.03, 0.03) * k.height))
                                   : Eigen::Vector2d(uniform(0.2, 0.8) * k.width, uniform(0.25, 0.75) * k.height);
        query.world_from_camera = head;
        query.draws = &draws;
        const GazeHit hit = lookup_.lookup(std::span<const GazeQuery>(&query, 1), draws).front();
        if (hit.status != GazeStatus::hit) continue;
        if (hit.object_id == 0) return Held{0, hit.world_point};
        const ObjectScene::Object* object = scene_.find(hit.object_id);
        const auto pose = object ? scene_.pose_at(*object, t) : std::nullopt;
        if (!pose) continue;
        return Held{hit.object_id, pose->inverse() * hit.world_point};
    }
    return std::nullopt;
}

const GazeIntent* SynthGazeScript::intent_at(double t) const {
    for (const GazeIntent& intent : scenario_.gaze_plan)
        if (t >= intent.from && t < intent.to) return &intent;
    return nullptr;
}

// A point of the other wearer's face, held in their camera's frame: the face is 2 cm behind the
// camera (kFigureEyes), ±3.5 cm across and ±5 cm up and down round the eyes.
std::optional<SynthGazeScript::Held> SynthGazeScript::point_on_face(double t, const Pose& head) {
    for (int attempt = 0; attempt < 20; ++attempt) {
        const Held held{kOtherHead, Eigen::Vector3d(uniform(-0.035, 0.035), uniform(-0.05, 0.05), -0.02)};
        if (in_view(head, world_point(held, t))) return held;
    }
    return std::nullopt;
}

// A point of the poster (the demo room's, on the north wall), away from its edges.
std::optional<SynthGazeScript::Held> SynthGazeScript::point_on_poster(double t, const Pose& head) {
    for (int attempt = 0; attempt < 20; ++attempt) {
        const Held held{0, Eigen::Vector3d(uniform(1.4, 2.4), uniform(1.05, 1.75), 5.985)};
        if (in_view(head, world_point(held, t))) return held;
    }
    return std::nullopt;
}

void SynthGazeScript::start_fixation(double t, const Pose& head) {
    fixation_intent_ = intent_at(t);
    std::optional<Held> next;
    if (fixation_intent_ && fixation_intent_->target == GazeTarget::other_face) next = point_on_face(t, head);
    if (fixation_intent_ && fixation_intent_->target == GazeTarget::poster) next = point_on_poster(t, head);
    if (!next && scenario_.gaze_on_board) next = point_on_board(t, head);
    if (!next) next = point_in_view(t, head);
    if (!next) throw Error("a4d synth: nothing in view to look at at t = " + std::to_string(t) + " s");
    previous_ = target_;
    target_ = next;
    saccade_start_ = t;
    saccade_end_ = previous_ ? t + 0.04 : t;
    fixation_end_ = saccade_end_ + uniform(0.2, 0.7);
    if (fixation_intent_) fixation_end_ = std::min(fixation_end_, std::max(fixation_intent_->to, saccade_end_));
}

}  // namespace a4d
