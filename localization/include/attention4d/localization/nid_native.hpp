// NID (nid.hpp) in single precision, compiled for the CPU it runs on: the fastest CPU code we
// can write, and so the baseline the Vulkan kernels are measured against on a CPU driver
// (`a4d bench nid`: native_cpu_ms, ratio_to_native). Two forms:
//
// - nid_histograms_native(): the histograms themselves, as the Vulkan kernels give them. Each
//   joint bin holds its count and its six derivative sums side by side (two four-lane vectors):
//   a pixel's 4 × 4 spline support is 32 vector multiply-adds.
// - NidNative::evaluate(), what the tracker calls: NID and its gradient without the derivative
//   histograms (nid_gradient_coefficients), four pixels a vector through projection, sampling
//   and spline weights.
//
// Each thread sums into its own accumulators; the threads' sums are added in double precision.
#pragma once

#include <memory>
#include <vector>

#include "attention4d/core/worker_team.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_evaluator.hpp"

namespace a4d {

namespace native_nid {
struct KeyQuads;
struct Share;
}  // namespace native_nid

// The same histograms as nid_histograms_cpu() to single precision, over `threads` threads (the
// calling thread is one of them).
NidHistograms nid_histograms_native(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& intrinsics,
                                    const Eigen::Isometry3d& live_from_key, int bins, int threads = 2);

// The kernel as a tracker's evaluator: the key frame and the live image are kept in host memory.
class NidNative final : public NidEvaluator {
public:
    // threads 0: usable_cores(). The result does not depend on the number of threads.
    explicit NidNative(int bins = 16, int threads = 0);
    ~NidNative() override;
    void set_key_frame(const KeyFramePoints& key) override;
    void set_live_image(const GreyImage& image) override { live_ = image; }
    NidHistograms histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key) override;
    std::size_t key_points() const override { return key_.points.size(); }
    // Without the derivative histograms: a first pass sums the joint histogram, from which
    // nid_gradient_coefficients() gives each joint bin's weight on the gradient; a second pass
    // sums each point's weighted spline derivatives into the six numbers (16 + 16 + 6
    // multiply-adds a point instead of 112). with_gradient false: the first pass alone.
    NidValue evaluate(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key, bool with_gradient = true) override;

private:
    int bins_, threads_;
    KeyFramePoints key_;
    GreyImage live_;
    std::unique_ptr<native_nid::KeyQuads> quads_;  // the key frame laid out for the evaluation
    std::unique_ptr<WorkerTeam> team_;              // min(threads_, shares) members; member m sums shares m, m + size, …
    std::vector<native_nid::Share> shares_;  // a fixed number, kept from one evaluation to the next
};

}  // namespace a4d
