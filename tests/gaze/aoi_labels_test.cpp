// AOI labels on gaze hits: from node names (with their descendants), mesh names and label
// textures, each checked against where the hit lies in the world; malformed AOI files and
// names the model lacks are refused with the file and the reason.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/aoi_labels.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

using AoiHits = test::RenderingTest;

const CalibratedCamera kPinhole{{800, 800, 639.5, 359.5, 0, 1280, 720}, {}};

// The demo room written to a .glb and loaded back (so it has glTF mesh names), labelled by node
// and by mesh; hits are checked against the furniture's boxes in the world.
TEST_F(AoiHits, NodeAndMeshNamesLabelTheHits) {
    const std::string folder = test::temporary_folder("aoi_room");
    write_glb(make_demo_room(), folder + "/room.glb");
    auto room = std::make_shared<SceneData>(load_gltf(folder + "/room.glb"));
    test::write_text_file(folder + "/aoi.json", R"({"models": [{"model": "map", "default": "room",
        "nodes": {"table": "furniture", "shelf": "furniture"}, "meshes": {"cups": "cups", "poster": "poster"}}]})");
    const auto aois = read_aoi_file(folder + "/aoi.json");
    ASSERT_EQ(aois.count("map"), 1u);
    EXPECT_EQ(aois.at("map").all_labels(), (std::vector<std::string>{"cups", "furniture", "poster", "room"}));

    DrawList draws(1);
    draws[0].model = renderer_->add_model(room);
    GazeHitLookup lookup(*renderer_, kPinhole);
    lookup.set_aois(draws[0].model, aois.at("map"));
    // Eyes around the table looking at it, the cups on it and the poster beyond.
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<GazeQuery> queries;
    for (int i = 0; i < 400; ++i) {
        const Eigen::Vector3d eye(0.6 + 2.8 * unit(rng), 1.5 + 0.3 * unit(rng), 0.6 + 1.2 * unit(rng));
        if (i % 3 == 0) {  // close around the first cup
            queries.push_back({{580 + 120 * unit(rng), 300 + 120 * unit(rng)}, true, true, look_at(eye, {1.65, 0.82, 2.75}, {0, -1, 0})});
            continue;
        }
        const Eigen::Vector3d target = i % 3 == 1 ? Eigen::Vector3d(1.9, 0.8, 3.0) : Eigen::Vector3d(1.9, 1.4, 5.9);
        queries.push_back({{340 + 600 * unit(rng), 160 + 400 * unit(rng)}, true, true, look_at(eye, target, {0, -1, 0})});
    }
    const auto hits = lookup.lookup(queries, draws);
    auto inside = [](const Eigen::Vector3d& p, Eigen::Vector3d lo, Eigen::Vector3d hi) {
        return (p.array() >= lo.array() - 1e-4).all() && (p.array() <= hi.array() + 1e-4).all();
    };
    std::map<std::string, int> counts;
    for (const GazeHit& hit : hits) {
        ASSERT_EQ(hit.status, GazeStatus::hit);  // a closed room
        ++counts[hit.aoi];
        const Eigen::Vector3d& p = hit.world_point;
        // The two cups sit on the table top (y 0.76), the top on four legs (make_demo_room's boxes).
        const bool cup = inside(p, {1.6, 0.76, 2.7}, {1.7, 0.88, 2.8}) || inside(p, {2.2, 0.76, 3.0}, {2.28, 0.86, 3.08});
        const bool table = !cup && (inside(p, {1.3, 0.72, 2.4}, {2.7, 0.76, 3.4}) || inside(p, {1.35, 0, 2.45}, {1.42, 0.72, 2.52}) ||
                                    inside(p, {2.58, 0, 2.45}, {2.65, 0.72, 2.52}) || inside(p, {1.35, 0, 3.28}, {1.42, 0.72, 3.35}) ||
                                    inside(p, {2.58, 0, 3.28}, {2.65, 0.72, 3.35}));
        const bool poster = inside(p, {1.2, 0.9, 5.989}, {2.6, 1.9, 5.991});
        const std::string expected = cup ? "cups" : table ? "furniture" : poster ? "poster" : "room";
        EXPECT_EQ(hit.aoi, expected) << "at (" << p.transpose() << ")";
    }
    for (const char* label : {"cups", "furniture", "poster", "room"}) EXPECT_GT(counts[label], 10) << label << " " << counts[label];
}

// A label texture painted in the quad's UV space: the left half red ("left"), the right half
// blue ("right"), a grey square ("unlisted") that falls through to the node label.
TEST_F(AoiHits, LabelTexturesFollowTheUvs) {
    const std::string folder = test::temporary_folder("aoi_texture");
    cv::Mat labels(64, 128, CV_8UC3, cv::Scalar(0, 0, 255));               // BGR: red
    labels(cv::Rect(64, 0, 64, 64)).setTo(cv::Scalar(255, 0, 0));          // blue right half
    labels(cv::Rect(16, 16, 16, 16)).setTo(cv::Scalar(128, 128, 128));     // an unlisted colour
    ASSERT_TRUE(cv::imwrite(folder + "/labels.png", labels));
    test::write_text_file(folder + "/aoi.json", R"({"models": [{"model": "board", "nodes": {"group": "board"},
        "label_textures": [{"image": "labels.png", "labels": {"#ff0000": "left", "#0000ff": "right"}}]}]})");
    const auto aois = read_aoi_file(folder + "/aoi.json");

    auto quad = std::make_shared<SceneData>(make_textured_quad(0.5, 32));
    // Put the quad's node under a group node, the one the AOI names.
    quad->nodes.push_back({"group", -1, Eigen::Matrix4d::Identity()});
    quad->nodes[static_cast<std::size_t>(quad->parts[0].node)].parent = static_cast<int>(quad->nodes.size() - 1);
    DrawList draws(1);
    draws[0].model = renderer_->add_model(quad);
    draws[0].world_from_model.translation() = Eigen::Vector3d(0, 0, 1.5);
    GazeHitLookup lookup(*renderer_, kPinhole);
    lookup.set_aois(draws[0].model, aois.at("board"));
    std::vector<GazeQuery> queries;
    for (int row = 0; row < 20; ++row)
        for (int column = 0; column < 30; ++column) queries.push_back({{380.0 + 18 * column, 100.0 + 26 * row}, true, true, Pose::Identity()});
    const auto hits = lookup.lookup(queries, draws);
    int grey = 0;
    for (const GazeHit& hit : hits) {
        if (hit.status != GazeStatus::hit) continue;
        // UV from the world point (the quad spans ±0.5 m, u along x, v along y).
        const double u = hit.world_point.x() + 0.5, v = hit.world_point.y() + 0.5;
        const int column = static_cast<int>(u * 128), row = static_cast<int>(v * 64);
        if (std::abs(u * 128 - std::round(u * 128)) < 0.01 || std::abs(v * 64 - std::round(v * 64)) < 0.01) continue;  // on a pixel edge
        const bool in_grey = column >= 16 && column < 32 && row >= 16 && row < 32;
        grey += in_grey;
        EXPECT_EQ(hit.aoi, in_grey ? "board" : column < 64 ? "left" : "right") << "uv " << u << ", " << v;
    }
    EXPECT_GT(grey, 3);
}

TEST(AoiFiles, MalformedFilesAndUnknownNamesAreRefusedWithTheReason) {
    const std::string folder = test::temporary_folder("aoi_errors");
    auto read_error = [&](const std::string& text) {
        test::write_text_file(folder + "/aoi.json", text);
        return test::error_message([&] { read_aoi_file(folder + "/aoi.json"); });
    };
    const std::string file = folder + "/aoi.json";
    EXPECT_NE(test::error_message([&] { read_aoi_file(folder + "/missing.json"); }).find("missing.json: cannot open"), std::string::npos);
    EXPECT_NE(read_error("{").find(file + ": not valid JSON"), std::string::npos);
    EXPECT_NE(read_error(R"({"aois": []})").find("\"models\""), std::string::npos);
    EXPECT_NE(read_error(R"({"models": [{"nodes": {}}]})").find("models[0] needs \"model\""), std::string::npos);
    EXPECT_NE(read_error(R"({"models": [{"model": "a", "node": {}}]})").find("unknown key \"node\""), std::string::npos);
    EXPECT_NE(read_error(R"({"models": [{"model": "a"}, {"model": "a"}]})").find("defined twice"), std::string::npos);
    EXPECT_NE(read_error(R"({"models": [{"model": "a", "nodes": {"x": 3}}]})").find("'x' must be a string"), std::string::npos);
    EXPECT_NE(read_error(R"({"models": [{"model": "a", "label_textures": [{"image": "none.png", "labels": {"1": "x"}}]}]})")
                  .find("none.png: cannot read the label texture"),
              std::string::npos);
    cv::Mat grey(4, 4, CV_8UC1, cv::Scalar(7));
    ASSERT_TRUE(cv::imwrite(folder + "/grey.png", grey));
    EXPECT_NE(read_error(R"({"models": [{"model": "a", "label_textures": [{"image": "grey.png", "labels": {"#ffffff": "x"}}]}]})")
                  .find("is greyscale"),
              std::string::npos);
    EXPECT_NE(read_error(R"({"models": [{"model": "a", "label_textures": [{"image": "grey.png", "labels": {"300": "x"}}]}]})")
                  .find("neither"),
              std::string::npos);
    // A grey-level label texture reads.
    test::write_text_file(file, R"({"models": [{"model": "a", "label_textures": [{"image": "grey.png", "labels": {"7": "seven"}}]}]})");
    const auto ok = read_aoi_file(file);
    EXPECT_EQ(ok.at("a").textures.at(0).value_at({0.3, 0.9}), 7u);
    EXPECT_EQ(ok.at("a").textures.at(0).labels.at(7), "seven");

    // A typo in a node name is caught against the model, with the names it has.
    AoiLabels labels;
    labels.nodes["tabel"] = "furniture";
    const std::string message = test::error_message([&] { labels.check_against(make_demo_room(), "aoi.json"); });
    EXPECT_NE(message.find("node 'tabel'"), std::string::npos) << message;
    EXPECT_NE(message.find("'table'"), std::string::npos) << message;
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// Without an AOI file a map is labelled by its own named nodes: every part's hit says the name
// of its node (the demo room: "table", "poster", "floor", …); a model without names gets none.
TEST(AoiFromNames, EveryNamedNodeIsAnAoiOfItsName) {
    const SceneData room = make_demo_room();
    const AoiLabels labels = aois_from_node_names(room);
    EXPECT_NO_THROW(labels.check_against(room, "the demo room"));
    std::size_t named_parts = 0;
    for (const Part& part : room.parts) {
        const std::string& name = room.nodes.at(static_cast<std::size_t>(part.node)).name;
        if (name.empty()) continue;
        ++named_parts;
        EXPECT_EQ(labels.label(room, part.triangle_offset, Eigen::Vector2d::Zero()), name);
    }
    EXPECT_GT(named_parts, 5u);
    for (const char* name : {"table", "poster", "floor"}) {
        const auto labels_all = labels.all_labels();
        EXPECT_NE(std::find(labels_all.begin(), labels_all.end(), name), labels_all.end()) << name;
    }
    SceneData unnamed = room;
    for (Node& node : unnamed.nodes) node.name.clear();
    EXPECT_TRUE(aois_from_node_names(unnamed).all_labels().empty());
}

}  // namespace
}  // namespace a4d
