// `a4d synth --photos`: real photographs on the room's walls, floor and poster, with their tags
// painted out (the shared data's photographs hold 46 the detector finds; the room made of them
// none), the rest of the room as it was, and clear errors for a folder without photographs, a
// photograph that is not one or a corner list that is not one.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/objects/tag_detector.hpp"
#include "attention4d/pipeline/synth_photographs.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

const TextureImage& texture_named(const SceneData& scene, const std::string& name) {
    for (const TextureImage& t : scene.textures)
        if (t.name == name) return t;
    throw std::runtime_error("no texture " + name);
}

std::size_t tags_in(const TextureImage& texture) {
    const cv::Mat rgba(static_cast<int>(texture.height), static_cast<int>(texture.width), CV_8UC4, const_cast<std::uint8_t*>(texture.rgba.data()));
    cv::Mat grey;
    cv::cvtColor(rgba, grey, cv::COLOR_RGBA2GRAY);
    TagDetectorOptions options;
    options.linear_edges = false;
    return TagDetector(options).detect(grey).size();
}

TEST(SynthPhotographs, TheRoomWearsThePhotographsWithTheirTagsPaintedOut) {
    A4D_REQUIRE_DATA("apriltag-real", photos);
    // The photographs as they are: tags the detector finds.
    std::size_t in_photographs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(photos)) {
        if (entry.path().extension() != ".jpg") continue;
        const cv::Mat grey = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
        TagDetectorOptions options;
        options.linear_edges = false;
        in_photographs += TagDetector(options).detect(grey).size();
    }
    ASSERT_GT(in_photographs, 10u);
    const SceneData room = with_photographs(make_demo_room(), photos);
    std::size_t in_room = 0;
    for (const char* surface : {"floor", "wall", "poster"}) {
        const TextureImage& t = texture_named(room, surface);
        EXPECT_GE(std::max(t.width, t.height), 1024u) << surface;
        in_room += tags_in(t);
    }
    std::printf("tags found: %zu in the photographs, %zu on the room's surfaces made of them\n", in_photographs, in_room);
    EXPECT_EQ(in_room, 0u);
    // The rest of the room as it was; the texel pages follow the new sizes.
    const SceneData plain = make_demo_room();
    EXPECT_EQ(texture_named(room, "ceiling").rgba, texture_named(plain, "ceiling").rgba);
    EXPECT_EQ(room.vertices.size(), plain.vertices.size());
    EXPECT_FALSE(room.texel_pages.empty());
}

TEST(SynthPhotographs, AFolderWithoutPhotographsOrABadCornerListIsNamed) {
    const std::string empty = test::temporary_folder("photos_empty");
    EXPECT_NE(test::error_message([&] { with_photographs(make_demo_room(), empty); }).find(empty), std::string::npos);
    const std::string folder = test::temporary_folder("photos_bad_corners");
    cv::Mat photo(64, 64, CV_8UC3, cv::Scalar(90, 120, 150));
    cv::imwrite(folder + "/a.png", photo);
    test::write_text_file(folder + "/a.txt", "0, (1 2), (3 4), (5 6)\n");
    const std::string message = test::error_message([&] { with_photographs(make_demo_room(), folder); });
    EXPECT_NE(message.find(folder + "/a.txt"), std::string::npos) << message;
    EXPECT_NE(message.find("3 corners"), std::string::npos) << message;
    test::write_text_file(folder + "/a.png", "not a picture");
    EXPECT_NE(test::error_message([&] { with_photographs(make_demo_room(), folder); }).find("a.png"), std::string::npos);
}

}  // namespace
}  // namespace a4d
