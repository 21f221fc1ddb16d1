#include "attention4d/localization/still_interval.hpp"

#include <algorithm>
#include <cmath>

namespace a4d {

namespace {

// Mean and spreads of samples [first, last].
template <typename Samples>
bool is_still(const Samples& samples, std::size_t first, std::size_t last, const StillCriteria& criteria, StillInterval& out) {
    Eigen::Vector3d accel = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero(), gyro2 = Eigen::Vector3d::Zero();
    double magnitude = 0, magnitude2 = 0;
    const double n = double(last - first + 1);
    for (std::size_t i = first; i <= last; ++i) {
        accel += samples[i].accel;
        gyro += samples[i].gyro;
        gyro2 += samples[i].gyro.cwiseAbs2();
        const double a = samples[i].accel.norm();
        magnitude += a;
        magnitude2 += a * a;
    }
    const double mean = magnitude / n;
    const double accel_spread = std::sqrt(std::max(0.0, magnitude2 / n - mean * mean));
    const double gyro_spread = std::sqrt(std::max(0.0, (gyro2 / n - (gyro / n).cwiseAbs2()).maxCoeff()));
    out = StillInterval{samples[first].time, samples[last].time, accel / n, gyro / n, mean};
    return accel_spread < criteria.accel_std && gyro_spread < criteria.gyro_std && (gyro / n).norm() < criteria.gyro_mean;
}

template <typename Samples>
std::optional<StillInterval> search(const Samples& samples, double until, const StillCriteria& criteria) {
    if (samples.size() < 2) return std::nullopt;
    std::size_t last = 0;
    while (last + 1 < samples.size() && samples[last + 1].time <= until) ++last;
    // Windows ending at each sample, newest first; a window needs ~its full length of samples.
    for (std::size_t end = last + 1; end-- > 0;) {
        std::size_t first = end;
        while (first > 0 && samples[end].time - samples[first - 1].time <= criteria.window) --first;
        if (samples[end].time - samples[first].time < 0.9 * criteria.window) return std::nullopt;
        StillInterval interval;
        if (is_still(samples, first, end, criteria, interval)) return interval;
    }
    return std::nullopt;
}

}  // namespace

std::vector<StillInterval> find_still_intervals(const std::vector<ImuSample>& samples, const StillCriteria& criteria) {
    std::vector<StillInterval> intervals;
    std::size_t first = 0;
    std::optional<std::size_t> open;  // first sample of the stretch being extended
    std::size_t free_from = 0;        // samples before this belong to an earlier stretch
    for (std::size_t last = 0; last < samples.size(); ++last) {
        while (samples[last].time - samples[first].time > criteria.window) ++first;
        if (samples[last].time - samples[first].time < 0.9 * criteria.window) continue;
        StillInterval window;
        const bool still = is_still(samples, first, last, criteria, window);
        if (still && !open) open = std::max(first, free_from);
        if (!still && open) {
            StillInterval stretch;
            is_still(samples, *open, last - 1, criteria, stretch);
            intervals.push_back(stretch);
            open.reset();
            free_from = last;
        }
    }
    if (open) {
        StillInterval stretch;
        is_still(samples, *open, samples.size() - 1, criteria, stretch);
        intervals.push_back(stretch);
    }
    return intervals;
}

std::optional<StillInterval> find_latest_still(const std::deque<ImuSample>& samples, double until, const StillCriteria& criteria) {
    return search(samples, until, criteria);
}

std::optional<StillInterval> find_latest_still(const std::vector<ImuSample>& samples, double until, const StillCriteria& criteria) {
    return search(samples, until, criteria);
}

}  // namespace a4d
