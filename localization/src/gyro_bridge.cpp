#include "attention4d/localization/gyro_bridge.hpp"

#include <algorithm>
#include <iterator>

#include "attention4d/localization/so3.hpp"

namespace a4d {

GyroBridge::GyroBridge(const std::vector<ImuSample>& samples, const Eigen::Matrix3d& camera_from_imu, double max_sample_gap)
    : max_sample_gap_(max_sample_gap) {
    for (const ImuSample& s : samples) {
        if (!times_.empty() && s.time <= times_.back()) continue;  // repeated or out-of-order stamps add nothing
        times_.push_back(s.time);
        rates_.push_back(camera_from_imu * s.gyro);
    }
    integrated_.reserve(times_.size());
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (std::size_t k = 0; k < times_.size(); ++k) {
        if (k > 0) {
            // The body rate over the interval: the mean of its ends (trapezoid).
            q = (q * so3::exp(0.5 * (rates_[k - 1] + rates_[k]) * (times_[k] - times_[k - 1]))).normalized();
        }
        integrated_.push_back(q);
    }
}

bool GyroBridge::covers(double t0, double t1) const {
    if (empty() || t0 < times_.front() || t1 > times_.back()) return false;
    const auto first = std::upper_bound(times_.begin(), times_.end(), t0);
    const auto last = std::lower_bound(times_.begin(), times_.end(), t1);
    for (auto it = first == times_.begin() ? first : std::prev(first); it != last && std::next(it) != times_.end(); ++it)
        if (*std::next(it) - *it > max_sample_gap_) return false;
    return true;
}

Eigen::Quaterniond GyroBridge::integrated(double t) const {
    const auto after = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t k = after == times_.begin() ? 0 : static_cast<std::size_t>(std::distance(times_.begin(), after)) - 1;
    if (k + 1 >= times_.size()) return integrated_.back();
    // Inside [t_k, t_k+1]: the rate interpolated linearly, integrated to t (trapezoid).
    const double u = (t - times_[k]) / (times_[k + 1] - times_[k]);
    const Eigen::Vector3d rate_at_t = (1 - u) * rates_[k] + u * rates_[k + 1];
    return (integrated_[k] * so3::exp(0.5 * (rates_[k] + rate_at_t) * (t - times_[k]))).normalized();
}

std::optional<Eigen::Quaterniond> GyroBridge::rotation_at(double t, double t0, const Eigen::Quaterniond& r0, double t1,
                                                          const Eigen::Quaterniond& r1) const {
    if (!(t0 < t1) || t < t0 || t > t1 || !covers(t0, t1)) return std::nullopt;
    const Eigen::Quaterniond at = integrated(t);
    const Eigen::Quaterniond forward = r0 * (integrated(t0).conjugate() * at);   // R(t) = R(t0) · ∫_t0^t
    const Eigen::Quaterniond backward = r1 * (integrated(t1).conjugate() * at);  // R(t) = R(t1) · (∫_t^t1)⁻¹
    const double w = (t - t0) / (t1 - t0);
    return forward.slerp(w, backward).normalized();
}

}  // namespace a4d
