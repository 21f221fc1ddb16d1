// The map-wide search (map_search.hpp, search_candidates.hpp): candidates stand at eye height
// over the floor the map has and look every way (or keep the camera's up when it is known); a
// frame seen through a camera's changes (relight: shading, gamma, noise, blur) is found from no
// guess at all within 2 cm and 1°; a room that looks the same turned by 90° is named ambiguous
// rather than started at one of its four poses.
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/map_search.hpp"
#include "attention4d/localization/search_candidates.hpp"
#include "camera_effects.hpp"

namespace a4d {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angle_deg(const Pose& a, const Pose& b) { return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / kPi; }

class MapSearch : public test::RoomFramesTest {};

TEST_F(MapSearch, CandidatesStandAtEyeHeightOverTheFloor) {
    const DrawList map{room_};
    const std::optional<double> floor = floor_height(renderer_->scene(), map, Eigen::Vector3d::UnitY());
    ASSERT_TRUE(floor.has_value());
    EXPECT_NEAR(*floor, 0.0, 0.05);
    SearchGrid grid;
    const std::vector<Eigen::Vector3d> positions = search_positions(renderer_->scene(), map, grid);
    // The demo room is 4 m × 6 m: 8 × 12 cells of 0.5 m.
    EXPECT_EQ(positions.size(), 96u);
    for (const Eigen::Vector3d& p : positions) {
        EXPECT_NEAR(p.y(), 1.6, 0.05);
        EXPECT_TRUE(p.x() > 0 && p.x() < 4 && p.z() > 0 && p.z() < 6) << p.transpose();
    }
    // A cap on positions widens the spacing instead of cutting the room short.
    grid.max_positions = 30;
    const std::vector<Eigen::Vector3d> fewer = search_positions(renderer_->scene(), map, grid);
    EXPECT_LE(fewer.size(), 30u);
    EXPECT_GE(fewer.size(), 12u);
    double low_x = 10, high_x = -10;
    for (const Eigen::Vector3d& p : fewer) low_x = std::min(low_x, p.x()), high_x = std::max(high_x, p.x());
    EXPECT_GT(high_x - low_x, 2.0);
}

TEST(SearchOrientations, EveryHeadingAndThePitchesOrTheCamerasOwnUp) {
    SearchGrid grid;
    const std::vector<Eigen::Matrix3d> free = search_orientations(grid);
    ASSERT_EQ(free.size(), 12 * grid.pitches_deg.size());
    for (std::size_t i = 0; i < free.size(); ++i) {
        const Eigen::Matrix3d& r = free[i];
        EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
        // Looking along the camera's z, pitched as listed; its x level (no roll).
        const double pitch = std::asin(r.col(2).dot(Eigen::Vector3d::UnitY())) * 180 / kPi;
        EXPECT_NEAR(pitch, grid.pitches_deg[i / 12], 1e-6);
        EXPECT_NEAR(r.col(0).dot(Eigen::Vector3d::UnitY()), 0.0, 1e-9);
    }
    grid.camera_up = Eigen::Vector3d(0.2, -0.9, 0.3).normalized();  // a camera pitched and rolled
    const std::vector<Eigen::Matrix3d> level = search_orientations(grid);
    ASSERT_EQ(level.size(), 12u);
    for (const Eigen::Matrix3d& r : level) EXPECT_LT((r * *grid.camera_up - Eigen::Vector3d::UnitY()).norm(), 1e-9);
    EXPECT_GT(angle_deg(Pose(level[0]), Pose(level[1])), 29.0);
}

TEST_F(MapSearch, FindsTheCameraAnywhereInTheRoomFromNoGuess) {
    const DrawList map{room_};
    // Off the search's grid and headings, one looking down at the floor, one from a corner.
    const Pose poses[3] = {look_at({1.3, 1.55, 2.2}, {3.1, 1.1, 4.4}, {0, -1, 0}), look_at({2.9, 1.7, 1.1}, {1.0, 0.4, 3.9}, {0, -1, 0}),
                           look_at({0.6, 1.5, 5.3}, {3.0, 1.2, 1.0}, {0, -1, 0})};
    for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE(i);
        const GreyImage live = test::relight(render(poses[i]), 1.3, 11 + i);
        MapSearchOptions options;
        // The first without the camera's up (pitches searched), the others with it, as the IMU gives it.
        if (i > 0) options.grid.camera_up = poses[i].linear().transpose() * Eigen::Vector3d::UnitY();
        const MapSearchResult found = search_map(context(), *renderer_, map, intrinsics_, live, 0.0, options);
        std::printf("pose %d: %s, %.1f mm and %.2f deg off, final NID %.3f (runner-up %.3f), %zu candidates in %.1f s\n", i,
                    found.found ? "found" : found.why.c_str(), 1e3 * (found.world_from_camera.translation() - poses[i].translation()).norm(),
                    angle_deg(found.world_from_camera, poses[i]), found.nid, found.runner_up_nid.value_or(-1), found.candidates, found.seconds);
        ASSERT_TRUE(found.found) << found.why;
        EXPECT_LT((found.world_from_camera.translation() - poses[i].translation()).norm(), 0.02);
        EXPECT_LT(angle_deg(found.world_from_camera, poses[i]), 1.0);
        EXPECT_EQ(found.candidates, found.positions * (i > 0 ? 12 : 12 * options.grid.pitches_deg.size()));
    }
}

// A 4 m square room whose four walls are one pattern turned about its centre: every view has
// three twins a quarter turn apart.
SceneData turned_alike_room() {
    SceneData scene;
    scene.source = "test:turned_alike_room";
    std::mt19937 pattern(5);
    std::uniform_int_distribution<int> grey(30, 230);
    std::vector<std::uint32_t> cells(8 * 5);
    for (std::uint32_t& c : cells) {
        const auto g = static_cast<std::uint32_t>(grey(pattern));
        c = g | (g << 8) | (g << 16) | (0xFFu << 24);
    }
    Material material;
    material.name = "painted";
    material.double_sided = true;
    scene.materials.push_back(material);
    // A rectangle of w × h cells, corner o, along u and v, each cell its own colour.
    const auto add_grid = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v, std::uint32_t w, std::uint32_t h,
                              const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& colour) {
        Part part;
        part.first_index = static_cast<std::uint32_t>(scene.indices.size());
        part.vertex_offset = static_cast<std::int32_t>(scene.vertices.size());
        part.material = 0;
        std::uint32_t local = 0;
        for (std::uint32_t j = 0; j < h; ++j)
            for (std::uint32_t i = 0; i < w; ++i) {
                for (const auto& [a, b] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 1}}) {
                    const Eigen::Vector3d p = o + u * (double(i + a) / w) + v * (double(j + b) / h);
                    Vertex vertex{};
                    for (int c = 0; c < 3; ++c) vertex.position[c] = static_cast<float>(p[c]);
                    vertex.color = colour(i, j);
                    scene.vertices.push_back(vertex);
                }
                scene.indices.insert(scene.indices.end(), {local, local + 1, local + 2, local, local + 2, local + 3});
                local += 4;
            }
        part.index_count = static_cast<std::uint32_t>(scene.indices.size()) - part.first_index;
        part.vertex_count = local;
        scene.parts.push_back(part);
    };
    const double s = 4.0, h = 2.6;
    for (int k = 0; k < 4; ++k) {
        const Eigen::Matrix3d turn = Eigen::AngleAxisd(k * kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
        const Eigen::Vector3d o = turn * Eigen::Vector3d(-s / 2, 0, s / 2), u = turn * Eigen::Vector3d(s, 0, 0);
        add_grid(o, u, {0, h, 0}, 8, 5, [&](std::uint32_t i, std::uint32_t j) { return cells[j * 8 + i]; });
    }
    add_grid({-s / 2, 0, -s / 2}, {s, 0, 0}, {0, 0, s}, 4, 4, [](std::uint32_t i, std::uint32_t j) {
        return (i + j) % 2 ? 0xFF606060u : 0xFF808080u;  // a floor symmetric under the quarter turns too
    });
    finalize_parts(scene);
    assign_texel_pages(scene);
    return scene;
}

TEST_F(MapSearch, ARoomThatLooksTheSameTurnedIsAmbiguous) {
    DrawInstance room;
    room.model = renderer_->add_model(std::make_shared<SceneData>(turned_alike_room()));
    const DrawList map{room};
    RenderView view;
    view.intrinsics = intrinsics_;
    view.world_from_camera = look_at({0.25, 1.6, 0.25}, {0.25, 1.2, 2.0}, {0, -1, 0});
    const GreyImage live = test::relight(render_grey(*renderer_, view, map), 1.2, 3);
    // With the camera's up known (12 headings a position, not 60): the twins keep it.
    MapSearchOptions options;
    options.grid.camera_up = view.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitY();
    const MapSearchResult found = search_map(context(), *renderer_, map, intrinsics_, live, 0.0, options);
    std::printf("%s (best final NID %.3f, runner-up %.3f %.2f m and %.0f deg away)\n", found.found ? "found" : found.why.c_str(), found.nid,
                found.runner_up_nid.value_or(-1), found.runner_up_distance_m, found.runner_up_angle_deg);
    EXPECT_FALSE(found.found);
    EXPECT_NE(found.why.find("ambiguous"), std::string::npos) << found.why;
    ASSERT_TRUE(found.runner_up_nid.has_value());
    EXPECT_GT(found.runner_up_angle_deg, 80) << "a twin a quarter or half turn away";
}

}  // namespace
}  // namespace a4d
