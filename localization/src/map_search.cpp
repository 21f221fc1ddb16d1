#include "attention4d/localization/map_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "attention4d/core/parallel_for.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/nid_tracker.hpp"

namespace a4d {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBins = 16;
constexpr std::size_t kBatch = 256;  // views a submission: one pass's set-up shared by all
// A candidate sees the map: depth in at least this share of its pixels, and no more than this
// share nearer than kTooNear (a position inside furniture or against a wall).
constexpr double kMinCoverage = 0.5, kMaxTooNear = 0.1, kTooNear = 0.3;

PinholeIntrinsics scaled(const PinholeIntrinsics& k, std::uint32_t width) {
    const double s = double(width) / k.width;
    const auto height = static_cast<std::uint32_t>(std::max(1L, std::lround(k.height * s)));
    return {k.fx * s, k.fy * s, (k.cx + 0.5) * s - 0.5, (k.cy + 0.5) * s - 0.5, 0, width, height};
}

// The frame or a render made comparable by NID at a small size: blurred, the illumination
// divided out at the tracker's scale, equalized.
GreyImage prepared(const GreyImage& image, double illumination_sigma) {
    return equalized(normalize_illumination(gaussian_blur(image, 0.7), illumination_sigma));
}

GreyImage shrunk(const GreyImage& image, std::uint32_t width, std::uint32_t height) {
    cv::Mat source(static_cast<int>(image.height), static_cast<int>(image.width), CV_32F, const_cast<float*>(image.pixels.data()));
    cv::Mat small;
    cv::resize(source, small, cv::Size(static_cast<int>(width), static_cast<int>(height)), 0, 0, cv::INTER_AREA);
    GreyImage out;
    out.width = width, out.height = height;
    out.pixels.assign(small.ptr<float>(), small.ptr<float>() + std::size_t(width) * height);
    return out;
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / kPi; }

bool same_pose(const Pose& a, const Pose& b, double translation, double angle) {
    return (a.translation() - b.translation()).norm() <= translation && angle_deg(a.linear(), b.linear()) <= angle;
}

struct Scored {
    Pose pose;
    double nid = 1;
};

// Scores poses at `k`'s size against `live` (prepared at that size): renders side by side, NID
// of each render's pixels with depth against the frame at the same pose.
class CandidateScorer {
public:
    CandidateScorer(OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& k, const GreyImage& live, double illumination_sigma)
        : renderer_(renderer), map_(map), k_(k), illumination_sigma_(illumination_sigma) {
        live_ = prepared(shrunk(live, k.width, k.height), illumination_sigma);
        columns_ = std::max<std::uint32_t>(1, 2048 / k.width);
    }

    std::vector<Scored> score(const std::vector<Pose>& poses) {
        std::vector<Scored> out(poses.size());
        for (std::size_t first = 0; first < poses.size(); first += kBatch) {
            const std::size_t count = std::min(kBatch, poses.size() - first);
            const auto columns = static_cast<std::uint32_t>(std::min<std::size_t>(columns_, count));
            const auto rows = static_cast<std::uint32_t>((count + columns - 1) / columns);
            std::vector<PlacedView> views(count);
            for (std::size_t i = 0; i < count; ++i) {
                RenderView& view = views[i].view;
                view.intrinsics = k_;
                view.world_from_camera = poses[first + i];
                view.colour = true;
                view.cull_back_faces = true;
                view.max_pixel_error = 1.0;  // tiny images: simplified maps draw the same
                views[i].x = static_cast<std::uint32_t>(i % columns) * k_.width;
                views[i].y = static_cast<std::uint32_t>(i / columns) * k_.height;
            }
            const RenderResult rendered = renderer_.render_batch(views, columns * k_.width, rows * k_.height, map_);
            const IdPatch& patch = rendered.patches.front();
            parallel_for(count, [&](std::size_t i) {
                out[first + i] = {poses[first + i], score_tile(patch, views[i].x, views[i].y)};
            });
        }
        return out;
    }

private:
    double score_tile(const IdPatch& patch, std::uint32_t x0, std::uint32_t y0) const {
        const std::uint32_t w = k_.width, h = k_.height;
        GreyImage grey;
        grey.width = w, grey.height = h;
        grey.pixels.resize(std::size_t(w) * h);
        std::size_t covered = 0, too_near = 0;
        for (std::uint32_t y = 0; y < h; ++y)
            for (std::uint32_t x = 0; x < w; ++x) {
                const std::size_t at = patch.index(x0 + x, y0 + y);
                grey.pixels[std::size_t(y) * w + x] = grey_of(patch.colour[at]);
                const double z = patch.depth_z[at];
                covered += std::isfinite(z);
                too_near += z < kTooNear;
            }
        const double pixels = double(w) * h;
        if (covered < kMinCoverage * pixels || too_near > kMaxTooNear * pixels) return 1.0;
        const GreyImage intensity = normalize_illumination(gaussian_blur(grey, 0.7), illumination_sigma_);
        KeyFramePoints key;
        key.points.reserve(covered);
        key.intensities.reserve(covered);
        for (std::uint32_t y = 0; y < h; ++y)
            for (std::uint32_t x = 0; x < w; ++x) {
                const double z = patch.depth_z[patch.index(x0 + x, y0 + y)];
                if (!std::isfinite(z)) continue;
                key.points.push_back((pixel_direction(k_, x, y) * z).cast<float>());
                key.intensities.push_back(intensity.at(x, y));
            }
        equalize(key);
        return nid_from_histograms(nid_histograms_cpu(key, live_, k_, Eigen::Isometry3d::Identity(), kBins, 1)).nid;
    }

    OffscreenRenderer& renderer_;
    const DrawList& map_;
    PinholeIntrinsics k_;
    double illumination_sigma_;
    GreyImage live_;
    std::uint32_t columns_ = 1;
};

// The best of `scored` (sorted by NID), each at least `translation` or `angle` from those kept.
std::vector<Scored> best_distinct(std::vector<Scored> scored, std::size_t count, double translation, double angle) {
    std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.nid < b.nid; });
    std::vector<Scored> kept;
    for (const Scored& s : scored) {
        if (kept.size() >= count || s.nid >= 1.0) break;
        bool distinct = true;
        for (const Scored& k : kept) distinct = distinct && !same_pose(s.pose, k.pose, translation, angle);
        if (distinct) kept.push_back(s);
    }
    return kept;
}

}  // namespace

MapSearchResult search_map(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& tracking_size,
                           const GreyImage& live_at_tracking_size, double time, const MapSearchOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    const bool narrower = tracking_size.width > o.max_track_width;
    const PinholeIntrinsics tracking = narrower ? scaled(tracking_size, o.max_track_width) : tracking_size;
    const GreyImage live = narrower ? shrunk(live_at_tracking_size, tracking.width, tracking.height) : live_at_tracking_size;
    MapSearchResult result;
    const SearchGrid& grid = o.grid;
    const Eigen::Vector3d up = grid.up.normalized();
    const std::vector<Eigen::Vector3d> positions = search_positions(renderer.scene(), map, grid);
    const std::vector<Eigen::Matrix3d> orientations = search_orientations(grid);
    result.positions = positions.size();
    std::vector<Pose> poses;
    poses.reserve(positions.size() * orientations.size());
    for (const Eigen::Vector3d& p : positions)
        for (const Eigen::Matrix3d& r : orientations) {
            Pose pose = Pose::Identity();
            pose.linear() = r;
            pose.translation() = p;
            poses.push_back(pose);
        }
    result.candidates = poses.size();
    const auto finish = [&](std::string why) {
        result.why = std::move(why);
        result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return result;
    };
    if (poses.empty()) return finish("the map has no extent to search");

    // The tracker divides out illumination over 32 pixels of 320: the same share of the image here.
    const auto sigma_at = [&](std::uint32_t width) { return 32.0 * width / 320.0; };
    const PinholeIntrinsics coarse = scaled(tracking, std::min(o.coarse_width, tracking.width));
    CandidateScorer coarse_scorer(renderer, map, coarse, live, sigma_at(coarse.width));
    const double cell = grid.spacing;
    const std::size_t keep = o.kept_coarse > 0 ? static_cast<std::size_t>(o.kept_coarse) : 2 * orientations.size();
    std::vector<Scored> kept = best_distinct(coarse_scorer.score(poses), keep, 0.6 * cell,
                                             0.6 * 360.0 / std::max(1, grid.headings));
    if (kept.empty()) return finish("no candidate sees enough of the map (the frame may be outside it)");

    // The neighbourhoods of the best: a finer grid of positions across `up`, heading and pitch.
    const PinholeIntrinsics fine = scaled(tracking, std::min(o.fine_width, tracking.width));
    CandidateScorer fine_scorer(renderer, map, fine, live, sigma_at(fine.width));
    const auto [e1, e2] = horizontal_basis(up);
    const double turn = o.neighbourhood_turn_deg * kPi / 180.0;
    std::vector<Pose> around;
    for (const Scored& k : kept) {
        const Eigen::Matrix3d r = k.pose.linear();
        const Eigen::Vector3d right = r.col(0);  // the camera's x: pitching turns about it
        // Pitch only where the grid chose pitches: with the camera's up given it is known.
        const int pitches = grid.camera_up ? 0 : 1;
        for (int i = -1; i <= 1; ++i)
            for (int j = -1; j <= 1; ++j)
                for (int yaw = -1; yaw <= 1; ++yaw)
                    for (int pitch = -pitches; pitch <= pitches; ++pitch) {
                        Pose pose = k.pose;
                        pose.translation() += o.neighbourhood_step * (i * e1 + j * e2);
                        pose.linear() = Eigen::AngleAxisd(yaw * turn, up).toRotationMatrix() *
                                        Eigen::AngleAxisd(-pitch * turn, right).toRotationMatrix() * r;
                        around.push_back(pose);
                    }
    }
    std::vector<Scored> finer = fine_scorer.score(around);
    // The best of each neighbourhood, then the best distinct of those.
    const std::size_t per = around.size() / kept.size();
    std::vector<Scored> best_of_each;
    for (std::size_t n = 0; n < kept.size(); ++n) {
        const auto first = finer.begin() + static_cast<std::ptrdiff_t>(n * per);
        best_of_each.push_back(*std::min_element(first, first + static_cast<std::ptrdiff_t>(per),
                                                 [](const Scored& a, const Scored& b) { return a.nid < b.nid; }));
    }
    // Up to three times as many in reserve: when none of the first `refined` is tracked, the next
    // ones are tried until one is (the right place may rank lower at 128 px than a look-alike).
    const std::vector<Scored> starts =
        best_distinct(best_of_each, 3 * static_cast<std::size_t>(o.refined), o.distinct_translation, o.distinct_angle_deg);

    // Each start tracked alone, at the tracking size, from its own key frame.
    struct Refined {
        Pose pose;
        double nid;
        bool tracked;
    };
    std::vector<Refined> refined;
    bool any_tracked = false;
    for (const Scored& s : starts) {
        if (refined.size() >= static_cast<std::size_t>(o.refined) && any_tracked) break;
        NidTrackerConfig config;
        // With the tracker's own recovery search: a start 0.1–0.2 m off may be outside one
        // solve's basin (process_test's first frame: none of 18 starts tracked without it).
        config.recover = true;
        config.kernel = o.kernel;
        NidTracker tracker(context, renderer, map, tracking, config);
        const TrackingResult r = tracker.track(live, time, s.pose);
        refined.push_back({r.world_from_camera, r.quality.final_nid, r.status == TrackingStatus::tracked});
        any_tracked = any_tracked || refined.back().tracked;
    }
    result.refined = static_cast<int>(refined.size());
    const Refined* best = nullptr;
    for (const Refined& r : refined) {
        result.tracked += r.tracked;
        if (r.tracked && (!best || r.nid < best->nid)) best = &r;
    }
    if (!best) {
        double lowest = 1;
        for (const Refined& r : refined) lowest = std::min(lowest, r.nid);
        char why[200];
        std::snprintf(why, sizeof why, "no candidate matched the frame (best final NID %.3f of %d tracked from the %zu candidates' best)", lowest,
                      result.refined, result.candidates);
        return finish(why);
    }
    result.world_from_camera = best->pose;
    result.nid = best->nid;
    // The runner-up: the best pose elsewhere, tracked or not (a wrong pose that nearly passes
    // says the view is ambiguous as well as one that passes).
    for (const Refined& r : refined) {
        if (same_pose(r.pose, best->pose, o.distinct_translation, o.distinct_angle_deg)) continue;
        if (!result.runner_up_nid || r.nid < *result.runner_up_nid) {
            result.runner_up_nid = r.nid;
            result.runner_up_distance_m = (r.pose.translation() - best->pose.translation()).norm();
            result.runner_up_angle_deg = angle_deg(r.pose.linear(), best->pose.linear());
        }
    }
    if (result.runner_up_nid && *result.runner_up_nid - result.nid < o.margin) {
        char why[240];
        std::snprintf(why, sizeof why, "ambiguous: a pose %.2f m and %.0f deg away scores nearly as well (final NID %.3f against %.3f)",
                      result.runner_up_distance_m, result.runner_up_angle_deg, *result.runner_up_nid, result.nid);
        return finish(why);
    }
    // Polished: a key frame rendered where the start ended is closer to the frame than the
    // start's was (less parallax), so tracking again from there moves nearer still; until it
    // settles (map_search_test: a start 0.3 m off ended 67 mm from the truth, polished 9 mm).
    for (int again = 0; again < 3; ++again) {
        NidTrackerConfig config;
        config.recover = false;
        config.kernel = o.kernel;
        NidTracker tracker(context, renderer, map, tracking, config);
        const TrackingResult r = tracker.track(live, time, result.world_from_camera);
        if (r.status != TrackingStatus::tracked || r.quality.final_nid > result.nid) break;
        const bool settled = same_pose(r.world_from_camera, result.world_from_camera, 0.002, 0.1);
        result.world_from_camera = r.world_from_camera;
        result.nid = r.quality.final_nid;
        if (settled) break;
    }
    result.found = true;
    return finish("");
}

}  // namespace a4d
