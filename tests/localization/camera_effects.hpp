// Live frames for localizer tests: renders of the map changed the way a real camera changes them,
// and initial guesses off the truth.
#pragma once

#include <cstdint>
#include <random>

#include "attention4d/engine/camera.hpp"
#include "attention4d/localization/nid.hpp"

namespace a4d::test {

// What a real camera does to the map's albedo: a shading gradient across the image, a gamma,
// Gaussian noise (σ 5/255) and a blur (σ 1 px).
GreyImage relight(const GreyImage& image, double gamma, std::uint32_t seed);

// The pose moved `metres` and turned `degrees` in random directions.
Pose perturbed(const Pose& truth, std::mt19937& rng, double metres, double degrees);

}  // namespace a4d::test
