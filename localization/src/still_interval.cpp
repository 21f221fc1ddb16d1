#include "attention4d/localization/still_interval.hpp"

#include <algorithm>
#include <cmath>

namespace a4d {

namespace {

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
        Eigen::Vector3d accel = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero(), gyro2 = Eigen::Vector3d::Zero();
        double magnitude = 0, magnitude2 = 0;
        const double n = double(end - first + 1);
        for (std::size_t i = first; i <= end; ++i) {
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
        if (accel_spread < criteria.accel_std && gyro_spread < criteria.gyro_std) {
            return StillInterval{samples[first].time, samples[end].time, accel / n, gyro / n, mean};
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<StillInterval> find_latest_still(const std::deque<ImuSample>& samples, double until, const StillCriteria& criteria) {
    return search(samples, until, criteria);
}

std::optional<StillInterval> find_latest_still(const std::vector<ImuSample>& samples, double until, const StillCriteria& criteria) {
    return search(samples, until, criteria);
}

}  // namespace a4d
