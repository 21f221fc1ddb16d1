// Live frames for localizer tests: renders of the map changed the way a real camera changes them,
// and initial guesses off the truth.
#pragma once

#include <cstdint>
#include <random>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/localization/nid.hpp"
#include "test_support.hpp"

namespace a4d::test {

// What a real camera does to the map's albedo: a shading gradient across the image, a gamma,
// Gaussian noise (σ 5/255) and a blur (σ 1 px).
GreyImage relight(const GreyImage& image, double gamma, std::uint32_t seed);

// The pose moved `metres` and turned `degrees` in random directions.
Pose perturbed(const Pose& truth, std::mt19937& rng, double metres, double degrees);

// The localizer tests' world: the demo room seen by a 320×240 camera (f = 250 px).
class RoomFramesTest : public RenderingTest {
protected:
    void SetUp() override;
    GreyImage render(const Pose& pose);

    DrawInstance room_;
    PinholeIntrinsics intrinsics_;
};

}  // namespace a4d::test
