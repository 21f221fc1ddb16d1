#include "attention4d/localization/nid_native.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace a4d {

namespace {

// A joint bin's count and its six derivative sums (and one lane of padding) as two four-lane
// vectors: GCC's and Clang's vector extension, so the multiply-adds are vector operations whatever
// the optimiser decides. Four lanes, the width every x86-64 and ARM64 CPU has: a wider generic
// vector on a CPU without it is split through memory (eight lanes measured 1.8x slower than
// four, docs/lavapipe.md).
typedef float Quad __attribute__((vector_size(16)));
struct Lanes {
    Quad low{}, high{};  // [count, ∂/∂ξ0, ∂/∂ξ1, ∂/∂ξ2], [∂/∂ξ3, ∂/∂ξ4, ∂/∂ξ5, 0]
    float operator[](std::size_t i) const { return i < 4 ? low[i] : high[i - 4]; }
};

struct Weights {
    int first_bin;
    float weight[4], derivative[4];
};

// spline_weights() in single precision. The bin coordinate is at least 1, so truncation is its
// floor: std::floor is a library call on x86-64 without SSE4.1 (measured: 40 % of the kernel).
inline Weights weights_of(float value, int bins) {
    const float scale = float(bins - 3);
    const float c = std::clamp(value, 0.0f, 1.0f) * scale + 1.0f;
    const int whole = std::min(static_cast<int>(c), bins - 3);
    const float f = c - float(whole), g = 1.0f - f;
    Weights w;
    w.first_bin = whole - 1;
    w.weight[0] = g * g * g * (1.0f / 6.0f);
    w.weight[1] = (3.0f * f * f * f - 6.0f * f * f + 4.0f) * (1.0f / 6.0f);
    w.weight[2] = (-3.0f * f * f * f + 3.0f * f * f + 3.0f * f + 1.0f) * (1.0f / 6.0f);
    w.weight[3] = f * f * f * (1.0f / 6.0f);
    w.derivative[0] = -0.5f * g * g * scale;
    w.derivative[1] = (1.5f * f * f - 2.0f * f) * scale;
    w.derivative[2] = (-1.5f * f * f + f + 0.5f) * scale;
    w.derivative[3] = 0.5f * f * f * scale;
    return w;
}

struct Partial {
    std::vector<Lanes> bins;  // bins² joint bins, each [count, ∂/∂ξ0..5, 0]
    double count = 0;
};

void accumulate(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& k, const Eigen::Isometry3d& t,
                int bins, std::size_t begin, std::size_t end, Partial& out) {
    out.bins.assign(std::size_t(bins) * bins, Lanes{});
    const Eigen::Matrix3f r = t.linear().cast<float>();
    const Eigen::Vector3f p = t.translation().cast<float>();
    const float fx_ = float(k.fx), fy_ = float(k.fy), skew = float(k.skew), cx = float(k.cx), cy = float(k.cy);
    const float u_limit = float(live.width) - 1.0f, v_limit = float(live.height) - 1.0f;
    const float* image = live.pixels.data();
    const std::size_t stride = live.width;
    std::size_t count = 0;
    for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3f q = r * key.points[i] + p;
        if (q.z() <= 1e-6f) continue;
        const float inv_z = 1.0f / q.z();
        const float u = fx_ * q.x() * inv_z + skew * q.y() * inv_z + cx;
        const float v = fy_ * q.y() * inv_z + cy;
        if (!(u >= 0.0f && v >= 0.0f && u < u_limit && v < v_limit)) continue;
        const auto x0 = std::size_t(u), y0 = std::size_t(v);
        const float fx = u - float(x0), fy = v - float(y0);
        const float* row = image + y0 * stride + x0;
        const float i00 = row[0], i10 = row[1], i01 = row[stride], i11 = row[stride + 1];
        const float intensity = (1 - fy) * ((1 - fx) * i00 + fx * i10) + fy * ((1 - fx) * i01 + fx * i11);
        const float du = (1 - fy) * (i10 - i00) + fy * (i11 - i01);
        const float dv = (1 - fx) * (i01 - i00) + fx * (i11 - i10);
        const float du_dx = fx_ * inv_z, du_dy = skew * inv_z, du_dz = -(fx_ * q.x() + skew * q.y()) * inv_z * inv_z;
        const float dv_dy = fy_ * inv_z, dv_dz = -fy_ * q.y() * inv_z * inv_z;
        const Eigen::Vector3f dl_dq(du * du_dx, du * du_dy + dv * dv_dy, du * du_dz + dv * dv_dz);
        const Eigen::Vector3f dl_dphi = q.cross(dl_dq);
        const Quad gradient_low = {0, dl_dq.x(), dl_dq.y(), dl_dq.z()};
        const Quad gradient_high = {dl_dphi.x(), dl_dphi.y(), dl_dphi.z(), 0};

        const Weights wr = weights_of(key.intensities[i], bins);
        const Weights wl = weights_of(intensity, bins);
        // Whole-vector arithmetic only: writing one lane goes through memory.
        constexpr Quad count_lane = {1, 0, 0, 0};
        Quad live_low[4], live_high[4];
        for (int c = 0; c < 4; ++c) {
            live_low[c] = wl.weight[c] * count_lane + wl.derivative[c] * gradient_low;
            live_high[c] = wl.derivative[c] * gradient_high;
        }
        Lanes* first = out.bins.data() + std::size_t(wr.first_bin) * bins + wl.first_bin;
        for (int a = 0; a < 4; ++a) {
            Lanes* target = first + std::size_t(a) * bins;
            const float w = wr.weight[a];
            for (int c = 0; c < 4; ++c) {
                target[c].low += w * live_low[c];
                target[c].high += w * live_high[c];
            }
        }
        ++count;
    }
    out.count = double(count);
}

}  // namespace

NidHistograms nid_histograms_native(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& intrinsics,
                                    const Eigen::Isometry3d& live_from_key, int bins, int threads) {
    if (bins < 4 || bins > 64) throw std::invalid_argument("NID bins must be in 4..64");
    if (key.points.size() != key.intensities.size()) throw std::invalid_argument("key frame points and intensities differ in count");
    if (live.pixels.size() != std::size_t(live.width) * live.height) throw std::invalid_argument("live image size and pixels differ");
    threads = std::max(1, threads);
    const std::size_t n = key.points.size();
    std::vector<Partial> partial(static_cast<std::size_t>(threads));
    std::vector<std::jthread> workers;
    for (int t = 1; t < threads; ++t) {
        workers.emplace_back([&, t] {
            accumulate(key, live, intrinsics, live_from_key, bins, n * t / threads, n * (t + 1) / threads, partial[std::size_t(t)]);
        });
    }
    accumulate(key, live, intrinsics, live_from_key, bins, 0, n / threads, partial[0]);
    workers.clear();  // joins

    NidHistograms total(bins);
    const std::size_t plane = std::size_t(bins) * bins;
    for (const Partial& part : partial) {
        total.count += part.count;
        for (std::size_t bin = 0; bin < plane; ++bin) {
            total.joint[bin] += part.bins[bin][0];
            for (std::size_t j = 0; j < 6; ++j) total.derivative[j * plane + bin] += part.bins[bin][j + 1];
        }
    }
    return total;
}

NidNative::NidNative(int bins, int threads)
    : bins_(bins), threads_(threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()))) {
    if (bins < 4 || bins > 64) throw std::invalid_argument("NID bins must be in 4..64");
}

NidHistograms NidNative::histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key) {
    if (live_.pixels.empty()) throw std::logic_error("NidNative::histograms needs a live image first");
    return nid_histograms_native(key_, live_, intrinsics, live_from_key, bins_, threads_);
}

}  // namespace a4d
