// Normalized Information Distance between a key frame and a live frame, with its analytic
// gradient with respect to the relative pose (C*, Oishi et al., RA-L 2020; the 4D Attention
// paper's Eq. 3).
//
// Every key-frame pixel i with depth gives a 3D point P_i (key camera frame) and a reference
// intensity r_i ∈ [0, 1]. For a relative pose T = T_live←key the point projects to u_i in the
// live image, whose bilinearly interpolated intensity is l_i. Cubic B-spline Parzen windows spread
// each (r_i, l_i) pair over 4 × 4 bins of a joint histogram; with p its normalized form,
//   H = −Σ p log p (joint entropy), H_r, H_l the marginal entropies, MI = H_r + H_l − H,
//   NID = (H − MI) / H = 2 − (H_r + H_l) / H.
// The derivative histograms ∂p/∂ξ_k, k = 0..5, for a left increment T ← Exp(ξ) T (ξ = [ρ; φ])
// follow from the B-spline derivative and the exact derivative of the bilinear interpolant —
// bilinearly sampled precomputed gradients are off by 1.4–5% (docs/lavapipe.md). The CPU code
// here is the double-precision reference; the GPU kernels (nid_gpu.hpp) produce the same
// histograms.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "attention4d/core/camera.hpp"

namespace a4d {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The pixels of a key frame used for tracking.
struct KeyFramePoints {
    std::vector<Eigen::Vector3f> points;  // key camera frame, metres
    std::vector<float> intensities;       // [0, 1]
};

// A live grey image in [0, 1], row-major, already undistorted to `intrinsics`.
struct GreyImage {
    std::uint32_t width = 0, height = 0;
    std::vector<float> pixels;
    float at(std::uint32_t x, std::uint32_t y) const { return pixels[std::size_t(y) * width + x]; }
};

// Raw (unnormalized) sums: joint[a * bins + b] for reference bin a and live bin b, and the six
// derivative histograms derivative[k * bins² + a * bins + b]; `count` pixels contributed.
struct NidHistograms {
    int bins = 16;
    double count = 0;
    std::vector<double> joint;
    std::vector<double> derivative;
    explicit NidHistograms(int bins = 16);
};

struct NidValue {
    double nid = 1.0;
    Vector6d gradient = Vector6d::Zero();  // ∂NID/∂ξ for T ← Exp(ξ) T
    double joint_entropy = 0, reference_entropy = 0, live_entropy = 0, mutual_information = 0;
    double count = 0;  // pixels that projected into the live image
};

// Entropies, NID and its gradient from the histograms (the CPU side of every implementation).
NidValue nid_from_histograms(const NidHistograms& histograms);

// NID's gradient is linear in the derivative histograms: gradient[k] = Σ_bin C[bin] ·
// derivative[k · bins² + bin], with C = ∂NID/∂(a derivative sum) set by the joint histogram alone.
// Returns C (bins², zero where nothing was counted). A kernel that has the joint histogram first
// can then sum each pixel's C-weighted spline derivatives into six numbers, instead of 6 · 16
// derivative sums a pixel (nid_native.hpp).
std::vector<double> nid_gradient_coefficients(const NidHistograms& histograms, const NidValue& value);

// The double-precision reference of the whole evaluation, split over `threads` threads.
NidHistograms nid_histograms_cpu(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& intrinsics,
                                 const Eigen::Isometry3d& live_from_key, int bins, int threads = 2);

// Separable Gaussian blur (σ in pixels; 0 returns the image). NID's basin of convergence is as
// wide as the images' structure is coarse: blurring both frames widens it.
GreyImage gaussian_blur(const GreyImage& image, double sigma);

// Divides out slowly varying illumination (shading, vignetting): each pixel over a Gaussian
// average of its surroundings (σ in pixels), as local contrast. Equalization after it maps the
// result back to [0, 1]. A global monotone map leaves NID alone; a spatially varying gain does not.
GreyImage normalize_illumination(const GreyImage& image, double sigma);

// Histogram equalization: each intensity replaced by its rank in the image (the midpoint of its
// level's share of the cumulative histogram, 4096 levels). Fixed-bin Parzen histograms make NID
// only approximately blind to monotone intensity maps (a gamma of 0.6 moves it by ~0.01); after
// equalization any monotone map gives the same image, so NID is exactly invariant.
GreyImage equalized(const GreyImage& image);
// The same for the reference intensities of a key frame.
void equalize(KeyFramePoints& key);

// Cubic B-spline weights of a value in [0, 1] over `bins` bins: the first bin and the four
// weights (and their derivatives with respect to the value).
struct SplineWeights {
    int first_bin = 0;
    double weight[4] = {0, 0, 0, 0};
    double derivative[4] = {0, 0, 0, 0};
};
SplineWeights spline_weights(double value, int bins);

}  // namespace a4d
