// The NID histograms (nid.hpp) in single precision, compiled for the CPU it runs on: the fastest
// CPU kernel we can write, and so the baseline the Vulkan kernels are measured against on a CPU
// driver (`a4d bench nid`: native_cpu_ms, ratio_to_native).
//
// Each joint bin holds its count and its six derivative sums side by side (eight floats, two
// four-lane vectors): a pixel's 4 × 4 spline support is then 32 vector multiply-adds, where the
// bin-by-bin layout of NidHistograms would take 112 scattered scalar ones. Each thread sums into
// its own accumulators; the threads' sums are added in double precision at the end.
#pragma once

#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_evaluator.hpp"

namespace a4d {

// The same histograms as nid_histograms_cpu() to single precision, over `threads` threads (the
// calling thread is one of them).
NidHistograms nid_histograms_native(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& intrinsics,
                                    const Eigen::Isometry3d& live_from_key, int bins, int threads = 2);

// The kernel as a tracker's evaluator: the key frame and the live image are kept in host memory.
class NidNative final : public NidEvaluator {
public:
    // threads 0: one per hardware thread.
    explicit NidNative(int bins = 16, int threads = 0);
    void set_key_frame(const KeyFramePoints& key) override { key_ = key; }
    void set_live_image(const GreyImage& image) override { live_ = image; }
    NidHistograms histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key) override;
    std::size_t key_points() const override { return key_.points.size(); }

private:
    int bins_, threads_;
    KeyFramePoints key_;
    GreyImage live_;
};

}  // namespace a4d
