#include "attention4d/gaze/foveal_attention.hpp"

#include <cmath>
#include <numbers>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "id_pass.h"

namespace a4d {

namespace {

constexpr std::uint32_t kWindowColumns = 8;  // windows per row of the batch targets

// A camera at the eye whose optical axis is the gaze ray, its x axis kept level with the scene
// camera's (so the window is the scene camera's view turned towards the ray).
Pose window_pose(const Pose& world_from_camera, const Eigen::Vector3d& ray_world) {
    const Eigen::Vector3d z = ray_world.normalized();
    const Eigen::Vector3d camera_down = world_from_camera.linear().col(1);
    Eigen::Vector3d x = camera_down.cross(z);
    if (x.squaredNorm() < 1e-12) x = world_from_camera.linear().col(0).cross(z).cross(z);  // gaze straight along "down"
    x.normalize();
    Pose pose = Pose::Identity();
    pose.linear().col(0) = x;
    pose.linear().col(1) = z.cross(x);
    pose.linear().col(2) = z;
    pose.translation() = world_from_camera.translation();
    return pose;
}

}  // namespace

void validate(const FovealWeighting& weighting) {
    if (!(weighting.sigma_deg > 0) || !(weighting.extent_sigmas > 0) || !(weighting.sigma_deg * weighting.extent_sigmas < 80)) {
        throw Error("foveal attention: σ must be positive and the window narrower than 160°, got σ = " +
                    std::to_string(weighting.sigma_deg) + "°, extent " + std::to_string(weighting.extent_sigmas) + " σ");
    }
    if (weighting.window < 3 || weighting.window % 2 == 0 || weighting.window > 255) {
        throw Error("foveal attention: the window must be an odd number of pixels from 3 to 255, got " +
                    std::to_string(weighting.window));
    }
}

FovealSplatter::FovealSplatter(OffscreenRenderer& renderer, FovealWeighting weighting, double near,
                               std::uint32_t windows_per_batch)
    : renderer_(renderer), weighting_(weighting), near_(near), windows_per_batch_(std::max<std::uint32_t>(1, windows_per_batch)) {
    validate(weighting_);
    const double sigma = weighting_.sigma_deg * std::numbers::pi / 180;
    const double reach = weighting_.extent_sigmas * sigma;
    // The window's edge (half a pixel beyond its outermost centres) lies at the reach angle.
    focal_ = 0.5 * weighting_.window / std::tan(reach);
    const std::uint32_t n = weighting_.window;
    pixel_weights_.assign(std::size_t(n) * n, 0.0);
    // Each pixel's weight is the Gaussian integrated over the pixel (8 × 8 samples), so the
    // disc's edge and the peak are not at the mercy of where pixel centres fall: with centre
    // samples alone a 31-pixel window puts 4.8% too much mass within 1σ.
    constexpr int kSub = 8;
    const double centre = 0.5 * (n - 1);
    for (std::uint32_t row = 0; row < n; ++row) {
        for (std::uint32_t column = 0; column < n; ++column) {
            double sum = 0;
            for (int sy = 0; sy < kSub; ++sy) {
                for (int sx = 0; sx < kSub; ++sx) {
                    const double x = (column - centre + (sx + 0.5) / kSub - 0.5) / focal_;
                    const double y = (row - centre + (sy + 0.5) / kSub - 0.5) / focal_;
                    const double angle = std::atan(std::sqrt(x * x + y * y));
                    if (angle > reach) continue;  // a disc of directions, not a square
                    // Solid angle of a pinhole pixel falls as cos³ of its angle from the axis.
                    const double c = std::cos(angle);
                    sum += std::exp(-0.5 * angle * angle / (sigma * sigma)) * c * c * c;
                }
            }
            pixel_weights_[std::size_t(row) * n + column] = sum / (kSub * kSub);
        }
    }
}

double FovealSplatter::pixel_angle(std::uint32_t column, std::uint32_t row) const {
    const double centre = 0.5 * (weighting_.window - 1);
    const double x = (column - centre) / focal_, y = (row - centre) / focal_;
    return std::atan(std::sqrt(x * x + y * y));
}

std::vector<std::vector<AttentionShare>> FovealSplatter::shares(std::span<const GazeQuery> queries, std::span<const GazeHit> hits,
                                                                std::span<const double> weights, const DrawList& draws) {
    if (queries.size() != hits.size() || queries.size() != weights.size()) {
        throw Error("foveal attention: " + std::to_string(queries.size()) + " queries, " + std::to_string(hits.size()) +
                    " hits and " + std::to_string(weights.size()) + " weights; they must be one per sample");
    }
    const std::uint32_t n = weighting_.window;
    const std::uint32_t columns = std::min(kWindowColumns, windows_per_batch_);
    const std::uint32_t rows = (windows_per_batch_ + columns - 1) / columns;
    const double centre = 0.5 * (n - 1);
    const PinholeIntrinsics window{focal_, focal_, centre, centre, 0, n, n};

    std::vector<std::vector<AttentionShare>> out(queries.size());
    std::vector<std::size_t> pending;
    std::vector<PlacedView> views;
    auto flush = [&] {
        if (views.empty()) return;
        const RenderResult result = renderer_.render_batch(views, columns * n, rows * n, draws);
        const IdPatch& ids = result.patches.front();
        for (std::size_t k = 0; k < pending.size(); ++k) {
            const std::size_t i = pending[k];
            std::vector<AttentionShare>& share = out[i];
            double total = 0;
            for (std::uint32_t row = 0; row < n; ++row) {
                for (std::uint32_t column = 0; column < n; ++column) {
                    const double w = pixel_weights_[std::size_t(row) * n + column];
                    if (w == 0) continue;
                    const std::size_t p = ids.index(views[k].x + column, views[k].y + row);
                    if (ids.object[p] == gpu::kNoId) continue;  // sky: its share goes to what is seen
                    share.push_back({ids.object[p], ids.texel[p], w});
                    total += w;
                }
            }
            if (total == 0) {
                // The centre ray hit a sliver no window pixel covers: all of it to the hit texel.
                share.assign(1, {hits[i].object_id, hits[i].texel, weights[i]});
                continue;
            }
            for (AttentionShare& s : share) s.seconds *= weights[i] / total;
        }
        views.clear();
        pending.clear();
    };
    for (std::size_t i = 0; i < queries.size(); ++i) {
        if (hits[i].status != GazeStatus::hit) continue;
        PlacedView placed;
        placed.view.intrinsics = window;
        placed.view.world_from_camera = window_pose(queries[i].world_from_camera, hits[i].ray);
        placed.view.near = near_;
        placed.draws = queries[i].draws;
        const auto slot = static_cast<std::uint32_t>(views.size());
        placed.x = (slot % columns) * n;
        placed.y = (slot / columns) * n;
        views.push_back(placed);
        pending.push_back(i);
        if (views.size() == windows_per_batch_) flush();
    }
    flush();
    return out;
}

void FovealSplatter::accumulate(std::span<const GazeQuery> queries, std::span<const GazeHit> hits,
                                std::span<const double> weights, const DrawList& draws, AttentionAccumulator& attention) {
    const auto all = shares(queries, hits, weights, draws);
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (all[i].empty()) {
            attention.add_unattributed(weights[i]);
        } else {
            attention.add_shares(all[i]);
        }
    }
}

}  // namespace a4d
