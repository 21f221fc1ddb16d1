#include "attention4d/localization/nid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <opencv2/imgproc.hpp>

namespace a4d {

NidHistograms::NidHistograms(int b)
    : bins(b), joint(std::size_t(b) * b, 0.0), derivative(6 * std::size_t(b) * b, 0.0) {}

SplineWeights spline_weights(double value, int bins) {
    // Bin coordinate in [1, bins − 2], so the four bins of the support stay inside [0, bins − 1].
    const double scale = bins - 3;
    const double c = std::clamp(value, 0.0, 1.0) * scale + 1.0;
    double whole = std::floor(c);
    if (whole > bins - 3) whole = bins - 3;  // value 1 exactly: the last full support
    const double f = c - whole;
    SplineWeights w;
    w.first_bin = static_cast<int>(whole) - 1;
    const double g = 1.0 - f;
    w.weight[0] = g * g * g / 6.0;
    w.weight[1] = (3.0 * f * f * f - 6.0 * f * f + 4.0) / 6.0;
    w.weight[2] = (-3.0 * f * f * f + 3.0 * f * f + 3.0 * f + 1.0) / 6.0;
    w.weight[3] = f * f * f / 6.0;
    // d/dvalue = d/df · scale
    w.derivative[0] = -0.5 * g * g * scale;
    w.derivative[1] = (1.5 * f * f - 2.0 * f) * scale;
    w.derivative[2] = (-1.5 * f * f + f + 0.5) * scale;
    w.derivative[3] = 0.5 * f * f * scale;
    return w;
}

namespace {
constexpr int kEqualizationLevels = 4096;

// Level → equalized value: the midpoint of the level's share of the cumulative histogram.
std::vector<float> equalization_table(const std::vector<float>& values) {
    std::vector<double> counts(kEqualizationLevels, 0.0);
    for (float v : values) counts[static_cast<std::size_t>(std::clamp(v, 0.0f, 1.0f) * (kEqualizationLevels - 1) + 0.5f)] += 1;
    std::vector<float> table(kEqualizationLevels, 0.0f);
    double below = 0;
    const double n = std::max<double>(1, values.size());
    for (int level = 0; level < kEqualizationLevels; ++level) {
        table[level] = static_cast<float>((below + 0.5 * counts[level]) / n);
        below += counts[level];
    }
    return table;
}

void remap_levels(std::vector<float>& values, const std::vector<float>& table) {
    for (float& v : values) v = table[static_cast<std::size_t>(std::clamp(v, 0.0f, 1.0f) * (kEqualizationLevels - 1) + 0.5f)];
}
}  // namespace

GreyImage gaussian_blur(const GreyImage& image, double sigma) {
    if (sigma <= 0) return image;
    GreyImage out = image;
    const cv::Mat source(static_cast<int>(image.height), static_cast<int>(image.width), CV_32FC1, const_cast<float*>(image.pixels.data()));
    cv::Mat destination(static_cast<int>(out.height), static_cast<int>(out.width), CV_32FC1, out.pixels.data());
    // Wide blurs are done on a smaller image (the result is smooth at that scale anyway):
    // σ = 32 px at 320×240 costs ~39 ms as a full-size separable filter, well under 1 ms this way.
    const int factor = std::max(1, static_cast<int>(sigma / 4.0));
    if (factor == 1) {
        cv::GaussianBlur(source, destination, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
        return out;
    }
    cv::Mat small, blurred;
    cv::resize(source, small, cv::Size(std::max(1, source.cols / factor), std::max(1, source.rows / factor)), 0, 0, cv::INTER_AREA);
    cv::GaussianBlur(small, blurred, cv::Size(0, 0), sigma / factor, sigma / factor, cv::BORDER_REPLICATE);
    cv::resize(blurred, destination, destination.size(), 0, 0, cv::INTER_LINEAR);
    return out;
}

GreyImage normalize_illumination(const GreyImage& image, double sigma) {
    if (sigma <= 0) return image;
    const GreyImage local = gaussian_blur(image, sigma);
    GreyImage out = image;
    for (std::size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = 0.25f * image.pixels[i] / (local.pixels[i] + 0.02f);
    for (float& p : out.pixels) p = std::clamp(p, 0.0f, 1.0f);
    return out;
}

GreyImage equalized(const GreyImage& image) {
    GreyImage out = image;
    remap_levels(out.pixels, equalization_table(image.pixels));
    return out;
}

void equalize(KeyFramePoints& key) { remap_levels(key.intensities, equalization_table(key.intensities)); }

NidValue nid_from_histograms(const NidHistograms& h) {
    NidValue out;
    out.count = h.count;
    if (h.count <= 0) return out;
    const int b = h.bins;
    const double inv = 1.0 / h.count;
    std::vector<double> p_ref(b, 0.0), p_live(b, 0.0);
    std::vector<double> dp_live(6 * std::size_t(b), 0.0);
    double joint_entropy = 0;
    Vector6d d_joint = Vector6d::Zero();
    for (int r = 0; r < b; ++r) {
        for (int l = 0; l < b; ++l) {
            const std::size_t i = std::size_t(r) * b + l;
            const double p = h.joint[i] * inv;
            p_ref[r] += p;
            p_live[l] += p;
            for (int k = 0; k < 6; ++k) dp_live[std::size_t(k) * b + l] += h.derivative[k * std::size_t(b) * b + i] * inv;
            if (p <= 0) continue;
            const double log_p = std::log(p);
            joint_entropy -= p * log_p;
            for (int k = 0; k < 6; ++k) d_joint[k] -= (1.0 + log_p) * h.derivative[k * std::size_t(b) * b + i] * inv;
        }
    }
    double ref_entropy = 0, live_entropy = 0;
    Vector6d d_live = Vector6d::Zero();
    for (int i = 0; i < b; ++i) {
        if (p_ref[i] > 0) ref_entropy -= p_ref[i] * std::log(p_ref[i]);
        if (p_live[i] > 0) {
            const double log_p = std::log(p_live[i]);
            live_entropy -= p_live[i] * log_p;
            for (int k = 0; k < 6; ++k) d_live[k] -= (1.0 + log_p) * dp_live[std::size_t(k) * b + i];
        }
    }
    out.joint_entropy = joint_entropy;
    out.reference_entropy = ref_entropy;
    out.live_entropy = live_entropy;
    out.mutual_information = ref_entropy + live_entropy - joint_entropy;
    if (joint_entropy <= 0) return out;  // a single bin: nothing to compare
    out.nid = 2.0 - (ref_entropy + live_entropy) / joint_entropy;
    // NID = 2 − (H_r + H_l)/H; H_r does not depend on the pose.
    out.gradient = -(d_live * joint_entropy - (ref_entropy + live_entropy) * d_joint) / (joint_entropy * joint_entropy);
    return out;
}

std::vector<double> nid_gradient_coefficients(const NidHistograms& h, const NidValue& value) {
    const int b = h.bins;
    std::vector<double> c(std::size_t(b) * b, 0.0);
    const double joint = value.joint_entropy;
    if (h.count <= 0 || joint <= 0) return c;  // nid_from_histograms' gradient is zero there too
    // From nid_from_histograms: gradient = (H · Σ (1 + log p_l) ∂p_l − (H_r + H_l) · Σ (1 + log p) ∂p) / H²,
    // where ∂p = derivative / count and ∂p_l sums the live bin's column.
    const double inv = 1.0 / h.count;
    const double marginals = value.reference_entropy + value.live_entropy;
    std::vector<double> live_term(b, 0.0);
    for (int l = 0; l < b; ++l) {
        double p_live = 0;
        for (int r = 0; r < b; ++r) p_live += h.joint[std::size_t(r) * b + l] * inv;
        if (p_live > 0) live_term[l] = joint * (1.0 + std::log(p_live));
    }
    const double scale = inv / (joint * joint);
    for (int r = 0; r < b; ++r) {
        for (int l = 0; l < b; ++l) {
            const std::size_t i = std::size_t(r) * b + l;
            const double p = h.joint[i] * inv;
            const double joint_term = p > 0 ? marginals * (1.0 + std::log(p)) : 0.0;
            c[i] = (live_term[l] - joint_term) * scale;
        }
    }
    return c;
}

namespace {

void accumulate_range(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& k,
                      const Eigen::Isometry3d& t, std::size_t begin, std::size_t end, NidHistograms& h) {
    const int b = h.bins;
    const Eigen::Matrix3d r = t.linear();
    const Eigen::Vector3d p = t.translation();
    for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3d q = r * key.points[i].cast<double>() + p;
        if (q.z() <= 1e-6) continue;
        const double inv_z = 1.0 / q.z();
        const double u = k.fx * q.x() * inv_z + k.skew * q.y() * inv_z + k.cx;
        const double v = k.fy * q.y() * inv_z + k.cy;
        // Bilinear needs the pixel and its right/lower neighbours.
        if (!(u >= 0.0 && v >= 0.0 && u < live.width - 1.0 && v < live.height - 1.0)) continue;
        const auto x0 = static_cast<std::uint32_t>(u), y0 = static_cast<std::uint32_t>(v);
        const double fx = u - x0, fy = v - y0;
        const double i00 = live.at(x0, y0), i10 = live.at(x0 + 1, y0), i01 = live.at(x0, y0 + 1), i11 = live.at(x0 + 1, y0 + 1);
        const double intensity = (1 - fy) * ((1 - fx) * i00 + fx * i10) + fy * ((1 - fx) * i01 + fx * i11);
        // The exact derivative of the bilinear interpolant.
        const double du = (1 - fy) * (i10 - i00) + fy * (i11 - i01);
        const double dv = (1 - fx) * (i01 - i00) + fx * (i11 - i10);
        // ∂(u, v)/∂q and ∂q/∂ξ = [I, −[q]×]  →  ∂l/∂ξ.
        const double du_dx = k.fx * inv_z, du_dy = k.skew * inv_z, du_dz = -(k.fx * q.x() + k.skew * q.y()) * inv_z * inv_z;
        const double dv_dy = k.fy * inv_z, dv_dz = -k.fy * q.y() * inv_z * inv_z;
        const Eigen::Vector3d dl_dq(du * du_dx, du * du_dy + dv * dv_dy, du * du_dz + dv * dv_dz);
        Vector6d dl_dxi;
        dl_dxi.head<3>() = dl_dq;
        dl_dxi.tail<3>() = q.cross(dl_dq);  // dl/dφ = −dl_dqᵀ [q]× = (q × dl_dq)ᵀ

        const SplineWeights wr = spline_weights(key.intensities[i], b);
        const SplineWeights wl = spline_weights(intensity, b);
        h.count += 1;
        for (int a = 0; a < 4; ++a) {
            const std::size_t row = std::size_t(wr.first_bin + a) * b;
            for (int c = 0; c < 4; ++c) {
                const std::size_t bin = row + wl.first_bin + c;
                h.joint[bin] += wr.weight[a] * wl.weight[c];
                const double d = wr.weight[a] * wl.derivative[c];
                for (int j = 0; j < 6; ++j) h.derivative[j * std::size_t(b) * b + bin] += d * dl_dxi[j];
            }
        }
    }
}

}  // namespace

NidHistograms nid_histograms_cpu(const KeyFramePoints& key, const GreyImage& live, const PinholeIntrinsics& intrinsics,
                                 const Eigen::Isometry3d& live_from_key, int bins, int threads) {
    if (bins < 4 || bins > 64) throw std::invalid_argument("NID bins must be in 4..64");
    if (key.points.size() != key.intensities.size()) throw std::invalid_argument("key frame points and intensities differ in count");
    threads = std::max(1, threads);
    std::vector<NidHistograms> partial(static_cast<std::size_t>(threads), NidHistograms(bins));
    std::vector<std::thread> workers;
    const std::size_t n = key.points.size();
    for (int t = 0; t < threads; ++t) {
        const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
        workers.emplace_back([&, t, begin, end] {
            accumulate_range(key, live, intrinsics, live_from_key, begin, end, partial[static_cast<std::size_t>(t)]);
        });
    }
    for (auto& w : workers) w.join();
    NidHistograms total(bins);
    for (const auto& p : partial) {
        total.count += p.count;
        for (std::size_t i = 0; i < total.joint.size(); ++i) total.joint[i] += p.joint[i];
        for (std::size_t i = 0; i < total.derivative.size(); ++i) total.derivative[i] += p.derivative[i];
    }
    return total;
}

}  // namespace a4d
