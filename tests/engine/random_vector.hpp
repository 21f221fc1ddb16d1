// Random vectors for the tests' scenes, the same under every compiler.
#pragma once

#include <random>

#include <Eigen/Core>

namespace a4d::test {

// Three draws of `distribution` as a vector, one statement each: as constructor arguments their
// order would be the compiler's (gcc draws z first, clang x), and so would every scene. z, y, x
// keeps the draws the tests' measured figures were taken with (gcc's).
template <class Distribution>
Eigen::Vector3d random_vector(Distribution& distribution, std::mt19937& rng) {
    const double z = distribution(rng);
    const double y = distribution(rng);
    const double x = distribution(rng);
    return {x, y, z};
}

}  // namespace a4d::test
