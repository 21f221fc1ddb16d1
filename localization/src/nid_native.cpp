#include "attention4d/localization/nid_native.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "attention4d/core/usable_cores.hpp"

namespace a4d {

namespace native_nid {

// Four floats (four int32) as one vector: GCC's and Clang's vector extension, so the arithmetic is
// vector operations whatever the optimiser decides. Four lanes, the width every x86-64 and ARM64
// CPU has: a wider generic vector on a CPU without it is split through memory (eight lanes
// measured 1.8x slower than four, docs/lavapipe.md).
typedef float Quad __attribute__((vector_size(16)));
typedef std::int32_t Ints __attribute__((vector_size(16)));

// The key frame as the evaluator reads it: each coordinate an array of its own (four points one
// vector load), padded to a multiple of four with points behind the camera; and each reference
// intensity's spline support, fixed with the key frame.
struct KeyQuads {
    std::vector<float> x, y, z;
    std::vector<std::uint8_t> first;  // first reference bin
    std::vector<Quad> weight;         // its four weights
};

// A 4 × 4 block of the joint histogram, one four-lane row per reference bin: the outer product
// of a point's reference and live spline weights, added whole at its support's first bins.
struct alignas(64) Block {
    Quad row[4];
};

// What the gradient pass needs of the points the count pass saw, an array each, in order.
struct SeenPoints {
    std::vector<std::uint32_t> index;  // the key point
    std::vector<float> intensity, du, dv;  // the live intensity and its image derivatives there
    std::vector<float> x, y, z, inv_z;     // the point in the live camera's frame
    // Room for n points and a vector's overrun; what is there already stays (it is overwritten).
    void reserve(std::size_t n) {
        if (index.size() >= n + 4) return;
        for (std::vector<float>* v : {&intensity, &du, &dv, &x, &y, &z, &inv_z}) v->resize(n + 4, 0.0f);
        index.resize(n + 4, 0);
    }
};

// One thread's share of the key points, and its sums.
struct Share {
    std::size_t index = 0;
    std::vector<Block> blocks;  // kCopies tables of (bins − 3)² blocks, by the support's first bins
    std::size_t count = 0;      // points seen in the live image
    SeenPoints seen;            // the first `count`, kept for the gradient pass
    double gradient[6] = {0, 0, 0, 0, 0, 0};
};

}  // namespace native_nid

namespace {

using native_nid::Block;
using native_nid::Ints;
using native_nid::KeyQuads;
using native_nid::Quad;
using native_nid::SeenPoints;
using native_nid::Share;

// A joint bin's count and its six derivative sums (and one lane of padding) as two vectors.
struct Lanes {
    Quad low{}, high{};  // [count, ∂/∂ξ0, ∂/∂ξ1, ∂/∂ξ2], [∂/∂ξ3, ∂/∂ξ4, ∂/∂ξ5, 0]
    float operator[](std::size_t i) const { return i < 4 ? low[i] : high[i - 4]; }
};

struct Weights {
    int first_bin;
    float weight[4], derivative[4];
};

// The cubic B-spline's four weights at the fraction f of the bin coordinate, and their
// derivatives with respect to the value (`scale` bins to the unit): for one value (float) or four
// (Quad).
template <typename T>
inline void spline_polynomials(T f, float scale, T weight[4], T derivative[4]) {
    const T g = 1.0f - f;
    weight[0] = g * g * g * (1.0f / 6.0f);
    weight[1] = (3.0f * f * f * f - 6.0f * f * f + 4.0f) * (1.0f / 6.0f);
    weight[2] = (-3.0f * f * f * f + 3.0f * f * f + 3.0f * f + 1.0f) * (1.0f / 6.0f);
    weight[3] = f * f * f * (1.0f / 6.0f);
    derivative[0] = -0.5f * g * g * scale;
    derivative[1] = (1.5f * f * f - 2.0f * f) * scale;
    derivative[2] = (-1.5f * f * f + f + 0.5f) * scale;
    derivative[3] = 0.5f * f * f * scale;
}

// spline_weights() in single precision. The bin coordinate is at least 1, so truncation is its
// floor: std::floor is a library call on x86-64 without SSE4.1 (measured: 40 % of the kernel).
inline Weights weights_of(float value, int bins) {
    const float scale = float(bins - 3);
    const float c = std::clamp(value, 0.0f, 1.0f) * scale + 1.0f;
    const int whole = std::min(static_cast<int>(c), bins - 3);
    Weights w;
    w.first_bin = whole - 1;
    spline_polynomials(c - float(whole), scale, w.weight, w.derivative);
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
    const float focal_x = float(k.fx), focal_y = float(k.fy), skew = float(k.skew), cx = float(k.cx), cy = float(k.cy);
    const float u_limit = float(live.width) - 1.0f, v_limit = float(live.height) - 1.0f;
    const float* image = live.pixels.data();
    const std::size_t stride = live.width;
    std::size_t count = 0;
    for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3f q = r * key.points[i] + p;
        if (q.z() <= 1e-6f) continue;
        const float inv_z = 1.0f / q.z();
        const float u = focal_x * q.x() * inv_z + skew * q.y() * inv_z + cx;
        const float v = focal_y * q.y() * inv_z + cy;
        if (!(u >= 0.0f && v >= 0.0f && u < u_limit && v < v_limit)) continue;
        const auto x0 = std::size_t(u), y0 = std::size_t(v);
        const float fx = u - float(x0), fy = v - float(y0);
        const float* row = image + y0 * stride + x0;
        const float i00 = row[0], i10 = row[1], i01 = row[stride], i11 = row[stride + 1];
        const float intensity = (1 - fy) * ((1 - fx) * i00 + fx * i10) + fy * ((1 - fx) * i01 + fx * i11);
        const float du = (1 - fy) * (i10 - i00) + fy * (i11 - i01);
        const float dv = (1 - fx) * (i01 - i00) + fx * (i11 - i10);
        const float du_dx = focal_x * inv_z, du_dy = skew * inv_z, du_dz = -(focal_x * q.x() + skew * q.y()) * inv_z * inv_z;
        const float dv_dy = focal_y * inv_z, dv_dz = -focal_y * q.y() * inv_z * inv_z;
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

Quad load_quad(const float* p) {
    Quad q;
    std::memcpy(&q, p, sizeof q);
    return q;
}

float sum_of(Quad q) { return (q[0] + q[1]) + (q[2] + q[3]); }

// Rows to columns: out[l] = {in[0][l], in[1][l], in[2][l], in[3][l]}.
void transpose(const Quad in[4], Quad out[4]) {
    const Quad t0 = __builtin_shufflevector(in[0], in[1], 0, 4, 1, 5), t1 = __builtin_shufflevector(in[2], in[3], 0, 4, 1, 5);
    const Quad t2 = __builtin_shufflevector(in[0], in[1], 2, 6, 3, 7), t3 = __builtin_shufflevector(in[2], in[3], 2, 6, 3, 7);
    out[0] = __builtin_shufflevector(t0, t1, 0, 1, 4, 5);
    out[1] = __builtin_shufflevector(t0, t1, 2, 3, 6, 7);
    out[2] = __builtin_shufflevector(t2, t3, 0, 1, 4, 5);
    out[3] = __builtin_shufflevector(t2, t3, 2, 3, 6, 7);
}

// weights_of() for four values: row c of `weight` holds the c-th weight of each of the four.
struct WeightQuads {
    Ints first_bin;
    Quad weight[4], derivative[4];
};

[[gnu::always_inline]] inline WeightQuads weight_quads(Quad value, int bins) {
    const float scale = float(bins - 3);
    value = value < 0.0f ? Quad{} : value;
    value = value > 1.0f ? Quad{} + 1.0f : value;
    const Quad c = value * scale + 1.0f;
    Ints whole = __builtin_convertvector(c, Ints);
    whole = whole < bins - 3 ? whole : Ints{} + (bins - 3);
    WeightQuads w;
    w.first_bin = whole - 1;
    spline_polynomials(c - __builtin_convertvector(whole, Quad), scale, w.weight, w.derivative);
    return w;
}

// Four key points at a time into the live image, sampled bilinearly there.
class LiveQuads {
public:
    struct Sample {
        Ints inside;             // −1 where the point lands where bilinear sampling can reach, else 0
        Quad intensity, du, dv;  // du, dv: the exact derivative of the bilinear interpolant
        Quad x, y, z, inv_z;     // the points in the live camera's frame
    };

    LiveQuads(const GreyImage& live, const PinholeIntrinsics& k, const Eigen::Isometry3d& t)
        : r_(t.linear().cast<float>()), p_(t.translation().cast<float>()), fx_(float(k.fx)), fy_(float(k.fy)), skew_(float(k.skew)),
          cx_(float(k.cx)), cy_(float(k.cy)), u_limit_(float(live.width) - 1.0f), v_limit_(float(live.height) - 1.0f),
          image_(live.pixels.data()), stride_(static_cast<std::int32_t>(live.width)) {}

    void sample(const KeyQuads& key, std::size_t i, Sample& s) const {
        const Quad px = load_quad(key.x.data() + i), py = load_quad(key.y.data() + i), pz = load_quad(key.z.data() + i);
        s.x = r_(0, 0) * px + r_(0, 1) * py + r_(0, 2) * pz + p_.x();
        s.y = r_(1, 0) * px + r_(1, 1) * py + r_(1, 2) * pz + p_.y();
        s.z = r_(2, 0) * px + r_(2, 1) * py + r_(2, 2) * pz + p_.z();
        const Ints in_front = s.z > 1e-6f;
        s.inv_z = 1.0f / (in_front ? s.z : Quad{} + 1.0f);
        Quad u = fx_ * s.x * s.inv_z + skew_ * s.y * s.inv_z + cx_;
        Quad v = fy_ * s.y * s.inv_z + cy_;
        // Bilinear needs the pixel and its right/lower neighbours; points elsewhere sample (0, 0).
        s.inside = in_front & (u >= 0.0f) & (v >= 0.0f) & (u < u_limit_) & (v < v_limit_);
        u = s.inside ? u : Quad{};
        v = s.inside ? v : Quad{};
        const Ints x0 = __builtin_convertvector(u, Ints), y0 = __builtin_convertvector(v, Ints);
        const Quad fx = u - __builtin_convertvector(x0, Quad), fy = v - __builtin_convertvector(y0, Quad);
        const Ints at = y0 * stride_ + x0;
        Quad i00, i10, i01, i11;
        for (int l = 0; l < 4; ++l) {
            const float* pixel = image_ + at[l];
            i00[l] = pixel[0], i10[l] = pixel[1], i01[l] = pixel[stride_], i11[l] = pixel[stride_ + 1];
        }
        s.intensity = (1 - fy) * ((1 - fx) * i00 + fx * i10) + fy * ((1 - fx) * i01 + fx * i11);
        s.du = (1 - fy) * (i10 - i00) + fy * (i11 - i01);
        s.dv = (1 - fx) * (i01 - i00) + fx * (i11 - i10);
    }

    // ∂l/∂ξ of four points seen (from `k` on), ξ = [ρ; φ]: their image derivatives carried
    // through the projection to the pose.
    void gradient(const SeenPoints& seen, std::size_t k, Quad out[6]) const {
        const Quad x = load_quad(seen.x.data() + k), y = load_quad(seen.y.data() + k), z = load_quad(seen.z.data() + k);
        const Quad inv_z = load_quad(seen.inv_z.data() + k), du = load_quad(seen.du.data() + k), dv = load_quad(seen.dv.data() + k);
        const Quad inv_z2 = inv_z * inv_z;
        const Quad dx = du * (fx_ * inv_z);
        const Quad dy = du * (skew_ * inv_z) + dv * (fy_ * inv_z);
        const Quad dz = du * (-(fx_ * x + skew_ * y) * inv_z2) + dv * (-fy_ * y * inv_z2);
        out[0] = dx, out[1] = dy, out[2] = dz;
        out[3] = y * dz - z * dy;  // q × ∂l/∂q
        out[4] = z * dx - x * dz;
        out[5] = x * dy - y * dx;
    }

private:
    Eigen::Matrix3f r_;
    Eigen::Vector3f p_;
    float fx_, fy_, skew_, cx_, cy_, u_limit_, v_limit_;
    const float* image_;
    std::int32_t stride_;
};

// Block tables taken in turn by successive points: neighbouring points of a smooth image add to
// the same block, and a block's next read would otherwise wait on the store just before it.
constexpr std::size_t kCopies = 2;

// The key points are cut into this many shares whatever the number of threads, each share summed
// on its own and the shares added in order: the same frames give the same poses to the last bit
// on any machine (a study's jobs on a cluster equal its run on a laptop).
constexpr std::size_t kShares = 16;

// A share of the key points: [begin, end) on a multiple of four.
std::pair<std::size_t, std::size_t> share_range(std::size_t padded, std::size_t index, std::size_t shares) {
    const std::size_t quads = padded / 4;
    return {quads * index / shares * 4, quads * (index + 1) / shares * 4};
}

// Pass 1 over one share of the key points: the joint histogram, as one 4 × 4 block of
// spline products a point at its support's first bins; with `keep`, what pass 2 needs of each.
void count_pass(const KeyQuads& key, const LiveQuads& live, int bins, std::size_t shares, bool keep, Share& share) {
    const auto [begin, end] = share_range(key.x.size(), share.index, shares);
    const std::size_t firsts = std::size_t(bins - 3);
    share.blocks.assign(kCopies * firsts * firsts, Block{});
    if (keep) share.seen.reserve(end - begin);
    SeenPoints& seen = share.seen;
    std::size_t count = 0;
    LiveQuads::Sample s;
    for (std::size_t i = begin; i < end; i += 4) {
        live.sample(key, i, s);
        if (!(s.inside[0] | s.inside[1] | s.inside[2] | s.inside[3])) continue;
        const WeightQuads w = weight_quads(s.intensity, bins);
        Quad live_weight[4];
        transpose(w.weight, live_weight);
        for (int l = 0; l < 4; ++l) {
            if (!s.inside[l]) continue;
            const std::size_t point = i + std::size_t(l);
            const Quad& reference_weight = key.weight[point];
            Block& block = share.blocks[(count % kCopies) * firsts * firsts + key.first[point] * firsts + std::size_t(w.first_bin[l])];
            for (int a = 0; a < 4; ++a) block.row[a] += reference_weight[a] * live_weight[l];
            if (keep) {
                seen.index[count] = static_cast<std::uint32_t>(point);
                seen.intensity[count] = s.intensity[l], seen.du[count] = s.du[l], seen.dv[count] = s.dv[l];
                seen.x[count] = s.x[l], seen.y[count] = s.y[l], seen.z[count] = s.z[l], seen.inv_z[count] = s.inv_z[l];
            }
            ++count;
        }
    }
    share.count = count;
}

// Pass 2, four seen points at a time: each point's weight on NID's gradient, Σ C[bin] · w_ref ·
// w'_live over its 4 × 4 support, times its intensity's derivative with respect to the pose.
void gradient_pass(const KeyQuads& key, const LiveQuads& live, const std::vector<float>& coefficients, int bins, Share& share) {
    const SeenPoints& seen = share.seen;
    Quad sums[6] = {};
    for (std::size_t k = 0; k < share.count; k += 4) {
        const WeightQuads w = weight_quads(load_quad(seen.intensity.data() + k), bins);
        Quad slope[4];
        transpose(w.derivative, slope);
        Quad weight{};
        for (std::size_t l = 0; l < 4 && k + l < share.count; ++l) {
            const std::uint32_t point = seen.index[k + l];
            const Quad& reference_weight = key.weight[point];
            const float* row = coefficients.data() + key.first[point] * std::size_t(bins) + std::size_t(w.first_bin[l]);
            Quad sum{};
            for (int a = 0; a < 4; ++a, row += bins) sum += reference_weight[a] * load_quad(row);
            weight[l] = sum_of(sum * slope[l]);
        }
        Quad gradient[6];
        live.gradient(seen, k, gradient);
        for (int j = 0; j < 6; ++j) sums[j] += weight * gradient[j];
    }
    for (int j = 0; j < 6; ++j) share.gradient[j] = sum_of(sums[j]);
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
    : bins_(bins), threads_(threads > 0 ? threads : int(usable_cores())) {
    if (bins < 4 || bins > 64) throw std::invalid_argument("NID bins must be in 4..64");
    shares_.resize(kShares);
    for (std::size_t t = 0; t < shares_.size(); ++t) shares_[t].index = t;
    quads_ = std::make_unique<KeyQuads>();
    team_ = std::make_unique<WorkerTeam>(std::min<std::size_t>(std::size_t(threads_), kShares));
}

NidNative::~NidNative() = default;

NidHistograms NidNative::histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key) {
    if (live_.pixels.empty()) throw std::logic_error("NidNative::histograms needs a live image first");
    return nid_histograms_native(key_, live_, intrinsics, live_from_key, bins_, threads_);
}

void NidNative::set_key_frame(const KeyFramePoints& key) {
    if (key.points.size() != key.intensities.size()) throw std::invalid_argument("key frame points and intensities differ in count");
    key_ = key;
    const std::size_t n = key.points.size(), padded = (n + 3) / 4 * 4;
    KeyQuads& q = *quads_;
    q.x.assign(padded, 0.0f);
    q.y.assign(padded, 0.0f);
    q.z.assign(padded, 0.0f);  // z = 0: the padding is behind every camera
    q.first.assign(padded, 0);
    q.weight.assign(padded, Quad{});
    for (std::size_t i = 0; i < n; ++i) {
        q.x[i] = key.points[i].x(), q.y[i] = key.points[i].y(), q.z[i] = key.points[i].z();
        const Weights w = weights_of(key.intensities[i], bins_);
        q.first[i] = static_cast<std::uint8_t>(w.first_bin);
        q.weight[i] = load_quad(w.weight);
    }
}

NidValue NidNative::evaluate(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key, bool with_gradient) {
    if (live_.pixels.empty()) throw std::logic_error("NidNative::evaluate needs a live image first");
    const LiveQuads live(live_, intrinsics, live_from_key);
    const auto in_parallel = [&](const auto& pass) {
        team_->run([&](std::size_t member) {
            for (std::size_t k = member; k < shares_.size(); k += team_->size()) pass(shares_[k]);
        });
    };
    in_parallel([&](Share& share) { count_pass(*quads_, live, bins_, shares_.size(), with_gradient, share); });
    NidHistograms joint(bins_);
    const std::size_t firsts = std::size_t(bins_ - 3);
    for (const Share& share : shares_) {
        joint.count += double(share.count);
        for (std::size_t b = 0; b < share.blocks.size(); ++b) {
            const std::size_t first = b % (firsts * firsts), r = first / firsts, l = first % firsts;
            for (std::size_t a = 0; a < 4; ++a)
                for (std::size_t c = 0; c < 4; ++c) joint.joint[(r + a) * std::size_t(bins_) + l + c] += share.blocks[b].row[a][c];
        }
    }
    NidValue value = nid_from_histograms(joint);  // its derivative histograms are zero: so is its gradient
    if (!with_gradient || value.joint_entropy <= 0) return value;
    const std::vector<double> exact = nid_gradient_coefficients(joint, value);
    std::vector<float> coefficients(exact.size() + 3, 0.0f);  // + 3: the last row's quad may reach past the table
    std::copy(exact.begin(), exact.end(), coefficients.begin());
    in_parallel([&](Share& share) { gradient_pass(*quads_, live, coefficients, bins_, share); });
    for (const Share& share : shares_)
        for (int k = 0; k < 6; ++k) value.gradient[k] += share.gradient[k];
    return value;
}

}  // namespace a4d
