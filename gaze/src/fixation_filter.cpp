#include "attention4d/gaze/fixation_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    // atan2 of |a × b| and a · b: accurate for the tiny angles of fixational drift.
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

double median_period(std::span<const FixationInput> samples) {
    std::vector<double> dt;
    for (std::size_t i = 1; i < samples.size(); ++i) dt.push_back(samples[i].time - samples[i - 1].time);
    if (dt.empty()) return 0;
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    return dt[dt.size() / 2];
}

}  // namespace

IvtResult detect_fixations(std::span<const FixationInput> samples, const IvtSettings& s) {
    if (!(s.threshold_deg_s > 0) || !(s.velocity_window_s > 0) || s.median_window < 1 || s.median_window % 2 == 0 ||
        s.gap_fill_max_s < 0 || s.merge_max_gap_s < 0 || s.merge_max_angle_deg < 0 || s.min_duration_s < 0) {
        throw Error("I-VT: the threshold and velocity window must be positive, the median window odd, the rest not negative");
    }
    const std::size_t n = samples.size();
    IvtResult result;
    result.movement.assign(n, GazeMovement::unknown);
    result.fixation_of_sample.assign(n, -1);
    result.velocity_deg_s.assign(n, std::numeric_limits<double>::quiet_NaN());
    if (n == 0) {
        result.no_velocity_reason = "there are no gaze samples";
        return result;
    }

    // 1. Unit directions; gaps of invalid samples no longer than gap_fill_max_s between two valid
    //    ones are filled by spherical interpolation.
    std::vector<Eigen::Vector3d> d(n);
    std::vector<char> valid(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const double norm = samples[i].direction.norm();
        valid[i] = samples[i].valid && std::isfinite(norm) && norm > 0;
        if (valid[i]) d[i] = samples[i].direction / norm;
    }
    for (std::size_t i = 0; i < n;) {
        if (valid[i]) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < n && !valid[j]) ++j;
        if (i > 0 && j < n && samples[j].time - samples[i - 1].time <= s.gap_fill_max_s) {
            const Eigen::Quaterniond from = Eigen::Quaterniond::Identity();
            const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(d[i - 1], d[j]);
            for (std::size_t k = i; k < j; ++k) {
                const double u = (samples[k].time - samples[i - 1].time) / (samples[j].time - samples[i - 1].time);
                d[k] = from.slerp(u, turn) * d[i - 1];
                valid[k] = 1;
            }
        }
        i = j;
    }

    // 2. Moving median per component over runs of valid samples (noise reduction).
    std::vector<Eigen::Vector3d> smooth = d;
    const int half = s.median_window / 2;
    for (std::size_t i = 0; i < n && half > 0; ++i) {
        if (!valid[i]) continue;
        if (i < static_cast<std::size_t>(half) || i + half >= n) continue;
        bool all = true;
        for (int k = -half; k <= half; ++k) all &= valid[i + k] != 0;
        if (!all) continue;
        for (int c = 0; c < 3; ++c) {
            std::vector<double> window;
            for (int k = -half; k <= half; ++k) window.push_back(d[i + k][c]);
            std::nth_element(window.begin(), window.begin() + half, window.end());
            smooth[i][c] = window[static_cast<std::size_t>(half)];
        }
        smooth[i].normalize();
    }

    // 3. Angular velocity between the samples half a window before and after; 4. classify.
    //    The half window reaches at least 1.5 sample periods: the neighbours on either side are
    //    in it even with the timestamps' jitter, the samples two periods away are not.
    const double period = median_period(samples);
    const double half_window = std::max(0.5 * s.velocity_window_s, 1.5 * period);
    result.velocity_window_s = 2 * half_window;
    std::size_t lo = 0, hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!valid[i]) continue;
        while (samples[lo].time < samples[i].time - half_window) ++lo;
        hi = std::max(hi, i);
        while (hi + 1 < n && samples[hi + 1].time <= samples[i].time + half_window) ++hi;
        std::size_t a = lo, b = hi;
        while (a < i && !valid[a]) ++a;
        while (b > i && !valid[b]) --b;
        if (a == b || samples[b].time <= samples[a].time) continue;  // no window: unknown
        const double v = angle_deg(smooth[a], smooth[b]) / (samples[b].time - samples[a].time);
        result.velocity_deg_s[i] = v;
        result.movement[i] = v < s.threshold_deg_s ? GazeMovement::fixation : GazeMovement::saccade;
    }

    if (std::none_of(result.velocity_deg_s.begin(), result.velocity_deg_s.end(), [](double v) { return std::isfinite(v); })) {
        const auto usable = static_cast<std::size_t>(std::count(valid.begin(), valid.end(), 1));
        result.no_velocity_reason = usable < 2 ? std::to_string(usable) + " of " + std::to_string(n) +
                                                     " samples have a gaze direction (valid gaze with a camera pose): a velocity needs two"
                                               : "no two of the " + std::to_string(usable) + " samples with a gaze direction lie within " +
                                                     std::to_string(int(std::lround(result.velocity_window_s * 1e3))) + " ms of each other";
    }

    // 5. Runs of fixation samples; 6. merge close neighbours; 7. drop short ones.
    std::vector<Fixation> runs;
    for (std::size_t i = 0; i < n;) {
        if (result.movement[i] != GazeMovement::fixation) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j + 1 < n && result.movement[j + 1] == GazeMovement::fixation) ++j;
        Fixation f;
        f.first = i;
        f.last = j;
        runs.push_back(f);
        i = j + 1;
    }
    auto finish = [&](Fixation& f) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (std::size_t k = f.first; k <= f.last; ++k)
            if (valid[k]) sum += smooth[k];
        f.direction = sum.normalized();
        f.start = samples[f.first].time;
        f.end = samples[f.last].time;
        f.duration = f.end - f.start + period;
        f.dispersion_deg = 0;
        for (std::size_t k = f.first; k <= f.last; ++k)
            if (valid[k]) f.dispersion_deg = std::max(f.dispersion_deg, angle_deg(smooth[k], f.direction));
    };
    for (Fixation& f : runs) finish(f);
    std::vector<Fixation> merged;
    for (const Fixation& f : runs) {
        if (!merged.empty()) {
            Fixation& previous = merged.back();
            if (f.start - previous.end <= s.merge_max_gap_s && angle_deg(previous.direction, f.direction) <= s.merge_max_angle_deg) {
                previous.last = f.last;
                finish(previous);
                continue;
            }
        }
        merged.push_back(f);
    }
    for (const Fixation& f : merged) {
        if (f.duration < s.min_duration_s) continue;
        for (std::size_t k = f.first; k <= f.last; ++k) {
            result.fixation_of_sample[k] = static_cast<int>(result.fixations.size());
            result.movement[k] = GazeMovement::fixation;  // samples merged across a gap join it
        }
        result.fixations.push_back(f);
    }
    // Fixation samples of discarded fixations are neither: a too-short fixation is unknown.
    for (std::size_t k = 0; k < n; ++k)
        if (result.movement[k] == GazeMovement::fixation && result.fixation_of_sample[k] < 0) result.movement[k] = GazeMovement::unknown;
    return result;
}

}  // namespace a4d
