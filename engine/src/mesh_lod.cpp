#include "attention4d/engine/mesh_lod.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include <meshoptimizer.h>

#include "attention4d/core/parallel_for.hpp"
#include "attention4d/core/usable_cores.hpp"

namespace a4d {

namespace {

// Nodes of the cluster tree cover fanout^(level + 1) clusters; LODs start where a node covers
// about this many triangles: below it a node's locked border is most of its triangles.
constexpr std::uint32_t kLodNodeTriangles = 1024;
// Vertex colours off by more than this (root mean square, code values) are detail the eye sees.
constexpr double kVisibleColourError = 2.0;

// Simplifies one node's triangles (part-local indices) with their border locked.
class NodeSimplifier {
public:
    NodeSimplifier(const SceneData& scene, const Part& part) : scene_(scene), part_(part), local_of_(part.vertex_count, kUnused) {}

    // About `reduction` of the source's triangles.
    std::vector<std::uint32_t> simplify(const std::vector<std::uint32_t>& source, float reduction) {
        // A compact vertex array of the vertices the node uses: the simplifier's work is then
        // per node, not per vertex of the whole part. Copies of a vertex at one place (UV seams)
        // stay apart, so the simplifier sees the seams and keeps them.
        used_.clear();
        positions_.clear();
        local_indices_.resize(source.size());
        for (std::size_t i = 0; i < source.size(); ++i) {
            const std::uint32_t vertex = source[i];
            if (local_of_[vertex] == kUnused) {
                local_of_[vertex] = static_cast<std::uint32_t>(used_.size());
                used_.push_back(vertex);
                const float* p = scene_.vertices[static_cast<std::size_t>(part_.vertex_offset) + vertex].position;
                positions_.insert(positions_.end(), p, p + 3);
            }
            local_indices_[i] = local_of_[vertex];
        }
        const std::size_t target = std::max<std::size_t>(3, static_cast<std::size_t>(source.size() / 3 * reduction) * 3);
        std::vector<unsigned int> simplified(source.size());
        // No error bound: the node's error is measured afterwards (SurfaceDeviation), and a
        // render uses a node only where that error is small enough.
        const std::size_t count = meshopt_simplify(simplified.data(), local_indices_.data(), local_indices_.size(), positions_.data(),
                                                   used_.size(), 3 * sizeof(float), target, 1.0f, meshopt_SimplifyLockBorder, nullptr);
        std::vector<std::uint32_t> out(count);
        for (std::size_t i = 0; i < count; ++i) out[i] = used_[simplified[i]];
        for (std::uint32_t vertex : used_) local_of_[vertex] = kUnused;
        return out;
    }

    // The distinct vertices of the last simplify()'s source.
    const std::vector<std::uint32_t>& source_vertices() const { return used_; }

private:
    static constexpr std::uint32_t kUnused = ~0u;

    const SceneData& scene_;
    const Part& part_;
    std::vector<std::uint32_t> local_of_;  // part-local vertex → index in used_, or kUnused
    std::vector<std::uint32_t> used_;
    std::vector<float> positions_;
    std::vector<unsigned int> local_indices_;
};

// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denominator = 1.0 / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

// Barycentric coordinates of q (in the plane of abc) with respect to abc.
Eigen::Vector3d barycentric(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = q - a;
    const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
    const double denominator = d00 * d11 - d01 * d01;
    if (!(std::abs(denominator) > 0)) return {1, 0, 0};
    const double v = (d11 * d20 - d01 * d21) / denominator, w = (d00 * d21 - d01 * d20) / denominator;
    return {1 - v - w, v, w};
}

// How far a node's source vertices are from its simplified surface: the root mean square of
// their distances to the nearest simplified triangle, found through a uniform grid of the
// triangles (at most 64 cells a side). Not the simplifier's own error: on a scan, whose
// triangles the sensor's noise tilts every way, that error counts a vertex slid along the
// surface as if it had left it (a flat 4 m wall with 2 mm of noise came out at 0.6 m at the root).
class SurfaceDeviation {
public:
    SurfaceDeviation(const SceneData& scene, const Part& part) : scene_(scene), part_(part) {}

    struct Deviation {
        double distance = 0;  // root mean square, in part coordinates
        double colour = 0;    // root mean square of the vertex colour's difference, in code values (0–255)
        double mean_edge = 0;  // of the simplified triangles, in part coordinates
    };

    Deviation measure(const std::vector<std::uint32_t>& vertices, const std::vector<std::uint32_t>& simplified) {
        if (simplified.empty() || vertices.empty()) return {};
        Eigen::AlignedBox3d box;
        double edges = 0;
        for (std::size_t t = 0; t + 2 < simplified.size(); t += 3) {
            for (int k = 0; k < 3; ++k) {
                box.extend(position(simplified[t + k]));
                edges += (position(simplified[t + k]) - position(simplified[t + (k + 1) % 3])).norm();
            }
        }
        const double mean_edge = edges / double(simplified.size());  // three edges a triangle, three indices
        // Cells about a simplified triangle across.
        cell_ = std::max({mean_edge, box.sizes().maxCoeff() / 64.0, 1e-9});
        origin_ = box.min();
        dims_ = (box.sizes() / cell_).array().floor().cast<int>() + 1;
        // Triangles by cell, as offsets into one array (counted, then filled).
        first_.assign(std::size_t(dims_.prod()) + 1, 0);
        const auto for_cells = [&](std::size_t t, auto&& f) {
            Eigen::AlignedBox3d triangle;
            for (int k = 0; k < 3; ++k) triangle.extend(position(simplified[t + k]));
            const Eigen::Vector3i lo = cell_of(triangle.min()), hi = cell_of(triangle.max());
            for (int x = lo.x(); x <= hi.x(); ++x)
                for (int y = lo.y(); y <= hi.y(); ++y)
                    for (int z = lo.z(); z <= hi.z(); ++z) f(index(x, y, z));
        };
        for (std::size_t t = 0; t + 2 < simplified.size(); t += 3) for_cells(t, [&](std::size_t c) { ++first_[c + 1]; });
        for (std::size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
        triangles_.resize(first_.back());
        std::vector<std::uint32_t> fill(first_.begin(), first_.end() - 1);
        for (std::size_t t = 0; t + 2 < simplified.size(); t += 3) {
            for_cells(t, [&](std::size_t c) { triangles_[fill[c]++] = static_cast<std::uint32_t>(t); });
        }
        double distance_sum = 0, colour_sum = 0;
        for (std::uint32_t vertex : vertices) {
            const Eigen::Vector3d p = position(vertex);
            const Eigen::Vector3i c = cell_of(p);
            double best = cell_ * cell_;  // none within a cell: counted a cell away
            std::uint32_t best_triangle = ~0u;
            Eigen::Vector3d best_point = p;
            for (int x = std::max(0, c.x() - 1); x <= std::min(dims_.x() - 1, c.x() + 1); ++x)
                for (int y = std::max(0, c.y() - 1); y <= std::min(dims_.y() - 1, c.y() + 1); ++y)
                    for (int z = std::max(0, c.z() - 1); z <= std::min(dims_.z() - 1, c.z() + 1); ++z) {
                        const std::size_t cell = index(x, y, z);
                        for (std::uint32_t i = first_[cell]; i < first_[cell + 1]; ++i) {
                            const std::uint32_t t = triangles_[i];
                            const Eigen::Vector3d q =
                                closest_point_on_triangle(p, position(simplified[t]), position(simplified[t + 1]), position(simplified[t + 2]));
                            const double d = (p - q).squaredNorm();
                            if (d < best) best = d, best_triangle = t, best_point = q;
                        }
                    }
            distance_sum += best;
            if (best_triangle != ~0u) colour_sum += squared_colour_difference(vertex, simplified.data() + best_triangle, best_point);
        }
        return {std::sqrt(distance_sum / double(vertices.size())), std::sqrt(colour_sum / double(vertices.size())), mean_edge};
    }

private:
    Eigen::Vector3d position(std::uint32_t vertex) const {
        const float* p = scene_.vertices[static_cast<std::size_t>(part_.vertex_offset) + vertex].position;
        return {p[0], p[1], p[2]};
    }
    Eigen::Vector3d colour(std::uint32_t vertex) const {
        const std::uint32_t rgba = scene_.vertices[static_cast<std::size_t>(part_.vertex_offset) + vertex].color;
        return {double(rgba & 0xFF), double((rgba >> 8) & 0xFF), double((rgba >> 16) & 0xFF)};
    }
    // The vertex's colour against the colour the simplified triangle has at point q (summed
    // over the three channels, squared, averaged).
    double squared_colour_difference(std::uint32_t vertex, const std::uint32_t* triangle, const Eigen::Vector3d& q) const {
        const Eigen::Vector3d w = barycentric(q, position(triangle[0]), position(triangle[1]), position(triangle[2]));
        const Eigen::Vector3d there = w[0] * colour(triangle[0]) + w[1] * colour(triangle[1]) + w[2] * colour(triangle[2]);
        return (there - colour(vertex)).squaredNorm() / 3.0;
    }
    Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
        const Eigen::Vector3i c = ((p - origin_) / cell_).array().floor().cast<int>();
        return c.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
    }
    std::size_t index(int x, int y, int z) const { return (std::size_t(z) * dims_.y() + y) * dims_.x() + x; }

    const SceneData& scene_;
    const Part& part_;
    double cell_ = 1;
    Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
    Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
    std::vector<std::uint32_t> first_, triangles_;
};

PartLod build_part_lod(const SceneData& scene, const Part& part, float reduction, std::vector<std::uint32_t>& all_indices) {
    PartLod lod;
    // A part with a vertex at infinity or NaN (a damaged file) has no bounds to simplify within.
    if (part.clusters.empty() || part.bounds.isEmpty() || !part.bounds.sizes().allFinite()) return lod;
    const std::uint32_t cluster_triangles = std::max<std::uint32_t>(1, part.clusters.front().triangle_count);
    std::uint32_t first_level = 0;
    for (std::uint64_t covered = std::uint64_t(cluster_triangles) * kClusterFanout; covered < kLodNodeTriangles; covered *= kClusterFanout) {
        ++first_level;
    }
    if (part.cluster_levels.size() <= first_level) return lod;
    lod.first_level = first_level;

    std::vector<std::vector<std::uint32_t>> below, current;  // the previous level's nodes' triangles, this level's
    std::vector<float> below_error, below_colour;
    std::size_t span = kClusterFanout;  // clusters a node of level `level` covers
    for (std::uint32_t l = 0; l < first_level; ++l) span *= kClusterFanout;
    const std::size_t workers = usable_cores();
    for (std::size_t level = first_level; level < part.cluster_levels.size(); ++level, span *= kClusterFanout) {
        const std::size_t nodes = part.cluster_levels[level].size();
        current.assign(nodes, {});
        std::vector<LodNode> out(nodes);
        std::vector<float> errors(nodes, 0.0f), colour_errors(nodes, 0.0f);
        // The nodes of a level are independent: a share of them to each core, each with its own
        // scratch space.
        parallel_for(std::min(workers, nodes), [&](std::size_t worker) {
            NodeSimplifier simplifier(scene, part);
            SurfaceDeviation deviation(scene, part);
            for (std::size_t n = worker; n < nodes; n += workers) {
                std::vector<std::uint32_t> source;
                float child_error = 0, child_colour = 0;
                if (level == first_level) {
                    // The full mesh's triangles under the node.
                    const std::size_t first_cluster = n * span, end_cluster = std::min(part.clusters.size(), (n + 1) * span);
                    const std::uint32_t first = part.clusters[first_cluster].first_triangle;
                    const Cluster& last = part.clusters[end_cluster - 1];
                    const std::uint32_t end = last.first_triangle + last.triangle_count;
                    source.assign(scene.indices.begin() + part.first_index + first * 3, scene.indices.begin() + part.first_index + end * 3);
                } else {
                    for (std::size_t child = n * kClusterFanout; child < std::min(below.size(), (n + 1) * kClusterFanout); ++child) {
                        source.insert(source.end(), below[child].begin(), below[child].end());
                        child_error = std::max(child_error, below_error[child]);
                        child_colour = std::max(child_colour, below_colour[child]);
                    }
                }
                current[n] = simplifier.simplify(source, reduction);
                // Measured on the vertices it was simplified from (the full mesh's at the first
                // level, the children's after), the children's error added as independent errors
                // add; never below a child's, so a coarser node is never chosen where a finer one is not.
                SurfaceDeviation::Deviation own = deviation.measure(simplifier.source_vertices(), current[n]);
                if (level > first_level && own.distance > 2.0 * child_error) {
                    // Forced to the target, the simplifier sometimes folds a node whose locked
                    // border leaves it little room (a sphere's poles: 10 mm where its neighbours
                    // were 0.3 mm); half as much reduction there.
                    std::vector<std::uint32_t> gentler = simplifier.simplify(source, std::sqrt(reduction));
                    const SurfaceDeviation::Deviation retried = deviation.measure(simplifier.source_vertices(), gentler);
                    if (retried.distance < own.distance) current[n] = std::move(gentler), own = retried;
                }
                errors[n] = static_cast<float>(std::sqrt(double(child_error) * child_error + own.distance * own.distance));
                colour_errors[n] = static_cast<float>(std::sqrt(double(child_colour) * child_colour + own.colour * own.colour));
                // Vertex colours whose detail the node loses: it is drawn only where its triangles
                // are at most four times the pixel bound across (a quarter of their mean edge
                // as its error), as the colours' own resolution is the vertices'.
                if (colour_errors[n] > kVisibleColourError) errors[n] = std::max(errors[n], static_cast<float>(0.25 * own.mean_edge));
            }
        });
        // Stored level by level in node order: touching nodes of a level are one draw.
        for (std::size_t n = 0; n < nodes; ++n) {
            out[n].first_index = static_cast<std::uint32_t>(all_indices.size());
            out[n].index_count = static_cast<std::uint32_t>(current[n].size());
            out[n].error = errors[n];
            all_indices.insert(all_indices.end(), current[n].begin(), current[n].end());
        }
        lod.levels.push_back(std::move(out));
        below.swap(current);
        below_error.swap(errors);
        below_colour.swap(colour_errors);
    }
    return lod;
}

}  // namespace

bool simplifies(const Part& part, const LodOptions& options) {
    return part.skin < 0 && part.index_count / 3 >= options.min_part_triangles;
}

PartLods build_part_lods(const SceneData& scene, const LodOptions& options) {
    PartLods lods;
    lods.parts.resize(scene.parts.size());
    for (std::size_t p = 0; p < scene.parts.size(); ++p) {
        const Part& part = scene.parts[p];
        if (!simplifies(part, options)) continue;
        lods.parts[p] = build_part_lod(scene, part, options.reduction, lods.indices);
        if (!lods.parts[p].empty()) lods.source_triangles += part.index_count / 3;
    }
    return lods;
}

}  // namespace a4d
