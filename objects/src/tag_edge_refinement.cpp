#include "attention4d/objects/tag_edge_refinement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

// Bilinear sample at pixel-centre coordinates; false outside the image.
bool sample(const cv::Mat& image, double x, double y, double& value) {
    if (!(x >= 0 && y >= 0 && x <= image.cols - 1.0 && y <= image.rows - 1.0)) return false;
    const int x0 = std::min(static_cast<int>(x), image.cols - 2), y0 = std::min(static_cast<int>(y), image.rows - 2);
    const double fx = x - x0, fy = y - y0;
    const float* r0 = image.ptr<float>(y0);
    const float* r1 = image.ptr<float>(y0 + 1);
    value = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
    return true;
}

struct Line {
    Eigen::Vector2d point, direction;  // direction unit length
};

// Profiles across one outer edge of the black border, from `a` to `b` with `outward` pointing
// into the white margin: along its middle (clear of the corners), `reach` pixels to each side.
// s: signed distance outward from the line a–b; t ∈ [−1, 1] along it.
struct EdgeProfiles {
    struct Sample {
        double s, t, value;
    };
    Eigen::Vector2d a, b, outward;
    double from = 0, to = 0, length = 0;  // the sampled stretch, distances from a
    std::vector<Sample> samples;
};

bool take_profiles(const cv::Mat& linear, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& outward, double reach,
                   double margin_fraction, EdgeProfiles& out) {
    out = EdgeProfiles{};
    out.a = a, out.b = b, out.outward = outward;
    out.length = (b - a).norm();
    const Eigen::Vector2d along = (b - a) / out.length;
    out.from = margin_fraction * out.length, out.to = (1 - margin_fraction) * out.length;
    // A pixel apart along, a quarter pixel across; at most 40 × 49 a side, so that a tag close up
    // costs no more than one at a few metres.
    const int rows = std::clamp(static_cast<int>(std::floor(out.to - out.from)) + 1, 6, 40);
    const int columns = std::min(static_cast<int>(std::ceil(2 * reach / 0.25)) + 1, 49);
    for (int r = 0; r < rows; ++r) {
        const double d = out.from + (out.to - out.from) * r / (rows - 1);
        const double t = 2 * (d / out.length) - 1;
        const Eigen::Vector2d base = a + d * along;
        for (int c = 0; c < columns; ++c) {
            const double s = -reach + 2 * reach * c / (columns - 1);
            const Eigen::Vector2d p = base + s * outward;
            double value = 0;
            // A tag cut by the image's edge keeps its detector corners.
            if (!sample(linear, p.x(), p.y(), value)) return false;
            out.samples.push_back({s, t, value});
        }
    }
    return true;
}

// The four edges' profiles fitted together with one blurred step each,
//   I(s, t) = dark + (light − dark) · Φ((s − e0 − e1·t) / σ),
// whose centre e0 + e1·t moves linearly along the edge; the dark and light levels (ink and paper
// under one light) are shared by the four. Motion blurs the edges across it and leaves those
// along it sharp: their clean plateaus pin the levels for the blurred ones, whose plateaus the
// neighbouring data cells and the background reach into. Levenberg–Marquardt.
// Parameters: dark, light, then e0, e1, log σ per edge.
using StepParameters = Eigen::Matrix<double, 14, 1>;

// The standard normal's CDF Φ(u) and density φ(u) from one exponential: erfc by Abramowitz &
// Stegun 7.1.26 (absolute error below 1.5e-7, far under 8-bit noise), whose exp(−x²) at
// x = |u|/√2 is the density's too. std::erfc and std::exp per sample were most of a tag's fit.
void normal_cdf_and_pdf(double u, double& cdf, double& pdf) {
    constexpr double kInvSqrt2 = 0.70710678118654752440, kInvSqrt2Pi = 0.39894228040143267794;
    const double x = std::abs(u) * kInvSqrt2;
    const double t = 1.0 / (1.0 + 0.3275911 * x);
    const double gauss = std::exp(-x * x);
    const double tail = 0.5 * t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429)))) * gauss;
    cdf = u >= 0 ? 1.0 - tail : tail;
    pdf = kInvSqrt2Pi * gauss;
}

using StepHessian = Eigen::Matrix<double, 14, 14>;

// The cost Σ r² at q, with the Gauss–Newton normal equations there (h = JᵀJ, g = Jᵀr): what
// the next step needs is what deciding on this one computed, so a step taken costs one pass.
double linearize(const std::array<EdgeProfiles, 4>& edges, const StepParameters& q, StepHessian& h, StepParameters& g) {
    h.setZero();
    g.setZero();
    double sum = 0;
    const double step = q[1] - q[0];
    for (std::size_t i = 0; i < 4; ++i) {
        const std::size_t o = 2 + 3 * i;
        const double e0 = q[o], e1 = q[o + 1], sigma = std::exp(q[o + 2]);
        // JᵀJ's upper triangle, row by row (15 of its 25 entries), and Jᵀr, of this edge.
        double hi[15] = {}, gi[5] = {};
        for (const EdgeProfiles::Sample& k : edges[i].samples) {
            const double u = (k.s - e0 - e1 * k.t) / sigma;
            double cdf, pdf;
            normal_cdf_and_pdf(u, cdf, pdf);
            const double r = q[0] + step * cdf - k.value;
            sum += r * r;
            const double j[5] = {1 - cdf, cdf, -step * pdf / sigma, -step * pdf * k.t / sigma, -step * pdf * u};
            for (int a = 0, at = 0; a < 5; ++a) {
                gi[a] += j[a] * r;
                for (int b = a; b < 5; ++b) hi[at++] += j[a] * j[b];
            }
        }
        // Levels are shared (rows 0–1), the rest is this edge's (rows o…o+2).
        const std::array<Eigen::Index, 5> rows = {0, 1, Eigen::Index(o), Eigen::Index(o + 1), Eigen::Index(o + 2)};
        for (int a = 0, at = 0; a < 5; ++a) {
            g[rows[a]] += gi[a];
            for (int b = a; b < 5; ++b, ++at) {
                h(rows[a], rows[b]) += hi[at];
                if (b != a) h(rows[b], rows[a]) += hi[at];
            }
        }
    }
    return sum;
}

bool fit_steps(const std::array<EdgeProfiles, 4>& edges, double reach, StepParameters& p) {
    double dark = 0, light = 0;
    int n_dark = 0, n_light = 0;
    for (const EdgeProfiles& edge : edges) {
        for (const EdgeProfiles::Sample& k : edge.samples) {
            if (k.s < -0.5 * reach) dark += k.value, ++n_dark;
            if (k.s > 0.5 * reach) light += k.value, ++n_light;
        }
    }
    dark /= std::max(n_dark, 1);
    light /= std::max(n_light, 1);
    if (!(light - dark > 0.02)) return false;  // no step to fit
    p.setZero();
    p[0] = dark, p[1] = light;
    for (std::size_t i = 0; i < 4; ++i) p[4 + 3 * i] = std::log(0.8);
    StepHessian h, next_h;
    StepParameters g, next_g;
    double current = linearize(edges, p, h, g);
    double lambda = 1e-3;
    for (int iteration = 0; iteration < 40; ++iteration) {
        bool improved = false;
        for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
            StepHessian damped = h;
            damped.diagonal() *= 1 + lambda;
            damped.diagonal().array() += 1e-12;
            const StepParameters next = p - damped.ldlt().solve(g);
            const double next_cost = next.allFinite() ? linearize(edges, next, next_h, next_g) : current + 1;
            if (next_cost < current) {
                const double gain = current - next_cost;
                p = next;
                h = next_h, g = next_g;
                current = next_cost;
                lambda = std::max(lambda / 4, 1e-9);
                improved = true;
                if (gain < 1e-12 * (1 + current)) iteration = 1000;
            } else {
                lambda *= 8;
            }
        }
        if (!improved) break;
    }
    // A fit that left its window or lost its step is no edge.
    if (!(p[1] - p[0] > 0.02)) return false;
    for (std::size_t i = 0; i < 4; ++i)
        if (std::abs(p[2 + 3 * i]) + std::abs(p[3 + 3 * i]) > 0.5 * reach || !(std::exp(p[4 + 3 * i]) < reach)) return false;
    return true;
}

// Edge i's fitted line.
Line fitted_line(const EdgeProfiles& edge, const StepParameters& p, std::size_t i) {
    const Eigen::Vector2d along = (edge.b - edge.a) / edge.length;
    const double e0 = p[2 + 3 * i], e1 = p[3 + 3 * i];
    const double t_from = 2 * (edge.from / edge.length) - 1, t_to = 2 * (edge.to / edge.length) - 1;
    const Eigen::Vector2d p0 = edge.a + edge.from * along + (e0 + e1 * t_from) * edge.outward;
    const Eigen::Vector2d p1 = edge.a + edge.to * along + (e0 + e1 * t_to) * edge.outward;
    return {p0, (p1 - p0).normalized()};
}

bool intersect(const Line& l, const Line& m, Eigen::Vector2d& out) {
    const double det = l.direction.x() * m.direction.y() - l.direction.y() * m.direction.x();
    if (std::abs(det) < 1e-6) return false;
    const Eigen::Vector2d d = m.point - l.point;
    const double k = (d.x() * m.direction.y() - d.y() * m.direction.x()) / det;
    out = l.point + k * l.direction;
    return true;
}

}  // namespace

EdgeRefinementResult refine_tag_edges(const cv::Mat& linear, int border_cells, TagDetection& detection) {
    EdgeRefinementResult result;
    if (linear.type() != CV_32FC1) throw Error("tag edge refinement: needs a linear-light float image (linear_light)");
    const std::array<Eigen::Vector2d, 4> corners = detection.corners;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& c : corners) centre += c / 4;
    // A cell across each edge: the tag's width perpendicular to it (from the opposite edge's
    // midpoint), over its cells. The narrowest sets the profiles' reach; a tag seen at a grazing
    // angle is narrow across its long sides however long they are.
    double narrowest = 1e300;
    for (std::size_t i = 0; i < 4; ++i) {
        const Eigen::Vector2d a = corners[i], b = corners[(i + 1) % 4];
        const Eigen::Vector2d opposite = 0.5 * (corners[(i + 2) % 4] + corners[(i + 3) % 4]);
        const Eigen::Vector2d normal = Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();
        narrowest = std::min(narrowest, std::abs((opposite - a).dot(normal)));
    }
    const double cell = narrowest / border_cells;
    if (!(cell >= 2.0)) return result;
    // Along an edge: clear of the corners by a cell, where the other edges' blur begins.
    const double margin_fraction = 1.0 / border_cells;
    std::array<Eigen::Vector2d, 4> a, b, outward;
    for (std::size_t i = 0; i < 4; ++i) {
        a[i] = corners[i], b[i] = corners[(i + 1) % 4];
        outward[i] = Eigen::Vector2d(b[i].y() - a[i].y(), a[i].x() - b[i].x()).normalized();
        if (outward[i].dot(0.5 * (a[i] + b[i]) - centre) < 0) outward[i] = -outward[i];
    }
    // Fits the steps across profiles `reach` to each side of the current lines; moves the lines.
    std::array<Line, 4> lines;
    StepParameters fit;
    const auto fit_pass = [&](double reach) {
        std::array<EdgeProfiles, 4> edges;
        for (std::size_t i = 0; i < 4; ++i)
            if (!take_profiles(linear, a[i], b[i], outward[i], reach, margin_fraction, edges[i])) return false;
        StepParameters p;
        if (!fit_steps(edges, reach, p)) return false;
        fit = p;
        for (std::size_t i = 0; i < 4; ++i) {
            lines[i] = fitted_line(edges[i], fit, i);
            // The fitted line's points where the old ends' normals meet it: the next pass's ends.
            const auto onto = [&](const Eigen::Vector2d& q) {
                return Eigen::Vector2d(lines[i].point + (q - lines[i].point).dot(lines[i].direction) * lines[i].direction);
            };
            a[i] = onto(a[i]);
            b[i] = onto(b[i]);
        }
        return true;
    };
    const auto widest_blur = [&] {
        double widest = 0;
        for (Eigen::Index i = 0; i < 4; ++i) widest = std::max(widest, std::exp(fit[4 + 3 * i]));
        return widest;
    };
    // First across the whole black border and white margin, a cell each side: the edge found
    // within a fraction of a pixel. Then centred on it and narrower — the neighbouring data cells
    // inside and the background beyond the margin, smeared towards the edge by the blur, pull
    // a wide window's fit — but wide enough for the blur's own ramp (2.2 σ of the widest edge).
    if (!fit_pass(cell)) return result;
    const double narrow = std::clamp(2.2 * widest_blur(), 0.6 * cell, cell);
    const std::array<Line, 4> wide_lines = lines;
    const StepParameters wide_fit = fit;
    const std::array<Eigen::Vector2d, 4> wide_a = a, wide_b = b;
    if (!fit_pass(narrow)) {
        lines = wide_lines, fit = wide_fit, a = wide_a, b = wide_b;  // the wide fit stands
    }
    double sigma = 0;
    for (Eigen::Index i = 0; i < 4; ++i) sigma += std::exp(fit[4 + 3 * i]) / 4;
    std::array<Eigen::Vector2d, 4> refined;
    for (std::size_t i = 0; i < 4; ++i) {
        // Corner i joins the edge before it (i−1 → i) and its own (i → i+1).
        if (!intersect(lines[(i + 3) % 4], lines[i], refined[i])) return result;
        if ((refined[i] - corners[i]).norm() > 0.5 * cell * std::sqrt(2.0)) return result;
    }
    double shift = 0;
    for (std::size_t i = 0; i < 4; ++i) shift += (refined[i] - corners[i]).norm() / 4;
    detection.corners = refined;
    // The centre: where the diagonals cross.
    Line diagonal_a{refined[0], (refined[2] - refined[0]).normalized()}, diagonal_b{refined[1], (refined[3] - refined[1]).normalized()};
    Eigen::Vector2d crossing;
    if (intersect(diagonal_a, diagonal_b, crossing)) detection.centre = crossing;
    result.refined = true;
    result.mean_shift_px = shift;
    result.blur_sigma_px = sigma;
    return result;
}

}  // namespace a4d
