#include "attention4d/pipeline/synth_photographs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/objects/tag_detector.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// Paints out the masked pixels (a tag's white border and the blur round it go too).
void paint_out(cv::Mat& image, cv::Mat& mask) {
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9)));
    cv::Mat painted;
    cv::inpaint(image, mask, painted, 6, cv::INPAINT_TELEA);
    image = painted;
}

// Paints out every tag (of the board's family) the detector finds, until it finds none: tags a
// corner list leaves out, and those a mirrored or resized tile makes decodable.
void paint_out_detected_tags(cv::Mat& image) {
    TagDetectorOptions options;
    options.linear_edges = false;
    const TagDetector detector(options);
    for (int round = 0; round < 4; ++round) {
        cv::Mat grey;
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
        const std::vector<TagDetection> found = detector.detect(grey);
        if (found.empty()) return;
        cv::Mat mask = cv::Mat::zeros(image.size(), CV_8UC1);
        for (const TagDetection& tag : found) {
            std::vector<cv::Point> quad;
            for (const Eigen::Vector2d& c : tag.corners) quad.emplace_back(static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())));
            cv::fillConvexPoly(mask, quad, 255);
        }
        paint_out(image, mask);
    }
}

// The photograph in BGR, its listed tags painted out.
cv::Mat photograph(const fs::path& path) {
    cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw Error(path.string() + ": cannot be read as a photograph (JPEG or PNG)");
    fs::path corners_file = path;
    corners_file.replace_extension(".txt");
    std::ifstream corners(corners_file);
    if (!corners) return image;
    cv::Mat mask = cv::Mat::zeros(image.size(), CV_8UC1);
    const std::regex point(R"(\(\s*([-0-9.eE+]+)\s+([-0-9.eE+]+)\s*\))");
    int tags = 0;
    for (std::string line; std::getline(corners, line);) {
        std::vector<cv::Point> quad;
        for (auto it = std::sregex_iterator(line.begin(), line.end(), point); it != std::sregex_iterator(); ++it)
            quad.emplace_back(static_cast<int>(std::lround(std::stod((*it)[1]))), static_cast<int>(std::lround(std::stod((*it)[2]))));
        if (quad.empty()) continue;
        if (quad.size() != 4) throw Error(corners_file.string() + ": a line with " + std::to_string(quad.size()) + " corners, not 4: " + line);
        cv::fillConvexPoly(mask, quad, 255);
        ++tags;
    }
    if (tags > 0) paint_out(image, mask);
    return image;
}

// Four photographs (from `first` on, round the list) side by side, two by two, each cut to the
// first one's size; as RGBA.
TextureImage mosaic(const std::vector<cv::Mat>& photos, std::size_t first, const std::string& name) {
    const cv::Size cell = photos[first % photos.size()].size();
    cv::Mat canvas(cell.height * 2, cell.width * 2, CV_8UC3);
    for (int k = 0; k < 4; ++k) {
        cv::Mat tile;
        cv::resize(photos[(first + std::size_t(k)) % photos.size()], tile, cell, 0, 0, cv::INTER_AREA);
        // Every other tile mirrored, so that a photograph repeated in a mosaic is not a copy.
        if (k % 2 == 1) cv::flip(tile, tile, 1);
        tile.copyTo(canvas(cv::Rect((k % 2) * cell.width, (k / 2) * cell.height, cell.width, cell.height)));
    }
    if (std::max(canvas.cols, canvas.rows) < 1024) {
        const double scale = 1024.0 / std::max(canvas.cols, canvas.rows);
        cv::resize(canvas, canvas, cv::Size(), scale, scale, cv::INTER_CUBIC);
    }
    paint_out_detected_tags(canvas);
    cv::Mat rgba;
    cv::cvtColor(canvas, rgba, cv::COLOR_BGR2RGBA);
    TextureImage out;
    out.name = name;
    out.width = static_cast<std::uint32_t>(rgba.cols);
    out.height = static_cast<std::uint32_t>(rgba.rows);
    out.rgba.assign(rgba.data, rgba.data + rgba.total() * 4);
    return out;
}

}  // namespace

SceneData with_photographs(SceneData room, const std::string& folder) {
    std::vector<fs::path> files;
    std::error_code error;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
        std::string extension = entry.path().extension().string();
        std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (entry.is_regular_file() && (extension == ".jpg" || extension == ".jpeg" || extension == ".png")) files.push_back(entry.path());
    }
    if (error) throw Error(folder + ": cannot list the photographs (" + error.message() + ")");
    if (files.empty()) throw Error(folder + ": no photographs (JPEG or PNG) in it");
    std::sort(files.begin(), files.end());
    std::vector<cv::Mat> photos;
    for (const fs::path& file : files) photos.push_back(photograph(file));
    std::size_t next = 0;
    for (const char* surface : {"floor", "wall", "poster"}) {
        const auto texture = std::find_if(room.textures.begin(), room.textures.end(), [&](const TextureImage& t) { return t.name == surface; });
        if (texture == room.textures.end()) throw Error(room.source + ": no \"" + std::string(surface) + "\" texture to put photographs on");
        *texture = mosaic(photos, next++, surface);
    }
    assign_texel_pages(room);  // the pages follow the textures' sizes
    return room;
}

}  // namespace a4d
