#include "camera_effects.hpp"

#include <algorithm>
#include <cmath>

#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/core/imu_sample.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/so3.hpp"
#include "random_vector.hpp"

namespace a4d::test {

GreyImage relight(const GreyImage& image, double gamma, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 5.0f / 255.0f);
    GreyImage shaded = image;
    for (std::uint32_t y = 0; y < image.height; ++y) {
        for (std::uint32_t x = 0; x < image.width; ++x) {
            const float shade = 0.75f + 0.45f * float(x) / image.width - 0.15f * float(y) / image.height;
            float& p = shaded.pixels[std::size_t(y) * image.width + x];
            p = std::clamp(std::pow(std::clamp(p * shade, 0.0f, 1.0f), float(gamma)) + noise(rng), 0.0f, 1.0f);
        }
    }
    // Gaussian blur, σ = 1 px (separable, 7 taps).
    const float taps[7] = {0.0044f, 0.054f, 0.242f, 0.3992f, 0.242f, 0.054f, 0.0044f};
    GreyImage blurred = shaded;
    for (int pass = 0; pass < 2; ++pass) {
        const GreyImage source = blurred;
        for (std::uint32_t y = 0; y < image.height; ++y) {
            for (std::uint32_t x = 0; x < image.width; ++x) {
                float sum = 0;
                for (int t = -3; t <= 3; ++t) {
                    const int xx = std::clamp(int(x) + (pass == 0 ? t : 0), 0, int(image.width) - 1);
                    const int yy = std::clamp(int(y) + (pass == 1 ? t : 0), 0, int(image.height) - 1);
                    sum += taps[t + 3] * source.at(std::uint32_t(xx), std::uint32_t(yy));
                }
                blurred.pixels[std::size_t(y) * image.width + x] = sum;
            }
        }
    }
    return blurred;
}

Pose perturbed(const Pose& truth, std::mt19937& rng, double metres, double degrees) {
    std::normal_distribution<double> normal(0.0, 1.0);
    const Eigen::Vector3d dt = random_vector(normal, rng).normalized() * metres;
    const Eigen::Vector3d dr = random_vector(normal, rng).normalized() * (degrees * kDegreesToRadians);
    Pose guess = truth;
    guess.translation() += dt;
    guess.linear() = so3::exp(dr).toRotationMatrix() * truth.linear();
    return guess;
}

void RoomFramesTest::SetUp() {
    RenderingTest::SetUp();
    room_.model = renderer_->add_model(std::make_shared<SceneData>(make_demo_room()));
    intrinsics_ = {250, 250, 159.5, 119.5, 0, 320, 240};
}

GreyImage RoomFramesTest::render(const Pose& pose) {
    RenderView view;
    view.intrinsics = intrinsics_;
    view.world_from_camera = pose;
    return render_grey(*renderer_, view, {room_});
}

}  // namespace a4d::test
