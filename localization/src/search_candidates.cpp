#include "attention4d/localization/search_candidates.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

namespace a4d {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBin = 0.05;           // metres: heights of upward area are binned this finely
constexpr double kLevel = 0.9;          // a normal this close to up (cosine) is level ground
constexpr double kFloorTolerance = 0.1;  // metres: floor triangles within this of the floor's height
constexpr double kMinFloorArea = 1.0;    // square metres

struct Triangle {
    Eigen::Vector3d corner[3];
};

// Every triangle of the map's instances, in world coordinates.
template <typename Visit>
void for_each_triangle(const GpuScene& scene, const DrawList& map, Visit&& visit) {
    for (const DrawInstance& instance : map) {
        const SceneData& data = *scene.model(instance.model).data;
        for (const Part& part : data.parts) {
            const Eigen::Matrix4d world_from_part = instance.world_from_model.matrix() * part.model_from_part;
            for (std::uint32_t t = 0; t + 2 < part.index_count; t += 3) {
                Triangle triangle;
                for (int k = 0; k < 3; ++k) {
                    const float* p = data.vertices[static_cast<std::size_t>(part.vertex_offset) + data.indices[part.first_index + t + k]].position;
                    triangle.corner[k] = (world_from_part * Eigen::Vector4d(p[0], p[1], p[2], 1.0)).head<3>();
                }
                visit(triangle);
            }
        }
    }
}

Eigen::AlignedBox3d map_bounds(const GpuScene& scene, const DrawList& map) {
    Eigen::AlignedBox3d box;
    for (const DrawInstance& instance : map) {
        const Eigen::AlignedBox3d model = scene.model(instance.model).data->bounds();
        if (model.isEmpty()) continue;
        for (int c = 0; c < 8; ++c) box.extend(instance.world_from_model * model.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    }
    return box;
}

bool inside_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const auto side = [](const Eigen::Vector2d& o, const Eigen::Vector2d& x, const Eigen::Vector2d& y) {
        return (x - o).x() * (y - o).y() - (x - o).y() * (y - o).x();
    };
    const double d1 = side(a, b, p), d2 = side(b, c, p), d3 = side(c, a, p);
    return !((d1 < 0 || d2 < 0 || d3 < 0) && (d1 > 0 || d2 > 0 || d3 > 0));
}

}  // namespace

std::pair<Eigen::Vector3d, Eigen::Vector3d> horizontal_basis(const Eigen::Vector3d& up) {
    const Eigen::Vector3d helper = std::abs(up.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d e1 = (helper - helper.dot(up) * up).normalized();
    return {e1, up.cross(e1)};
}

std::optional<double> floor_height(const GpuScene& scene, const DrawList& map, const Eigen::Vector3d& up_in) {
    const Eigen::Vector3d up = up_in.normalized();
    const Eigen::AlignedBox3d bounds = map_bounds(scene, map);
    if (bounds.isEmpty()) return std::nullopt;
    double low = 1e300, high = -1e300;
    for (int c = 0; c < 8; ++c) {
        const double h = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)).dot(up);
        low = std::min(low, h), high = std::max(high, h);
    }
    // The lower part of the map: a floor is below the tables and beds on it.
    const double lower = low + std::max(1.0, 0.4 * (high - low));
    std::map<long, double> area_at;  // height bin → upward area
    for_each_triangle(scene, map, [&](const Triangle& t) {
        const Eigen::Vector3d twice = (t.corner[1] - t.corner[0]).cross(t.corner[2] - t.corner[0]);
        const double length = twice.norm();
        if (!(length > 0) || twice.dot(up) < kLevel * length) return;
        const double height = (t.corner[0] + t.corner[1] + t.corner[2]).dot(up) / 3.0;
        if (height > lower) return;
        area_at[std::lround(height / kBin)] += 0.5 * length;
    });
    std::optional<double> best;
    double best_area = 0;
    for (const auto& [bin, area] : area_at) {
        double around = area;
        for (long neighbour : {bin - 1, bin + 1}) {
            const auto found = area_at.find(neighbour);
            if (found != area_at.end()) around += found->second;
        }
        if (around > best_area) best_area = around, best = bin * kBin;
    }
    if (best_area < kMinFloorArea) return std::nullopt;
    return best;
}

std::vector<Eigen::Vector3d> search_positions(const GpuScene& scene, const DrawList& map, const SearchGrid& grid) {
    const Eigen::Vector3d up = grid.up.normalized();
    // (Not a structured binding: the lambdas below capture them.)
    const std::pair<Eigen::Vector3d, Eigen::Vector3d> basis = horizontal_basis(up);
    const Eigen::Vector3d e1 = basis.first, e2 = basis.second;
    const std::size_t heights = std::max<std::size_t>(1, grid.eye_heights.size());
    std::vector<Eigen::Vector3d> positions;
    const std::optional<double> floor = floor_height(scene, map, up);
    if (floor) {
        // The floor's triangles, across `up`; the cells of a grid whose centres they cover (and
        // the cell of each one's centroid, for a scan's triangles smaller than a cell).
        std::vector<std::array<Eigen::Vector2d, 3>> footprint;
        Eigen::AlignedBox2d extent;
        for_each_triangle(scene, map, [&](const Triangle& t) {
            const Eigen::Vector3d twice = (t.corner[1] - t.corner[0]).cross(t.corner[2] - t.corner[0]);
            const double length = twice.norm();
            if (!(length > 0) || twice.dot(up) < kLevel * length) return;
            const double height = (t.corner[0] + t.corner[1] + t.corner[2]).dot(up) / 3.0;
            if (std::abs(height - *floor) > kFloorTolerance) return;
            std::array<Eigen::Vector2d, 3> flat;
            for (int k = 0; k < 3; ++k) {
                flat[static_cast<std::size_t>(k)] = {t.corner[k].dot(e1), t.corner[k].dot(e2)};
                extent.extend(flat[static_cast<std::size_t>(k)]);
            }
            footprint.push_back(flat);
        });
        for (double spacing = grid.spacing;; spacing *= 1.25) {
            std::set<std::pair<long, long>> cells;
            const auto cell_of = [&](const Eigen::Vector2d& p) {
                return std::make_pair(std::lround(std::floor((p.x() - extent.min().x()) / spacing)),
                                      std::lround(std::floor((p.y() - extent.min().y()) / spacing)));
            };
            for (const auto& t : footprint) {
                cells.insert(cell_of((t[0] + t[1] + t[2]) / 3.0));
                Eigen::AlignedBox2d box;
                for (const Eigen::Vector2d& p : t) box.extend(p);
                const auto first = cell_of(box.min()), last = cell_of(box.max());
                for (long i = first.first; i <= last.first; ++i)
                    for (long j = first.second; j <= last.second; ++j) {
                        const Eigen::Vector2d centre = extent.min() + Eigen::Vector2d((i + 0.5) * spacing, (j + 0.5) * spacing);
                        if (inside_triangle(centre, t[0], t[1], t[2])) cells.insert({i, j});
                    }
            }
            if (cells.size() * heights > grid.max_positions && spacing < 1e3) continue;
            for (const auto& [i, j] : cells) {
                const Eigen::Vector2d centre = extent.min() + Eigen::Vector2d((i + 0.5) * spacing, (j + 0.5) * spacing);
                for (double h : grid.eye_heights) positions.push_back(centre.x() * e1 + centre.y() * e2 + (*floor + h) * up);
            }
            return positions;
        }
    }
    // No floor: a grid through the bounds, kept off their faces.
    Eigen::AlignedBox3d bounds = map_bounds(scene, map);
    if (bounds.isEmpty()) return positions;
    const Eigen::Vector3d margin = (0.25 * Eigen::Vector3d::Ones()).cwiseMin(0.25 * bounds.sizes());
    bounds.min() += margin, bounds.max() -= margin;
    for (double spacing = grid.spacing;; spacing *= 1.25) {
        const Eigen::Vector3d sizes = bounds.sizes();
        const auto steps = [&](double size) { return static_cast<long>(std::floor(size / spacing)) + 1; };
        const long nx = steps(sizes.x()), ny = steps(sizes.y()), nz = steps(sizes.z());
        if (std::size_t(nx * ny * nz) > grid.max_positions && spacing < 1e3) continue;
        for (long i = 0; i < nx; ++i)
            for (long j = 0; j < ny; ++j)
                for (long k = 0; k < nz; ++k) {
                    const Eigen::Vector3d offset((sizes.x() - (nx - 1) * spacing) / 2 + i * spacing,
                                                 (sizes.y() - (ny - 1) * spacing) / 2 + j * spacing,
                                                 (sizes.z() - (nz - 1) * spacing) / 2 + k * spacing);
                    positions.push_back(bounds.min() + offset);
                }
        return positions;
    }
}

std::vector<Eigen::Matrix3d> search_orientations(const SearchGrid& grid) {
    const Eigen::Vector3d up = grid.up.normalized();
    const std::pair<Eigen::Vector3d, Eigen::Vector3d> basis = horizontal_basis(up);
    const Eigen::Vector3d e1 = basis.first, e2 = basis.second;
    const int headings = std::max(1, grid.headings);
    std::vector<Eigen::Matrix3d> out;
    if (grid.camera_up && grid.camera_up->norm() > 0) {
        // Pitch and roll as the camera has them: the camera's up onto the map's, then turned about it.
        const Eigen::Matrix3d level = Eigen::Quaterniond::FromTwoVectors(grid.camera_up->normalized(), up).toRotationMatrix();
        for (int h = 0; h < headings; ++h) out.push_back(Eigen::AngleAxisd(2 * kPi * h / headings, up).toRotationMatrix() * level);
        return out;
    }
    for (double pitch_deg : grid.pitches_deg) {
        const double pitch = pitch_deg * kPi / 180.0;
        for (int h = 0; h < headings; ++h) {
            const double heading = 2 * kPi * h / headings;
            const Eigen::Vector3d forward = std::cos(pitch) * (std::cos(heading) * e1 + std::sin(heading) * e2) + std::sin(pitch) * up;
            out.push_back(look_at(Eigen::Vector3d::Zero(), forward, -up).linear());
        }
    }
    return out;
}

}  // namespace a4d
