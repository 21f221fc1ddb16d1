#include "attention4d/localization/error_state_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "attention4d/localization/so3.hpp"

namespace a4d {

namespace {

// Error-state block offsets.
constexpr int kP = 0, kV = 3, kTheta = 6, kAccelBias = 9, kGyroBias = 12;

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6x15 = Eigen::Matrix<double, 6, 15>;
using Matrix15x6 = Eigen::Matrix<double, 15, 6>;

bool by_time(const VisualMeasurement& a, const VisualMeasurement& b) { return a.time < b.time; }

}  // namespace

const char* to_string(PoseSource source) {
    switch (source) {
    case PoseSource::interpolated: return "interpolated";
    case PoseSource::extrapolated: return "extrapolated";
    case PoseSource::not_initialized: return "not_initialized";
    case PoseSource::outside_buffer: return "outside_buffer";
    case PoseSource::beyond_horizon: return "beyond_horizon";
    }
    return "unknown";
}

const char* to_string(MeasurementOutcome outcome) {
    switch (outcome) {
    case MeasurementOutcome::pending: return "pending";
    case MeasurementOutcome::initialized: return "initialized";
    case MeasurementOutcome::accepted: return "accepted";
    case MeasurementOutcome::rejected_by_gating: return "rejected_by_gating";
    case MeasurementOutcome::reinitialized: return "reinitialized";
    case MeasurementOutcome::too_old: return "too_old";
    }
    return "unknown";
}

ImuSample interpolate(const ImuSample& a, const ImuSample& b, double t) {
    const double span = b.time - a.time;
    const double w = span > 0 ? std::clamp((t - a.time) / span, 0.0, 1.0) : 0.0;
    return {t, (1 - w) * a.gyro + w * b.gyro, (1 - w) * a.accel + w * b.accel};
}

ErrorStateFilter::ErrorStateFilter(FilterConfig config) : config_(std::move(config)) {
    if (config_.gravity_world) gravity_ = *config_.gravity_world;
}

const NominalState& ErrorStateFilter::state() const {
    if (checkpoints_.empty()) throw std::logic_error("ErrorStateFilter::state before initialization");
    return checkpoints_.back().state;
}

const ErrorCovariance& ErrorStateFilter::covariance() const {
    if (checkpoints_.empty()) throw std::logic_error("ErrorStateFilter::covariance before initialization");
    return checkpoints_.back().covariance;
}

void ErrorStateFilter::count(MeasurementOutcome outcome, int delta) {
    auto bump = [delta](std::uint64_t& counter) { counter = static_cast<std::uint64_t>(static_cast<std::int64_t>(counter) + delta); };
    if (outcome == MeasurementOutcome::accepted || outcome == MeasurementOutcome::initialized) bump(stats_.accepted);
    if (outcome == MeasurementOutcome::reinitialized) bump(stats_.reinitializations);
    if (outcome == MeasurementOutcome::rejected_by_gating) bump(stats_.rejected_by_gating);
    if (outcome == MeasurementOutcome::too_old) bump(stats_.too_old);
}

bool ErrorStateFilter::add_imu(const ImuSample& sample) {
    const double last = !checkpoints_.empty() ? checkpoints_.back().state.time
                        : !init_imu_.empty()  ? init_imu_.back().time
                                              : -INFINITY;
    if (!(sample.time > last)) return false;
    ++stats_.imu_samples;
    if (!initialized()) {
        init_imu_.push_back(sample);
        // Enough history for a still window, and no more.
        while (init_imu_.size() > 2 && init_imu_.back().time - init_imu_.front().time > 4 * config_.still.window + 1.0) {
            init_imu_.pop_front();
        }
        try_initialize();
        return true;
    }
    // Measurements this sample passes are applied on the way.
    // Pending measurements are newer than everything applied, so appending keeps applied_ sorted.
    std::vector<Applied*> due;
    auto end = std::upper_bound(pending_.begin(), pending_.end(), sample.time,
                                [](double t, const VisualMeasurement& m) { return t < m.time; });
    for (auto it = pending_.begin(); it != end; ++it) {
        applied_.push_back({*it, MeasurementOutcome::pending});
        due.push_back(&applied_.back());  // deque: pointers survive later push_backs
    }
    pending_.erase(pending_.begin(), end);
    advance(sample, due);
    trim();
    return true;
}

MeasurementOutcome ErrorStateFilter::add_visual(const VisualMeasurement& input) {
    VisualMeasurement m = input;
    m.time += config_.camera_time_offset;
    if (!initialized()) {
        if (!init_imu_.empty() && m.time < init_imu_.front().time) {
            count(MeasurementOutcome::too_old, 1);
            return MeasurementOutcome::too_old;
        }
        pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), m, by_time), m);
        try_initialize();
        return initialized() && checkpoints_.front().state.time == m.time ? MeasurementOutcome::initialized
                                                                          : MeasurementOutcome::pending;
    }
    const double latest = checkpoints_.back().state.time;
    if (m.time > latest) {
        pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), m, by_time), m);
        return MeasurementOutcome::pending;
    }
    if (m.time <= checkpoints_.front().state.time) {
        count(MeasurementOutcome::too_old, 1);
        if (callback_) callback_(m.time, MeasurementOutcome::too_old, 0.0);
        return MeasurementOutcome::too_old;
    }
    // Late: insert among the applied ones and replay from the checkpoint before it.
    ++stats_.late_measurements;
    auto position = std::upper_bound(applied_.begin(), applied_.end(), m.time,
                                     [](double t, const Applied& a) { return t < a.measurement.time; });
    applied_.insert(position, {m, MeasurementOutcome::pending});
    replay_from(m.time);
    for (const auto& a : applied_) {
        if (a.measurement.time == m.time) return a.outcome;
    }
    return MeasurementOutcome::pending;
}

void ErrorStateFilter::replay_from(double t) {
    // The last checkpoint strictly before t is kept; later ones are recomputed from their samples.
    // (A pose exactly at a sample's time belongs to the interval that ends there, as in order.)
    std::size_t keep = 0;
    while (keep + 1 < checkpoints_.size() && checkpoints_[keep + 1].state.time < t) ++keep;
    std::vector<ImuSample> samples;
    for (std::size_t i = keep + 1; i < checkpoints_.size(); ++i) samples.push_back(checkpoints_[i].imu);
    checkpoints_.erase(checkpoints_.begin() + static_cast<std::ptrdiff_t>(keep + 1), checkpoints_.end());
    const double from = checkpoints_.back().state.time;
    std::vector<Applied*> in_interval;
    std::size_t next = 0;
    while (next < applied_.size() && applied_[next].measurement.time <= from) ++next;
    for (const ImuSample& sample : samples) {
        in_interval.clear();
        while (next < applied_.size() && applied_[next].measurement.time <= sample.time) in_interval.push_back(&applied_[next++]);
        advance(sample, in_interval);
    }
}

void ErrorStateFilter::advance(const ImuSample& next, std::vector<Applied*>& measurements) {
    Checkpoint c = checkpoints_.back();
    ImuSample from = c.imu;
    for (Applied* a : measurements) {
        const ImuSample at = interpolate(from, next, a->measurement.time);
        propagate(c.state, c.covariance, from, at, true);
        from = at;
        double mahalanobis2 = 0;
        MeasurementOutcome outcome = update(c.state, c.covariance, a->measurement, mahalanobis2);
        if (outcome == MeasurementOutcome::rejected_by_gating) {
            if (++c.consecutive_rejections > config_.max_consecutive_rejections) {
                restart(c, a->measurement);
                outcome = MeasurementOutcome::reinitialized;
            } else {
                c.last_rejected = a->measurement;
            }
        } else {
            c.consecutive_rejections = 0;
            c.last_rejected.reset();
        }
        if (outcome != a->outcome) {
            if (a->outcome != MeasurementOutcome::pending) count(a->outcome, -1);
            count(outcome, 1);
            a->outcome = outcome;
            if (callback_) callback_(a->measurement.time, outcome, mahalanobis2);
        }
    }
    propagate(c.state, c.covariance, from, next, true);
    c.imu = next;
    checkpoints_.push_back(std::move(c));
}

NominalStep propagate_nominal(NominalState& x, const ImuSample& from, const ImuSample& to, const Eigen::Vector3d& gravity) {
    NominalStep step;
    step.dt = to.time - from.time;
    if (step.dt <= 0) return step;
    const double dt = step.dt;
    // Trapezoidal: the mean of the two samples over the interval.
    const Eigen::Vector3d omega = 0.5 * (from.gyro + to.gyro) - x.gyro_bias;
    step.accel = 0.5 * (from.accel + to.accel) - x.accel_bias;
    step.delta = so3::exp(omega * dt);
    // The specific force is rotated with the orientation at the middle of the interval: second
    // order in the rotation over the step, where the start orientation would be first order.
    step.rotation = (x.orientation * so3::exp(0.5 * omega * dt)).toRotationMatrix();
    const Eigen::Vector3d accel_world = step.rotation * step.accel + gravity;
    x.position += x.velocity * dt + 0.5 * accel_world * dt * dt;
    x.velocity += accel_world * dt;
    x.orientation = (x.orientation * step.delta).normalized();
    x.time = to.time;
    return step;
}

void ErrorStateFilter::propagate(NominalState& x, ErrorCovariance& p, const ImuSample& from, const ImuSample& to,
                                 bool with_covariance) const {
    const NominalStep step = propagate_nominal(x, from, to, gravity_);
    if (step.dt <= 0 || !with_covariance) return;
    const double dt = step.dt;
    const Eigen::Matrix3d& r = step.rotation;
    const Eigen::Vector3d& accel = step.accel;
    const Eigen::Quaterniond& delta = step.delta;

    // P ← F P Fᵀ + Q with F = I + sparse blocks; written out blockwise, since the dense
    // 15×15 product would be most of the filter's cost.
    const Eigen::Matrix3d f_v_theta = -r * so3::skew(accel) * dt;  // ∂δv/∂δθ
    const Eigen::Matrix3d f_v_ba = -r * dt;                         // ∂δv/∂δa_b
    const Eigen::Matrix3d f_theta_theta = delta.toRotationMatrix().transpose();
    const double f_theta_bg = -dt;                                   // ∂δθ/∂δω_b = -I dt
    // A = F P (rows of F applied to P).
    ErrorCovariance a = p;
    a.middleRows<3>(kP) += dt * p.middleRows<3>(kV);
    a.middleRows<3>(kV) += f_v_theta * p.middleRows<3>(kTheta) + f_v_ba * p.middleRows<3>(kAccelBias);
    a.middleRows<3>(kTheta) = f_theta_theta * p.middleRows<3>(kTheta) + f_theta_bg * p.middleRows<3>(kGyroBias);
    // P = A Fᵀ (columns).
    ErrorCovariance b = a;
    b.middleCols<3>(kP) += dt * a.middleCols<3>(kV);
    b.middleCols<3>(kV) += a.middleCols<3>(kTheta) * f_v_theta.transpose() + a.middleCols<3>(kAccelBias) * f_v_ba.transpose();
    b.middleCols<3>(kTheta) = a.middleCols<3>(kTheta) * f_theta_theta.transpose() + f_theta_bg * a.middleCols<3>(kGyroBias);
    const ImuNoise& n = config_.noise;
    b.block<3, 3>(kV, kV).diagonal().array() += n.accel_noise_density * n.accel_noise_density * dt;
    b.block<3, 3>(kTheta, kTheta).diagonal().array() += n.gyro_noise_density * n.gyro_noise_density * dt;
    b.block<3, 3>(kAccelBias, kAccelBias).diagonal().array() += n.accel_random_walk * n.accel_random_walk * dt;
    b.block<3, 3>(kGyroBias, kGyroBias).diagonal().array() += n.gyro_random_walk * n.gyro_random_walk * dt;
    p = 0.5 * (b + b.transpose());
}

MeasurementOutcome ErrorStateFilter::update(NominalState& x, ErrorCovariance& p, const VisualMeasurement& m,
                                            double& mahalanobis2) const {
    const Eigen::Matrix3d r = x.orientation.toRotationMatrix();
    const Eigen::Vector3d p_ic = config_.imu_from_camera.translation();
    const Eigen::Matrix3d r_ic = config_.imu_from_camera.linear();
    const Eigen::Vector3d predicted_position = x.position + r * p_ic;
    const Eigen::Matrix3d predicted_rotation = r * r_ic;

    Vector6 residual;
    residual.head<3>() = m.world_from_camera.translation() - predicted_position;
    residual.tail<3>() = so3::log(Eigen::Matrix3d(predicted_rotation.transpose() * m.world_from_camera.linear()));

    Matrix6x15 h = Matrix6x15::Zero();
    h.block<3, 3>(0, kP).setIdentity();
    h.block<3, 3>(0, kTheta) = -r * so3::skew(p_ic);
    h.block<3, 3>(3, kTheta) = r_ic.transpose();

    const Matrix15x6 pht = p * h.transpose();
    const Matrix6 s = h * pht + m.covariance;
    const Eigen::LDLT<Matrix6> s_ldlt(s);
    mahalanobis2 = residual.dot(s_ldlt.solve(residual));
    if (config_.gating && !(mahalanobis2 <= config_.gating_threshold)) return MeasurementOutcome::rejected_by_gating;

    const Matrix15x6 k = s_ldlt.solve(pht.transpose()).transpose();
    const Eigen::Matrix<double, 15, 1> dx = k * residual;
    // Joseph form: stays symmetric positive definite under rounding.
    const ErrorCovariance i_kh = ErrorCovariance::Identity() - k * h;
    ErrorCovariance updated = i_kh * p * i_kh.transpose() + k * m.covariance * k.transpose();

    // Inject the error into the nominal state, then reset the error (Solà §6.3).
    x.position += dx.segment<3>(kP);
    x.velocity += dx.segment<3>(kV);
    const Eigen::Vector3d dtheta = dx.segment<3>(kTheta);
    x.orientation = (x.orientation * so3::exp(dtheta)).normalized();
    x.accel_bias += dx.segment<3>(kAccelBias);
    x.gyro_bias += dx.segment<3>(kGyroBias);
    ErrorCovariance g = ErrorCovariance::Identity();
    g.block<3, 3>(kTheta, kTheta) -= so3::skew(0.5 * dtheta);
    p = g * updated * g.transpose();
    p = 0.5 * (p + p.transpose());
    return MeasurementOutcome::accepted;
}

ErrorCovariance ErrorStateFilter::initial_covariance(const VisualMeasurement& m, bool still, bool biases_known) const {
    ErrorCovariance p = ErrorCovariance::Zero();
    p.block<3, 3>(kP, kP) = m.covariance.topLeftCorner<3, 3>();
    const Eigen::Matrix3d r_ic = config_.imu_from_camera.linear();
    p.block<3, 3>(kTheta, kTheta) = r_ic * m.covariance.bottomRightCorner<3, 3>() * r_ic.transpose();
    const double sv = still ? config_.initial_velocity_sigma_still : config_.initial_velocity_sigma_moving;
    const double sbg = biases_known ? config_.initial_gyro_bias_sigma_still : config_.initial_gyro_bias_sigma_moving;
    p.block<3, 3>(kV, kV).diagonal().setConstant(sv * sv);
    p.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(config_.initial_accel_bias_sigma * config_.initial_accel_bias_sigma);
    p.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(sbg * sbg);
    return p;
}

void ErrorStateFilter::restart(Checkpoint& c, const VisualMeasurement& m) const {
    const Eigen::Isometry3d world_from_imu = m.world_from_camera * config_.imu_from_camera.inverse();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    if (c.last_rejected && m.time > c.last_rejected->time) {
        const Eigen::Isometry3d previous = c.last_rejected->world_from_camera * config_.imu_from_camera.inverse();
        velocity = (world_from_imu.translation() - previous.translation()) / (m.time - c.last_rejected->time);
    }
    c.state.position = world_from_imu.translation();
    c.state.orientation = Eigen::Quaterniond(world_from_imu.linear()).normalized();
    c.state.velocity = velocity;
    c.covariance = initial_covariance(m, false, false);
    c.consecutive_rejections = 0;
    c.last_rejected.reset();
}

void ErrorStateFilter::try_initialize() {
    if (initialized() || pending_.empty() || init_imu_.size() < 2) return;
    const VisualMeasurement& first = pending_.front();
    if (init_imu_.back().time < first.time) return;  // wait for IMU past the pose
    if (first.time < init_imu_.front().time) {
        count(MeasurementOutcome::too_old, 1);
        pending_.erase(pending_.begin());
        return;
    }
    const VisualMeasurement m = first;
    pending_.erase(pending_.begin());
    initialize(m);
}

void ErrorStateFilter::initialize(const VisualMeasurement& m) {
    // The most recent still window ending at or before the pose: gravity and gyro bias from it.
    std::size_t end = 0;
    while (end + 1 < init_imu_.size() && init_imu_[end + 1].time <= m.time) ++end;
    const std::optional<StillInterval> still =
        find_latest_still(init_imu_, m.time, config_.still);
    const bool still_at_pose = still && m.time - still->end < 0.1;
    Eigen::Vector3d mean_accel = Eigen::Vector3d::Zero();
    if (still) {
        mean_accel = still->mean_accel;
    } else {
        // Moving from the start: the mean specific force over the last window still points up on average.
        std::size_t count = 0;
        for (std::size_t i = 0; i <= end; ++i) {
            if (m.time - init_imu_[i].time <= config_.still.window) {
                mean_accel += init_imu_[i].accel;
                ++count;
            }
        }
        mean_accel /= double(std::max<std::size_t>(count, 1));
    }

    NominalState x;
    x.time = m.time;
    const Eigen::Isometry3d world_from_imu = m.world_from_camera * config_.imu_from_camera.inverse();
    Eigen::Matrix3d r = world_from_imu.linear();
    if (config_.gravity_world) {
        // Roll and pitch from the accelerometer, heading from the visual pose: the smallest
        // rotation that makes the measured specific force point against gravity.
        const Eigen::Vector3d up_measured = r * mean_accel;
        const Eigen::Quaterniond correction = Eigen::Quaterniond::FromTwoVectors(up_measured, -*config_.gravity_world);
        r = correction.toRotationMatrix() * r;
        gravity_ = *config_.gravity_world;
    } else {
        gravity_ = -(r * mean_accel).normalized() * config_.gravity_magnitude;
    }
    x.orientation = Eigen::Quaterniond(r).normalized();
    x.position = world_from_imu.translation();
    x.velocity.setZero();
    if (still) x.gyro_bias = still->mean_gyro;
    stats_.initialized_while_still = still.has_value() && still_at_pose;

    const ErrorCovariance p = initial_covariance(m, stats_.initialized_while_still, still.has_value());

    const ImuSample at = end + 1 < init_imu_.size() ? interpolate(init_imu_[end], init_imu_[end + 1], m.time) : init_imu_[end];
    checkpoints_.push_back({x, p, at, 0, std::nullopt});
    applied_.push_back({m, MeasurementOutcome::initialized});
    count(MeasurementOutcome::initialized, 1);
    if (callback_) callback_(m.time, MeasurementOutcome::initialized, 0.0);

    // The IMU that came after the pose goes through the normal path.
    std::deque<ImuSample> later;
    for (const auto& sample : init_imu_)
        if (sample.time > m.time) later.push_back(sample);
    init_imu_.clear();
    stats_.imu_samples -= later.size();
    for (const auto& sample : later) add_imu(sample);
}

void ErrorStateFilter::trim() {
    const double newest = checkpoints_.back().state.time;
    while (checkpoints_.size() > 2 && newest - checkpoints_[1].state.time > config_.buffer_seconds) checkpoints_.pop_front();
    const double oldest = checkpoints_.front().state.time;
    while (!applied_.empty() && applied_.front().measurement.time < oldest) applied_.pop_front();
}

PoseEstimate ErrorStateFilter::pose_at(double t) const {
    PoseEstimate estimate;
    estimate.time = t;
    if (checkpoints_.empty()) return estimate;
    NominalState x;
    if (t < checkpoints_.front().state.time) {
        estimate.source = PoseSource::outside_buffer;
        return estimate;
    }
    const Checkpoint& last = checkpoints_.back();
    if (t > last.state.time) {
        if (t - last.state.time > config_.extrapolation_horizon) {
            estimate.source = PoseSource::beyond_horizon;
            return estimate;
        }
        x = last.state;
        ErrorCovariance unused;
        ImuSample held = last.imu;
        held.time = t;
        ImuSample from = last.imu;
        propagate(x, unused, from, held, false);
        estimate.source = PoseSource::extrapolated;
    } else {
        auto after = std::lower_bound(checkpoints_.begin(), checkpoints_.end(), t,
                                      [](const Checkpoint& c, double time) { return c.state.time < time; });
        if (after == checkpoints_.begin()) {
            x = after->state;
        } else {
            const Checkpoint& b = *after;
            const Checkpoint& a = *std::prev(after);
            const double w = (t - a.state.time) / (b.state.time - a.state.time);
            x = a.state;
            x.position = (1 - w) * a.state.position + w * b.state.position;
            x.velocity = (1 - w) * a.state.velocity + w * b.state.velocity;
            x.orientation = a.state.orientation.slerp(w, b.state.orientation);
        }
        estimate.source = PoseSource::interpolated;
    }
    estimate.world_from_imu = Eigen::Isometry3d::Identity();
    estimate.world_from_imu.linear() = x.orientation.toRotationMatrix();
    estimate.world_from_imu.translation() = x.position;
    estimate.world_from_camera = estimate.world_from_imu * config_.imu_from_camera;
    estimate.velocity = x.velocity;
    return estimate;
}

}  // namespace a4d
