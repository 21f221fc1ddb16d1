// NID and its analytic gradient: the CPU reference against finite differences, the GPU kernels
// and the single-precision CPU kernel against the CPU reference, and the properties that make
// NID the right cost for a map that never looks like the camera image: minimal at the true pose,
// blind to monotone intensity maps.
#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/core/imu_sample.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_gpu.hpp"
#include "attention4d/localization/nid_native.hpp"
#include "attention4d/localization/so3.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

Eigen::Isometry3d exp_left(const Vector6d& xi, const Eigen::Isometry3d& t) {
    Eigen::Isometry3d increment = Eigen::Isometry3d::Identity();
    increment.linear() = so3::exp(xi.tail<3>()).toRotationMatrix();
    increment.translation() = xi.head<3>();
    return increment * t;
}

class Nid : public test::RenderingTest {
protected:
    void SetUp() override {
        test::RenderingTest::SetUp();
        room_.model = renderer_->add_model(std::make_shared<SceneData>(make_demo_room()));
        view_.intrinsics = {250, 250, 159.5, 119.5, 0, 320, 240};
        view_.world_from_camera = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
        KeyFrameOptions options;
        options.border = 16;  // small motions keep every point inside the live image
        key_ = render_key_frame(*renderer_, view_, {room_}, options);
    }
    // The live frame rendered at world_from_key · key_from_live.
    GreyImage live_at(const Eigen::Isometry3d& live_from_key) {
        RenderView live = view_;
        live.world_from_camera = view_.world_from_camera * live_from_key.inverse();
        return render_grey(*renderer_, live, {room_});
    }

    DrawInstance room_;
    RenderView view_;
    KeyFrame key_;
};

TEST_F(Nid, AnalyticGradientMatchesFiniteDifferences) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(0.04, -0.02, 0.03);
    truth.linear() = so3::exp(Eigen::Vector3d(0.01, 0.03, -0.02)).toRotationMatrix();
    const GreyImage live = live_at(truth);
    // Evaluated away from the minimum, where the gradient is not small.
    Vector6d offset;
    offset << 0.02, 0.01, -0.015, 0.008, -0.01, 0.012;
    const Eigen::Isometry3d at = exp_left(offset, truth);
    const NidValue value = nid_from_histograms(nid_histograms_cpu(key_.points, live, key_.intrinsics, at, 16));
    ASSERT_GT(value.count, 50000);
    for (int k = 0; k < 6; ++k) {
        // Small: the bilinear interpolant has kinks at pixel borders, and a larger step averages
        // the gradient over the points that cross one (1e-4 moves component 4 by 0.8%).
        const double h = 3e-6;
        Vector6d step = Vector6d::Zero();
        step[k] = h;
        const double plus = nid_from_histograms(nid_histograms_cpu(key_.points, live, key_.intrinsics, exp_left(step, at), 16)).nid;
        const double minus = nid_from_histograms(nid_histograms_cpu(key_.points, live, key_.intrinsics, exp_left(-step, at), 16)).nid;
        const double numeric = (plus - minus) / (2 * h);
        std::printf("d NID / d xi_%d: analytic %+.6e, central difference %+.6e\n", k, value.gradient[k], numeric);
        EXPECT_NEAR(value.gradient[k], numeric, 1e-3 * value.gradient.norm()) << "component " << k;
    }
}

// `h` against the double-precision reference `c`, to what float accumulation can resolve.
void expect_same_histograms(const char* name, int bins, const NidHistograms& h, const NidHistograms& c) {
    EXPECT_EQ(h.count, c.count) << name << ", " << bins << " bins";
    // Errors relative to each histogram's total mass (L1): the derivative histograms sum
    // contributions of both signs, so single bins can be small differences of large sums
    // that float accumulation cannot resolve better than ~1e-7 of the mass.
    auto relative_error = [&](std::size_t offset, std::size_t size) {
        double mass = 0, error = 0;
        for (std::size_t i = offset; i < offset + size; ++i) mass += std::abs(c.derivative[i]);
        for (std::size_t i = offset; i < offset + size; ++i) error = std::max(error, std::abs(h.derivative[i] - c.derivative[i]));
        return error / mass;
    };
    double joint_mass = 0, joint_error = 0, derivative_error = 0;
    for (std::size_t i = 0; i < c.joint.size(); ++i) {
        joint_mass += c.joint[i];
        joint_error = std::max(joint_error, std::abs(h.joint[i] - c.joint[i]));
    }
    const std::size_t b2 = std::size_t(bins) * bins;
    for (int k = 0; k < 6; ++k) derivative_error = std::max(derivative_error, relative_error(k * b2, b2));
    const NidValue hv = nid_from_histograms(h), cv = nid_from_histograms(c);
    std::printf("%s, %d bins: histogram error %.2e, derivative histogram error %.2e (of their mass), NID %.8f vs %.8f, "
                "gradient error %.2e\n",
                name, bins, joint_error / joint_mass, derivative_error, hv.nid, cv.nid, (hv.gradient - cv.gradient).norm() / cv.gradient.norm());
    EXPECT_LT(joint_error, 1e-4 * joint_mass) << name << ", " << bins << " bins";
    EXPECT_LT(derivative_error, 1e-4) << name << ", " << bins << " bins";
    EXPECT_NEAR(hv.nid, cv.nid, 1e-4 * cv.nid) << name << ", " << bins << " bins";
    EXPECT_LT((hv.gradient - cv.gradient).norm(), 1e-4 * cv.gradient.norm()) << name << ", " << bins << " bins";
}

TEST_F(Nid, GpuHistogramsEqualTheCpuReference) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(-0.03, 0.02, 0.05);
    truth.linear() = so3::exp(Eigen::Vector3d(-0.02, 0.02, 0.01)).toRotationMatrix();
    const GreyImage live = live_at(truth);
    for (const NidKernel kernel : {NidKernel::shared_atomics, NidKernel::private_chunks})
    for (int bins : {8, 16, 32}) {
        NidGpu gpu(context(), bins, kernel);
        gpu.set_key_frame(key_.points);
        gpu.set_live_image(live);
        const Eigen::Isometry3d at = exp_left((Vector6d() << 0.01, 0, 0.005, 0, 0.004, 0).finished(), truth);
        expect_same_histograms(kernel == NidKernel::shared_atomics ? "shared atomics" : "private chunks", bins,
                               gpu.histograms(key_.intrinsics, at), nid_histograms_cpu(key_.points, live, key_.intrinsics, at, bins));
    }
}

// The single-precision CPU kernel (the benchmark's baseline) computes the same histograms, with
// one thread or several (each its own accumulators).
TEST_F(Nid, NativeHistogramsEqualTheCpuReference) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(-0.03, 0.02, 0.05);
    truth.linear() = so3::exp(Eigen::Vector3d(-0.02, 0.02, 0.01)).toRotationMatrix();
    const GreyImage live = live_at(truth);
    const Eigen::Isometry3d at = exp_left((Vector6d() << 0.01, 0, 0.005, 0, 0.004, 0).finished(), truth);
    for (int threads : {1, 3})
        for (int bins : {8, 16, 32}) {
            const std::string name = "native, " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "");
            expect_same_histograms(name.c_str(), bins, nid_histograms_native(key_.points, live, key_.intrinsics, at, bins, threads),
                                   nid_histograms_cpu(key_.points, live, key_.intrinsics, at, bins));
        }
    EXPECT_THROW(nid_histograms_native(key_.points, live, key_.intrinsics, at, 3), std::invalid_argument);
    // Through the evaluator the tracker uses, and the names the command line takes.
    const std::unique_ptr<NidEvaluator> native = make_nid_evaluator(context(), 16, NidKernel::native_cpu);
    native->set_key_frame(key_.points);
    native->set_live_image(live);
    EXPECT_EQ(native->key_points(), key_.points.points.size());
    expect_same_histograms("native evaluator", 16, native->histograms(key_.intrinsics, at),
                           nid_histograms_cpu(key_.points, live, key_.intrinsics, at, 16));
    EXPECT_THROW(NidGpu(context(), 16, NidKernel::native_cpu), Error);
    for (const NidKernel kernel : {NidKernel::shared_atomics, NidKernel::private_chunks, NidKernel::native_cpu})
        EXPECT_EQ(nid_kernel_named(nid_kernel_name(kernel)), kernel);
    EXPECT_FALSE(nid_kernel_named("auto").has_value());
}

TEST_F(Nid, GradientCoefficientsGiveTheGradientFromTheDerivativeHistograms) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(0.03, 0.01, -0.02);
    const Eigen::Isometry3d at = exp_left((Vector6d() << -0.01, 0.015, 0, 0.006, 0, -0.004).finished(), truth);
    for (int bins : {8, 16, 32}) {
        const NidHistograms h = nid_histograms_cpu(key_.points, live_at(truth), key_.intrinsics, at, bins);
        const NidValue value = nid_from_histograms(h);
        const std::vector<double> c = nid_gradient_coefficients(h, value);
        ASSERT_EQ(c.size(), std::size_t(bins) * bins);
        Vector6d gradient = Vector6d::Zero();
        for (int k = 0; k < 6; ++k)
            for (std::size_t bin = 0; bin < c.size(); ++bin) gradient[k] += c[bin] * h.derivative[k * c.size() + bin];
        ASSERT_GT(value.gradient.norm(), 0.1) << bins << " bins";
        EXPECT_LT((gradient - value.gradient).norm(), 1e-9 * value.gradient.norm()) << bins << " bins";
    }
    // Nothing counted: no gradient.
    const NidHistograms empty(16);
    for (double c : nid_gradient_coefficients(empty, nid_from_histograms(empty))) EXPECT_EQ(c, 0.0);
}

// The chunk kernels keep the live image in a texel buffer that grows but does not shrink: a
// smaller image after a larger one (a pyramid level) and a larger one after it must each be read
// at their own size. Against the native kernel, which does the same float arithmetic (at
// 400×300 both are 2e-4 of the gradient off the double reference).
TEST_F(Nid, TheChunkKernelsReadEachLiveImageAtItsOwnSize) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(-0.03, 0.02, 0.05);
    truth.linear() = so3::exp(Eigen::Vector3d(-0.02, 0.02, 0.01)).toRotationMatrix();
    const Eigen::Isometry3d at = exp_left((Vector6d() << 0.01, 0, 0.005, 0, 0.004, 0).finished(), truth);
    NidGpu gpu(context(), 16, NidKernel::private_chunks);
    gpu.set_key_frame(key_.points);
    NidNative native(16, 2);
    native.set_key_frame(key_.points);
    for (const double scale : {1.0, 0.5, 1.25}) {
        RenderView live = view_;
        const auto width = static_cast<std::uint32_t>(320 * scale), height = static_cast<std::uint32_t>(240 * scale);
        live.intrinsics = {250 * scale, 250 * scale, (width - 1) / 2.0, (height - 1) / 2.0, 0, width, height};
        live.world_from_camera = view_.world_from_camera * truth.inverse();
        const GreyImage image = render_grey(*renderer_, live, {room_});
        gpu.set_live_image(image);
        native.set_live_image(image);
        const NidValue reference = nid_from_histograms(nid_histograms_cpu(key_.points, image, live.intrinsics, at, 16));
        const NidValue expected = native.evaluate(live.intrinsics, at);
        const NidValue value = gpu.evaluate(live.intrinsics, at);
        std::printf("%ux%u: NID %.8f vs %.8f (native %.8f), gradient %.2e from native's, %.2e from the reference's\n", width,
                    height, value.nid, reference.nid, expected.nid, (value.gradient - expected.gradient).norm() / expected.gradient.norm(),
                    (value.gradient - reference.gradient).norm() / reference.gradient.norm());
        EXPECT_GT(reference.count, 1000) << width << "x" << height;
        EXPECT_EQ(value.count, reference.count) << width << "x" << height;
        EXPECT_NEAR(value.nid, reference.nid, 1e-5 * reference.nid) << width << "x" << height;
        EXPECT_LT((value.gradient - expected.gradient).norm(), 1e-5 * expected.gradient.norm()) << width << "x" << height;
        EXPECT_LT((value.gradient - reference.gradient).norm(), 1e-3 * reference.gradient.norm()) << width << "x" << height;
    }
}

// The two-pass evaluations (the joint histogram, then the coefficient-weighted gradient): the
// native kernel with one thread or several, and the Vulkan chunk kernels; the atomic kernel
// through its histograms.
TEST_F(Nid, EvaluationWithoutDerivativeHistogramsEqualsTheCpuReference) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(-0.03, 0.02, 0.05);
    truth.linear() = so3::exp(Eigen::Vector3d(-0.02, 0.02, 0.01)).toRotationMatrix();
    const GreyImage live = live_at(truth);
    const auto evaluator = [&](const std::string& name, int bins) -> std::unique_ptr<NidEvaluator> {
        std::unique_ptr<NidEvaluator> made;
        if (name == "native, 1 thread") made = std::make_unique<NidNative>(bins, 1);
        if (name == "native, 3 threads") made = std::make_unique<NidNative>(bins, 3);
        if (name == "private chunks") made = std::make_unique<NidGpu>(context(), bins, NidKernel::private_chunks);
        if (name == "shared atomics") made = std::make_unique<NidGpu>(context(), bins, NidKernel::shared_atomics);
        made->set_key_frame(key_.points);
        made->set_live_image(live);
        return made;
    };
    // Two poses: 2 mm and 0.06° from the truth, and 3 cm and 1° from it.
    for (const Vector6d& offset : {(Vector6d() << 0.002, 0, 0, 0, 0.001, 0).finished(),
                                   (Vector6d() << 0.02, -0.01, 0.015, 0.01, -0.008, 0.012).finished()}) {
        const Eigen::Isometry3d at = exp_left(offset, truth);
        for (const std::string name : {"native, 1 thread", "native, 3 threads", "private chunks", "shared atomics"}) {
            for (int bins : {8, 16, 32}) {
                const std::unique_ptr<NidEvaluator> nid = evaluator(name, bins);
                const NidValue reference = nid_from_histograms(nid_histograms_cpu(key_.points, live, key_.intrinsics, at, bins));
                // Twice: what one evaluation leaves in the evaluator must not leak into the next.
                for (int round = 0; round < 2; ++round) {
                    const NidValue value = nid->evaluate(key_.intrinsics, at);
                    std::printf("%s, %d bins: NID %.8f vs %.8f, gradient error %.2e of %.3e\n", name.c_str(), bins, value.nid,
                                reference.nid, (value.gradient - reference.gradient).norm() / reference.gradient.norm(),
                                reference.gradient.norm());
                    EXPECT_EQ(value.count, reference.count) << name;
                    EXPECT_NEAR(value.nid, reference.nid, 1e-5 * reference.nid) << name;
                    EXPECT_NEAR(value.joint_entropy, reference.joint_entropy, 1e-5 * reference.joint_entropy) << name;
                    EXPECT_NEAR(value.mutual_information, reference.mutual_information, 1e-4 * reference.mutual_information) << name;
                    EXPECT_LT((value.gradient - reference.gradient).norm(), 1e-4 * reference.gradient.norm()) << name;
                }
                const NidValue value_only = nid->evaluate(key_.intrinsics, at, false);
                EXPECT_NEAR(value_only.nid, reference.nid, 1e-5 * reference.nid) << name;
                EXPECT_EQ(value_only.gradient, Vector6d::Zero()) << name;
            }
        }
    }
    // Every point out of view: nothing counted, NID at its maximum, no gradient.
    Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
    behind.translation() = Eigen::Vector3d(0, 0, -100);
    for (const std::string name : {"native, 3 threads", "private chunks"}) {
        const NidValue nothing = evaluator(name, 16)->evaluate(key_.intrinsics, behind);
        EXPECT_EQ(nothing.count, 0) << name;
        EXPECT_EQ(nothing.nid, 1.0) << name;
        EXPECT_EQ(nothing.gradient, Vector6d::Zero()) << name;
    }
}

TEST_F(Nid, IdenticalImagesAreTheMinimumOverNearbyPoses) {
    // (No gradient check here: at T = I every point lands on a pixel centre, where the bilinear
    // interpolant has a kink and its derivative is one-sided.)
    const NidValue at_identity =
        nid_from_histograms(nid_histograms_cpu(key_.points, key_.intensity, key_.intrinsics, Eigen::Isometry3d::Identity(), 16));
    for (int k = 0; k < 6; ++k) {
        for (double sign : {-1.0, 1.0}) {
            Vector6d xi = Vector6d::Zero();
            xi[k] = sign * (k < 3 ? 0.01 : 0.5 * kDegreesToRadians);
            const double moved = nid_from_histograms(nid_histograms_cpu(key_.points, key_.intensity, key_.intrinsics,
                                                                        exp_left(xi, Eigen::Isometry3d::Identity()), 16)).nid;
            EXPECT_GT(moved, at_identity.nid) << "direction " << k << " sign " << sign;
        }
    }
}

// With equalized live frames (as the tracker uses them), NID does not see a monotone remapping
// of the camera's intensities; without equalization only the inversion is exact.
TEST_F(Nid, MonotoneIntensityMapsLeaveNidUnchanged) {
    Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
    truth.translation() = Eigen::Vector3d(0.02, 0.01, -0.02);
    const GreyImage live = live_at(truth);
    KeyFramePoints key = key_.points;
    equalize(key);
    const Eigen::Isometry3d at = exp_left((Vector6d() << 0.005, -0.003, 0, 0.002, 0, 0).finished(), truth);
    const double original = nid_from_histograms(nid_histograms_cpu(key, equalized(live), key_.intrinsics, at, 16)).nid;
    auto remapped = [&](auto map) {
        GreyImage image = live;
        for (float& p : image.pixels) p = map(p);
        return nid_from_histograms(nid_histograms_cpu(key, equalized(image), key_.intrinsics, at, 16)).nid;
    };
    const double raw = nid_from_histograms(nid_histograms_cpu(key_.points, live, key_.intrinsics, at, 16)).nid;
    GreyImage raw_inverted = live;
    for (float& p : raw_inverted.pixels) p = 1.0f - p;
    EXPECT_NEAR(nid_from_histograms(nid_histograms_cpu(key_.points, raw_inverted, key_.intrinsics, at, 16)).nid, raw, 1e-9);
    const double inverted = remapped([](float p) { return 1.0f - p; });
    const double gamma_low = remapped([](float p) { return std::pow(p, 0.6f); });
    const double gamma_high = remapped([](float p) { return std::pow(p, 1.6f); });
    std::printf("NID %.6f; inverted %.6f, gamma 0.6 %.6f, gamma 1.6 %.6f\n", original, inverted, gamma_low, gamma_high);
    EXPECT_NEAR(inverted, original, 1e-3);
    EXPECT_NEAR(gamma_low, original, 1e-3);
    EXPECT_NEAR(gamma_high, original, 1e-3);
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// The blur keeps the mass of an impulse and spreads it with the requested σ, for narrow filters
// and for the wide ones done on a smaller image.
TEST(GaussianBlur, ImpulseResponseHasTheRequestedSigma) {
    for (double sigma : {1.5, 8.0, 24.0}) {
        GreyImage image;
        image.width = 257;
        image.height = 257;
        image.pixels.assign(std::size_t(257) * 257, 0.0f);
        for (std::uint32_t y = 120; y < 137; ++y)
            for (std::uint32_t x = 120; x < 137; ++x) image.pixels[std::size_t(y) * 257 + x] = 1.0f / 289.0f;  // a small square
        const GreyImage blurred = gaussian_blur(image, sigma);
        double mass = 0, second = 0;
        for (std::uint32_t y = 0; y < 257; ++y)
            for (std::uint32_t x = 0; x < 257; ++x) {
                const double p = blurred.at(x, y);
                mass += p;
                second += p * (double(x) - 128.0) * (double(x) - 128.0);
            }
        // The square itself has variance (17² − 1) / 12 = 24 along x.
        const double measured = std::sqrt(std::max(0.0, second / mass - 24.0));
        std::printf("sigma %.1f: mass %.4f, measured sigma %.2f\n", sigma, mass, measured);
        EXPECT_NEAR(mass, 1.0, 0.02);
        EXPECT_NEAR(measured, sigma, 0.15 * sigma);
    }
}

}  // namespace
}  // namespace a4d
