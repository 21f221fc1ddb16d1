#include "attention4d/localization/visual_measurement.hpp"

#include <algorithm>

namespace a4d {

VisualMeasurement VisualMeasurement::with_sigmas(double time, const Eigen::Isometry3d& world_from_camera,
                                                 double position_sigma, double orientation_sigma) {
    VisualMeasurement m;
    m.time = time;
    m.world_from_camera = world_from_camera;
    m.covariance.setZero();
    m.covariance.topLeftCorner<3, 3>().diagonal().setConstant(position_sigma * position_sigma);
    m.covariance.bottomRightCorner<3, 3>().diagonal().setConstant(orientation_sigma * orientation_sigma);
    return m;
}

VisualMeasurement VisualMeasurement::from_tracking(double time, const Eigen::Isometry3d& world_from_camera,
                                                   const TrackingQuality& quality, const MeasurementNoiseModel& model) {
    const double excess = std::max(0.0, quality.final_nid - model.good_nid) / std::max(1e-9, 1.0 - model.good_nid);
    const double scale = (1.0 + (model.nid_gain - 1.0) * std::min(1.0, excess)) / std::max(model.min_overlap, quality.overlap);
    return with_sigmas(time, world_from_camera, model.base_position_sigma * scale, model.base_orientation_sigma * scale);
}

}  // namespace a4d
