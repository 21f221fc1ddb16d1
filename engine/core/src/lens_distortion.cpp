#include "attention4d/core/lens_distortion.hpp"

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

struct Coefficients {
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0;
};

Coefficients coefficients(const std::vector<double>& d) {
    if (!d.empty() && d.size() != 4 && d.size() != 5 && d.size() != 8) {
        throw Error("lens distortion needs 4, 5 or 8 OpenCV coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6]]), got " +
                    std::to_string(d.size()));
    }
    Coefficients c;
    if (d.empty()) return c;
    c.k1 = d[0];
    c.k2 = d[1];
    c.p1 = d[2];
    c.p2 = d[3];
    if (d.size() > 4) c.k3 = d[4];
    if (d.size() > 5) {
        c.k4 = d[5];
        c.k5 = d[6];
        c.k6 = d[7];
    }
    return c;
}

Eigen::Vector2d distort(const Coefficients& c, const Eigen::Vector2d& p, Eigen::Matrix2d* jacobian) {
    const double x = p.x(), y = p.y();
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double numerator = 1 + c.k1 * r2 + c.k2 * r4 + c.k3 * r6;
    const double denominator = 1 + c.k4 * r2 + c.k5 * r4 + c.k6 * r6;
    const double radial = numerator / denominator;
    const Eigen::Vector2d out(x * radial + 2 * c.p1 * x * y + c.p2 * (r2 + 2 * x * x),
                              y * radial + c.p1 * (r2 + 2 * y * y) + 2 * c.p2 * x * y);
    if (jacobian) {
        // d radial / d r2, then the chain through r2 = x² + y².
        const double dnum = c.k1 + 2 * c.k2 * r2 + 3 * c.k3 * r4;
        const double dden = c.k4 + 2 * c.k5 * r2 + 3 * c.k6 * r4;
        const double dradial = (dnum * denominator - numerator * dden) / (denominator * denominator);
        (*jacobian)(0, 0) = radial + x * dradial * 2 * x + 2 * c.p1 * y + c.p2 * 6 * x;
        (*jacobian)(0, 1) = x * dradial * 2 * y + 2 * c.p1 * x + c.p2 * 2 * y;
        (*jacobian)(1, 0) = y * dradial * 2 * x + c.p1 * 2 * x + 2 * c.p2 * y;
        (*jacobian)(1, 1) = radial + y * dradial * 2 * y + c.p1 * 6 * y + 2 * c.p2 * x;
    }
    return out;
}

}  // namespace

Eigen::Vector2d distort_normalized(const std::vector<double>& distortion, const Eigen::Vector2d& point) {
    return distort(coefficients(distortion), point, nullptr);
}

Eigen::Vector2d undistort_normalized(const std::vector<double>& distortion, const Eigen::Vector2d& distorted) {
    const Coefficients c = coefficients(distortion);
    Eigen::Vector2d p = distorted;  // the distortion is small near the centre: a good start
    for (int iteration = 0; iteration < 50; ++iteration) {
        Eigen::Matrix2d j;
        const Eigen::Vector2d residual = distort(c, p, &j) - distorted;
        if (residual.norm() < 1e-13) break;
        p -= j.partialPivLu().solve(residual);
    }
    return p;
}

Eigen::Vector3d pixel_to_ray(const CalibratedCamera& camera, const Eigen::Vector2d& pixel) {
    const Eigen::Vector3d pinhole = pixel_direction(camera.intrinsics, pixel.x(), pixel.y());
    const Eigen::Vector2d undistorted = undistort_normalized(camera.distortion, pinhole.head<2>());
    return {undistorted.x(), undistorted.y(), 1.0};
}

Eigen::Vector2d point_to_pixel(const CalibratedCamera& camera, const Eigen::Vector3d& point) {
    const Eigen::Vector2d distorted = distort_normalized(camera.distortion, point.head<2>() / point.z());
    return project(camera.intrinsics, Eigen::Vector3d(distorted.x(), distorted.y(), 1.0));
}

}  // namespace a4d
