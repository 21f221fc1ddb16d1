#include "attention4d/localization/nid_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/localization/nid_native.hpp"
#include "attention4d/localization/so3.hpp"

namespace a4d {

struct NidTracker::Level {
    PinholeIntrinsics intrinsics;
    std::unique_ptr<NidEvaluator> nid;
};

namespace {

Eigen::Isometry3d exp_left(const double* xi, const Eigen::Isometry3d& t) {
    Eigen::Isometry3d increment = Eigen::Isometry3d::Identity();
    increment.linear() = so3::exp(Eigen::Vector3d(xi[3], xi[4], xi[5])).toRotationMatrix();
    increment.translation() = Eigen::Vector3d(xi[0], xi[1], xi[2]);
    return increment * t;
}

// The optimizer works on y = ξ / scale: a unit step is a few centimetres and degrees, so the
// first (steepest-descent) steps of the line search are the size of real tracking errors
// instead of metres (NID's gradient is ~3 per metre and ~10 per radian).
constexpr double kTranslationScale = 0.05;  // metres
constexpr double kRotationScale = 0.05;     // radians

void to_increment(const double* y, double* xi) {
    for (int k = 0; k < 3; ++k) xi[k] = y[k] * kTranslationScale;
    for (int k = 3; k < 6; ++k) xi[k] = y[k] * kRotationScale;
}

// NID of the live frame against the key frame as a function of the scaled increment.
class NidCost final : public ceres::FirstOrderFunction {
public:
    NidCost(NidEvaluator& nid, const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key, int& evaluations)
        : nid_(nid), intrinsics_(intrinsics), start_(live_from_key), evaluations_(evaluations) {}
    bool Evaluate(const double* y, double* cost, double* gradient) const override {
        double xi[6];
        to_increment(y, xi);
        const NidValue value = nid_.evaluate(intrinsics_, exp_left(xi, start_), gradient != nullptr);
        ++evaluations_;
        if (value.count < 100) return false;  // out of view: Ceres backs off the step
        *cost = value.nid;
        if (gradient) {
            // The histograms' gradient is for a further increment on Exp(ξ)·T0; to first order
            // that is the gradient with respect to ξ (the line search tolerates the difference).
            for (int k = 0; k < 6; ++k) gradient[k] = value.gradient[k] * (k < 3 ? kTranslationScale : kRotationScale);
        }
        return true;
    }
    int NumParameters() const override { return 6; }

private:
    NidEvaluator& nid_;
    PinholeIntrinsics intrinsics_;
    Eigen::Isometry3d start_;
    int& evaluations_;
};

}  // namespace

GreyImage half_size(const GreyImage& image) {
    GreyImage out;
    out.width = image.width / 2;
    out.height = image.height / 2;
    out.pixels.resize(std::size_t(out.width) * out.height);
    for (std::uint32_t y = 0; y < out.height; ++y)
        for (std::uint32_t x = 0; x < out.width; ++x)
            out.pixels[std::size_t(y) * out.width + x] = 0.25f * (image.at(2 * x, 2 * y) + image.at(2 * x + 1, 2 * y) +
                                                                  image.at(2 * x, 2 * y + 1) + image.at(2 * x + 1, 2 * y + 1));
    return out;
}

PinholeIntrinsics half_size(const PinholeIntrinsics& k) {
    PinholeIntrinsics out = k;
    out.fx = k.fx / 2;
    out.fy = k.fy / 2;
    out.skew = k.skew / 2;
    out.cx = (k.cx - 0.5) / 2;
    out.cy = (k.cy - 0.5) / 2;
    out.width = k.width / 2;
    out.height = k.height / 2;
    return out;
}

NidTracker::NidTracker(Context& context, OffscreenRenderer& renderer, DrawList map, PinholeIntrinsics intrinsics,
                       NidTrackerConfig config)
    : renderer_(renderer), map_(std::move(map)), intrinsics_(intrinsics), config_(config) {
    PinholeIntrinsics k = intrinsics;
    for (int level = 0; level < std::max(1, config.pyramid_levels); ++level) {
        auto l = std::make_unique<Level>();
        l->intrinsics = k;
        l->nid = make_nid_evaluator(context, config.bins, config.kernel.value_or(default_nid_kernel(context)));
        levels_.push_back(std::move(l));
        k = half_size(k);
    }
}

NidTracker::~NidTracker() = default;

void NidTracker::render_key_frame_at(const Pose& pose) {
    for (auto& level : levels_) {
        RenderView view;
        view.intrinsics = level->intrinsics;
        view.world_from_camera = pose;
        KeyFrameOptions options = config_.key_frame;
        options.border = std::max<std::uint32_t>(options.border, 2);
        options.blur_sigma = config_.blur_sigma;
        options.illumination_sigma = config_.illumination_sigma / double(1 << (&level - &levels_.front()));
        KeyFrame key = render_key_frame(renderer_, view, map_, options);
        if (config_.equalize) equalize(key.points);
        level->nid->set_key_frame(key.points);
        if (&level == &levels_.front()) {
            // What a perfect match scores: the key frame against its own (prepared) image.
            const GreyImage self = config_.equalize ? equalized(key.intensity) : key.intensity;
            key_frame_self_nid_ = nid_from_histograms(nid_histograms_native(key.points, self, view.intrinsics,
                                                                            Eigen::Isometry3d::Identity(), config_.bins)).nid;
        }
    }
    key_pose_ = pose;
    has_key_frame_ = true;
    ++key_frames_rendered_;
}

LocalizerState NidTracker::state() const {
    LocalizerState state;
    if (has_key_frame_) state.key_frame_pose = key_pose_;
    state.key_frame_due = key_frame_due_;
    return state;
}

void NidTracker::restore(const LocalizerState& state) {
    if (state.key_frame_pose) {
        render_key_frame_at(*state.key_frame_pose);
    } else {
        has_key_frame_ = false;
    }
    key_frame_due_ = state.key_frame_due;
}

TrackingResult NidTracker::track(const GreyImage& live, double time, const Pose& guess) {
    // Another attempt at the same frame (from another guess) shares its budget.
    if (time != budget_time_) {
        budget_time_ = time;
        budget_spent_ = 0;
        ++frame_count_;
    }
    const Pose initial_guess = orthonormalized(guess);
    const Eigen::Isometry3d key_from_guess = key_pose_.inverse() * initial_guess;
    const bool far = !has_key_frame_ || key_frame_due_ || key_from_guess.translation().norm() > config_.key_frame_distance ||
                     Eigen::AngleAxisd(key_from_guess.linear()).angle() > config_.key_frame_angle;
    if (far) render_key_frame_at(initial_guess);

    const GreyImage normalized = normalize_illumination(live, config_.illumination_sigma);
    std::vector<GreyImage> pyramid{config_.equalize ? equalized(normalized) : normalized};
    while (pyramid.size() < levels_.size()) pyramid.push_back(half_size(pyramid.back()));

    TrackingResult result = track_from(pyramid, initial_guess);
    if (result.status == TrackingStatus::tracked) {
        recovery_wait_ = 0;
        next_search_frame_ = 0;
    } else if (config_.recover && frame_count_ >= next_search_frame_ && budget_spent_ < config_.recovery_budget) {
        // Re-render at the guess (the key frame may be stale) and search around it.
        if (!far) render_key_frame_at(initial_guess);
        const int evaluations = result.evaluations;
        result = search(pyramid, initial_guess);
        result.evaluations += evaluations;
        result.recovered = result.status == TrackingStatus::tracked;
        if (result.recovered) {
            recovery_wait_ = 0;
        } else {
            recovery_wait_ = std::min(config_.recovery_max_wait, std::max(1, 2 * recovery_wait_));
            next_search_frame_ = frame_count_ + static_cast<std::uint64_t>(recovery_wait_) + 1;
        }
    }
    result.time = time;
    result.new_key_frame = far;
    key_frame_due_ = result.status == TrackingStatus::tracked && result.quality.overlap < config_.min_overlap;
    return result;
}

TrackingResult NidTracker::search(const std::vector<GreyImage>& pyramid, const Pose& guess) {
    std::vector<Pose> starts{guess};
    for (int axis = 0; axis < 6; ++axis) {
        for (double sign : {-1.0, 1.0}) {
            Pose start = guess;
            if (axis < 3) {
                start.translation()[axis] += sign * config_.recovery_translation;
            } else {
                Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
                rotation[axis - 3] = sign * config_.recovery_rotation;
                start.linear() = guess.linear() * so3::exp(rotation).toRotationMatrix();
            }
            starts.push_back(start);
        }
    }
    // 1. Every start on the coarsest level alone, to the coarse tolerance: cheap, and enough to
    //    rank them (the finer levels then solve the best to the recovery tolerance).
    int evaluations = 0;
    std::vector<std::pair<double, Pose>> ranked;
    for (const Pose& start : starts) {
        if (budget_spent_ >= config_.recovery_budget) break;
        double cost = 0;
        const TrackingResult coarse = track_from(pyramid, start, false, &cost, 1);
        budget_spent_ += cost;
        evaluations += coarse.evaluations;
        ranked.emplace_back(coarse.quality.final_nid, coarse.world_from_camera);
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    // 2. The best on through every level; the lowest full-resolution NID kept (a wrong pose can
    //    pass the loss test, so the first that does is not enough).
    TrackingResult best;
    best.quality.final_nid = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < ranked.size() && k < static_cast<std::size_t>(config_.recovery_refined); ++k) {
        if (k > 0 && budget_spent_ >= config_.recovery_budget) break;
        double cost = 0;
        TrackingResult attempt = track_from(pyramid, ranked[k].second, true, &cost);
        budget_spent_ += cost;
        evaluations += attempt.evaluations;
        if (attempt.quality.final_nid < best.quality.final_nid) best = attempt;
    }
    best.evaluations = evaluations;
    return best;
}

TrackingResult NidTracker::track_from(const std::vector<GreyImage>& pyramid, const Pose& guess, bool searching, double* cost, int levels) {
    TrackingResult result;
    Eigen::Isometry3d live_from_key = guess.inverse() * key_pose_;
    NidValue final_value;
    const int coarsest = static_cast<int>(levels_.size()) - 1;
    const int finest = std::max(0, coarsest - std::max(1, levels) + 1);
    for (int level = coarsest; level >= finest; --level) {
        Level& l = *levels_[static_cast<std::size_t>(level)];
        l.nid->set_live_image(gaussian_blur(pyramid[static_cast<std::size_t>(level)], config_.blur_sigma));
        const int evaluations_before = result.evaluations;
        // The cost's gradient is exact at ξ = 0 (a left increment on the current pose) and only
        // approximately ∂/∂ξ away from it; re-centring and solving again until the step vanishes
        // lets the line search end where the true gradient is zero, not merely where it stalls.
        for (int round = 0; round < config_.max_rounds; ++round) {
            auto* nid_cost = new NidCost(*l.nid, l.intrinsics, live_from_key, result.evaluations);
            ceres::GradientProblem problem(nid_cost);
            ceres::GradientProblemSolver::Options options;
            options.line_search_direction_type = ceres::BFGS;
            options.max_num_iterations = config_.max_iterations;
            options.function_tolerance =
                searching ? config_.recovery_function_tolerance : level == 0 ? config_.function_tolerance : config_.coarse_function_tolerance;
            options.gradient_tolerance = config_.gradient_tolerance;
            options.parameter_tolerance = config_.parameter_tolerance;
            options.logging_type = ceres::SILENT;
            double y[6] = {0, 0, 0, 0, 0, 0};
            ceres::GradientProblemSolver::Summary summary;
            ceres::Solve(options, problem, y, &summary);
            double xi[6];
            to_increment(y, xi);
            live_from_key = exp_left(xi, live_from_key);
            result.quality.iterations += static_cast<int>(summary.iterations.size());
            if (Eigen::Map<const Eigen::Matrix<double, 6, 1>>(xi).norm() < config_.converged_step) break;
        }
        if (level == finest) {
            final_value = l.nid->evaluate(l.intrinsics, live_from_key, false);
            ++result.evaluations;
        }
        // A level's evaluation costs its share of the full-resolution pixels.
        if (cost) *cost += (result.evaluations - evaluations_before) / double(1 << (2 * level));
    }
    result.world_from_camera = orthonormalized(key_pose_ * live_from_key.inverse());
    result.quality.final_nid = final_value.nid;
    const double key_points = double(levels_[static_cast<std::size_t>(finest)]->nid->key_points());
    result.quality.overlap = key_points > 0 ? final_value.count / key_points : 0.0;
    const bool lost = final_value.nid > key_frame_self_nid_ + config_.lost_nid_margin || final_value.nid > config_.lost_nid_absolute ||
                      result.quality.overlap < config_.lost_overlap;
    result.status = lost ? TrackingStatus::lost : TrackingStatus::tracked;
    return result;
}

}  // namespace a4d
