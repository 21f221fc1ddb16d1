// The filter on real data: EuRoC V1_01's ADIS16448 IMU at 200 Hz with ground-truth poses at
// 20 Hz, perturbed (σ 1 cm, 0.5° per axis), as the visual measurements. See euroc_scenario.hpp
// for why the 20 Hz file is the ground truth.
#include <gtest/gtest.h>

#include <filesystem>

#include "euroc_scenario.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

test::EurocOptions options_for(const std::string& dir) {
    test::EurocOptions o;
    o.data_dir = dir;
    o.config = test::euroc_filter_config();
    return o;
}

void print(const char* what, const test::EurocResult& r) {
    std::printf("%s: %zu estimates, translation rmse %.2f mm (max %.1f mm), rotation rmse %.3f deg, accepted %llu, "
                "rejected %llu (outliers %zu of which rejected %zu; inliers rejected %zu), restarts %llu\n",
                what, r.compared, r.translation_rmse * 1e3, r.max_translation_error * 1e3, r.rotation_rmse_deg,
                static_cast<unsigned long long>(r.statistics.accepted),
                static_cast<unsigned long long>(r.statistics.rejected_by_gating), r.outliers, r.outliers_rejected,
                r.inliers_rejected, static_cast<unsigned long long>(r.statistics.reinitializations));
}

TEST(Euroc, EstimateIsMoreAccurateThanTheVisualPoses) {
    A4D_REQUIRE_DATA("euroc-v1-01-imu", euroc);
    const test::EurocResult r = test::run_euroc(options_for(euroc));
    print("EuRoC V1_01", r);
    EXPECT_GT(r.compared, 25000u);
    EXPECT_LT(r.translation_rmse, 0.01);
    EXPECT_LT(r.rotation_rmse_deg, 0.5);
    EXPECT_EQ(r.statistics.reinitializations, 0u);
}

TEST(Euroc, HalfASecondWithoutVisualPosesStaysWithin5cm) {
    A4D_REQUIRE_DATA("euroc-v1-01-imu", euroc);
    // Gaps at nine places along the flight, so no single lucky placement passes the test.
    for (double start = 15; start <= 135; start += 15) {
        test::EurocOptions o = options_for(euroc);
        o.cut_start = start;
        o.cut_length = 0.5;
        const test::EurocResult r = test::run_euroc(o);
        std::printf("gap at %.0f s: max error in the gap %.1f mm, rmse %.2f mm\n", start, r.max_translation_error_in_cut * 1e3,
                    r.translation_rmse * 1e3);
        EXPECT_LT(r.max_translation_error_in_cut, 0.05) << "gap at " << start << " s";
        EXPECT_GT(r.max_translation_error_in_cut, 0.0) << "the gap was not evaluated";
        EXPECT_EQ(r.statistics.reinitializations, 0u);
    }
}

TEST(Euroc, GatingRejectsOutliers) {
    A4D_REQUIRE_DATA("euroc-v1-01-imu", euroc);
    test::EurocOptions o = options_for(euroc);
    o.outlier_fraction = 0.05;
    const test::EurocResult r = test::run_euroc(o);
    print("EuRoC V1_01, 5% outliers 30 cm off", r);
    EXPECT_GT(r.outliers, 100u);
    EXPECT_GE(r.outliers_rejected, r.outliers * 95 / 100);
    EXPECT_LT(r.inliers_rejected, 20u);
    EXPECT_LT(r.translation_rmse, 0.015);
}

TEST(Euroc, PosesArriving60msLateAreAbsorbed) {
    A4D_REQUIRE_DATA("euroc-v1-01-imu", euroc);
    test::EurocOptions o = options_for(euroc);
    o.latency = 0.06;
    const test::EurocResult r = test::run_euroc(o);
    print("EuRoC V1_01, poses 60 ms late", r);
    EXPECT_GT(r.statistics.late_measurements, 2000u);
    EXPECT_LT(r.translation_rmse, 0.01);
    EXPECT_LT(r.rotation_rmse_deg, 0.5);
}

}  // namespace
}  // namespace a4d
