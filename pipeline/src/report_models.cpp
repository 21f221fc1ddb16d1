#include "attention4d/pipeline/report_models.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/parallel_for.hpp"

namespace a4d {

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67, kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

std::uint32_t u32(const std::string& bytes, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

void put_u32(std::string& bytes, std::uint32_t v) { bytes.append(reinterpret_cast<const char*>(&v), 4); }

struct Glb {
    nlohmann::json json;
    std::vector<std::string> views;  // each bufferView's bytes (buffer 0, the GLB's own)
};

Glb read_glb(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open (report.html draws it)");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string bytes = text.str();
    if (bytes.size() < 20 || u32(bytes, 0) != kGlbMagic || u32(bytes, 4) != 2) throw Error(path + ": not a glTF 2.0 binary (GLB)");
    const std::uint32_t json_length = u32(bytes, 12);
    if (u32(bytes, 16) != kJsonChunk || 20 + std::size_t(json_length) > bytes.size()) throw Error(path + ": GLB without its JSON chunk first");
    Glb glb;
    try {
        glb.json = nlohmann::json::parse(bytes.substr(20, json_length));
    } catch (const nlohmann::json::exception& e) {
        throw Error(path + ": its JSON chunk is not JSON (" + e.what() + ")");
    }
    std::string bin;
    const std::size_t bin_at = 20 + json_length;
    if (bin_at + 8 <= bytes.size() && u32(bytes, bin_at + 4) == kBinChunk) bin = bytes.substr(bin_at + 8, std::min<std::size_t>(u32(bytes, bin_at), bytes.size() - bin_at - 8));
    for (const nlohmann::json& view : glb.json.value("bufferViews", nlohmann::json::array())) {
        const std::size_t offset = view.value("byteOffset", 0), length = view.at("byteLength");
        if (view.value("buffer", 0) != 0 || offset + length > bin.size()) throw Error(path + ": a bufferView outside the GLB's binary chunk");
        glb.views.push_back(bin.substr(offset, length));
    }
    return glb;
}

std::string glb_bytes(Glb& glb) {
    std::string bin;
    for (std::size_t i = 0; i < glb.views.size(); ++i) {
        while (bin.size() % 4) bin += '\0';
        glb.json["bufferViews"][i]["byteOffset"] = bin.size();
        glb.json["bufferViews"][i]["byteLength"] = glb.views[i].size();
        bin += glb.views[i];
    }
    while (bin.size() % 4) bin += '\0';
    if (!glb.views.empty()) glb.json["buffers"] = nlohmann::json::array({{{"byteLength", bin.size()}}});
    std::string json = glb.json.dump();
    while (json.size() % 4) json += ' ';
    std::string out;
    put_u32(out, kGlbMagic);
    put_u32(out, 2);
    put_u32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
    put_u32(out, static_cast<std::uint32_t>(json.size()));
    put_u32(out, kJsonChunk);
    out += json;
    if (!bin.empty()) {
        put_u32(out, static_cast<std::uint32_t>(bin.size()));
        put_u32(out, kBinChunk);
        out += bin;
    }
    return out;
}

// Each image at most kDisplayTextureSide a side; JPEG where it is opaque. Images spread over the
// cores (decoding the baked pages is most of a report's writing).
int shrink_textures(Glb& glb, const std::string& path) {
    if (!glb.json.contains("images")) return 0;
    nlohmann::json& images = glb.json["images"];
    std::atomic<int> resized{0};
    std::vector<std::string> mime_types(images.size());
    parallel_for(images.size(), [&](std::size_t i) {
        const nlohmann::json& image = images[i];
        if (!image.contains("bufferView")) return;
        std::string& bytes = glb.views.at(image["bufferView"].get<std::size_t>());
        cv::Mat pixels = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8U, bytes.data()), cv::IMREAD_UNCHANGED);
        if (pixels.empty()) throw Error(path + ": an image OpenCV cannot decode");
        const int side = std::max(pixels.cols, pixels.rows);
        if (side > kDisplayTextureSide) {
            const double scale = double(kDisplayTextureSide) / side;
            cv::resize(pixels, pixels, cv::Size(std::max(1, int(pixels.cols * scale + 0.5)), std::max(1, int(pixels.rows * scale + 0.5))), 0, 0, cv::INTER_AREA);
            ++resized;
        }
        bool opaque = pixels.channels() != 4 && pixels.channels() != 2;
        if (pixels.channels() == 4) {
            std::vector<cv::Mat> channels;
            cv::split(pixels, channels);
            double lowest = 0;
            cv::minMaxLoc(channels[3], &lowest);
            opaque = lowest >= 255;
            if (opaque) cv::cvtColor(pixels, pixels, cv::COLOR_BGRA2BGR);
        }
        std::vector<std::uint8_t> encoded;
        if (opaque && pixels.depth() == CV_8U) {
            cv::imencode(".jpg", pixels, encoded, {cv::IMWRITE_JPEG_QUALITY, 90});
            mime_types[i] = "image/jpeg";
        } else {
            cv::imencode(".png", pixels, encoded);
            mime_types[i] = "image/png";
        }
        bytes.assign(encoded.begin(), encoded.end());
    });
    for (std::size_t i = 0; i < images.size(); ++i)
        if (!mime_types[i].empty()) images[i]["mimeType"] = mime_types[i];
    return resized;
}

template <typename T>
std::vector<std::uint32_t> widened(const std::string& bytes, std::size_t offset, std::size_t count) {
    std::vector<std::uint32_t> out(count);
    for (std::size_t i = 0; i < count; ++i) {
        T v;
        std::memcpy(&v, bytes.data() + offset + i * sizeof(T), sizeof(T));
        out[i] = v;
    }
    return out;
}

std::uint64_t triangles_of(const nlohmann::json& json) {
    std::uint64_t n = 0;
    for (const nlohmann::json& mesh : json.value("meshes", nlohmann::json::array()))
        for (const nlohmann::json& primitive : mesh.value("primitives", nlohmann::json::array()))
            if (primitive.value("mode", 4) == 4 && primitive.contains("indices"))
                n += json["accessors"][primitive["indices"].get<std::size_t>()].value("count", 0) / 3;
    return n;
}

std::size_t component_bytes(int type) { return type == 5126 || type == 5125 ? 4 : type == 5123 || type == 5122 ? 2 : 1; }

std::size_t components(const std::string& type) {
    static const std::map<std::string, std::size_t> n = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    const auto it = n.find(type);
    return it == n.end() ? 0 : it->second;
}

// After simplification most of a primitive's vertices are unused: each of its attributes keeps
// only the used ones (where the attribute's data is its own and not interleaved), `indices`
// renumbered to match.
void compact_vertices(Glb& glb, const nlohmann::json& primitive, std::vector<std::uint32_t>& indices, std::size_t vertex_count,
                      const std::map<std::size_t, int>& view_users, const std::map<std::size_t, int>& accessor_users) {
    nlohmann::json& accessors = glb.json["accessors"];
    std::vector<std::pair<std::size_t, std::size_t>> attributes;  // accessor, element bytes
    for (const auto& [name, index] : primitive["attributes"].items()) {
        const std::size_t a = index.get<std::size_t>();
        const nlohmann::json& accessor = accessors[a];
        if (!accessor.contains("bufferView") || accessor.value("count", std::size_t(0)) != vertex_count || accessor_users.at(a) != 1) return;
        const std::size_t view = accessor["bufferView"];
        const std::size_t element = component_bytes(accessor.value("componentType", 0)) * components(accessor.value("type", ""));
        const nlohmann::json& buffer_view = glb.json["bufferViews"][view];
        if (element == 0 || view_users.at(view) != 1 || buffer_view.value("byteStride", element) != element) return;
        attributes.emplace_back(a, element);
    }
    std::vector<unsigned int> remap(vertex_count);
    const std::size_t kept = meshopt_optimizeVertexFetchRemap(remap.data(), indices.data(), indices.size(), vertex_count);
    meshopt_remapIndexBuffer(indices.data(), indices.data(), indices.size(), remap.data());
    for (const auto& [a, element] : attributes) {
        nlohmann::json& accessor = accessors[a];
        std::string& bytes = glb.views[accessor["bufferView"].get<std::size_t>()];
        std::string kept_bytes(kept * element, '\0');
        meshopt_remapVertexBuffer(kept_bytes.data(), bytes.data() + accessor.value("byteOffset", 0), vertex_count, element, remap.data());
        bytes = std::move(kept_bytes);
        accessor["byteOffset"] = 0;
        accessor["count"] = kept;
        if (accessor.contains("min") && accessor.value("componentType", 0) == 5126) {  // POSITION must say its bounds
            const std::size_t n = components(accessor["type"]);
            std::vector<float> low(n, INFINITY), high(n, -INFINITY);
            const float* v = reinterpret_cast<const float*>(bytes.data());
            for (std::size_t i = 0; i < kept; ++i)
                for (std::size_t c = 0; c < n; ++c) low[c] = std::min(low[c], v[i * n + c]), high[c] = std::max(high[c], v[i * n + c]);
            accessor["min"] = low;
            accessor["max"] = high;
        }
    }
}

// Every large rigid primitive's triangles down to the share that leaves kDisplayTriangles in all.
void simplify_triangles(Glb& glb, std::uint64_t triangles, const std::string& path) {
    const float share = float(kDisplayTriangles) / float(triangles);
    nlohmann::json& accessors = glb.json["accessors"];
    std::map<std::size_t, int> view_users;
    for (const nlohmann::json& accessor : accessors)
        if (accessor.contains("bufferView")) ++view_users[accessor["bufferView"].get<std::size_t>()];
    std::map<std::size_t, int> accessor_users;  // primitives reading each vertex attribute
    for (const nlohmann::json& mesh : glb.json["meshes"])
        for (const nlohmann::json& primitive : mesh["primitives"])
            for (const auto& [name, index] : primitive["attributes"].items()) ++accessor_users[index.get<std::size_t>()];
    for (nlohmann::json& mesh : glb.json["meshes"]) {
        for (nlohmann::json& primitive : mesh["primitives"]) {
            const nlohmann::json& attributes = primitive["attributes"];
            if (primitive.value("mode", 4) != 4 || !primitive.contains("indices") || attributes.contains("JOINTS_0") || !attributes.contains("POSITION")) continue;
            nlohmann::json& index_accessor = accessors[primitive["indices"].get<std::size_t>()];
            const std::size_t count = index_accessor.at("count");
            if (count / 3 < 4096) continue;
            const nlohmann::json& position = accessors[attributes["POSITION"].get<std::size_t>()];
            if (position.value("componentType", 0) != 5126 || position.value("type", "") != "VEC3" || !position.contains("bufferView"))
                throw Error(path + ": a POSITION accessor that is not float VEC3");
            const std::size_t position_view = position["bufferView"];
            const std::size_t stride = glb.json["bufferViews"][position_view].value("byteStride", 12);
            const std::string& position_bytes = glb.views[position_view];
            const std::size_t index_view = index_accessor.at("bufferView"), index_offset = index_accessor.value("byteOffset", 0);
            const int type = index_accessor.at("componentType");
            const std::string& index_bytes = glb.views[index_view];
            const std::vector<std::uint32_t> indices = type == 5125   ? widened<std::uint32_t>(index_bytes, index_offset, count)
                                                       : type == 5123 ? widened<std::uint16_t>(index_bytes, index_offset, count)
                                                                      : widened<std::uint8_t>(index_bytes, index_offset, count);
            std::vector<std::uint32_t> simplified(count);
            const std::size_t target = std::max<std::size_t>(3, std::size_t(float(count / 3) * share) * 3);
            const float* positions = reinterpret_cast<const float*>(position_bytes.data() + position.value("byteOffset", 0));
            float error = 0;
            simplified.resize(meshopt_simplify(simplified.data(), indices.data(), count, positions, position.at("count"), stride, target, 0.01f,
                                               meshopt_SimplifyLockBorder, &error));
            compact_vertices(glb, primitive, simplified, position.at("count"), view_users, accessor_users);
            std::string bytes(reinterpret_cast<const char*>(simplified.data()), simplified.size() * 4);
            if (view_users[index_view] == 1) {
                glb.views[index_view] = std::move(bytes);
            } else {  // the view is shared: the copy's indices get one of their own
                glb.views.push_back(std::move(bytes));
                glb.json["bufferViews"].push_back({{"buffer", 0}, {"byteLength", 0}});
                index_accessor["bufferView"] = glb.views.size() - 1;
            }
            index_accessor["byteOffset"] = 0;
            index_accessor["componentType"] = 5125;
            index_accessor["count"] = simplified.size();
            index_accessor.erase("min");
            index_accessor.erase("max");
        }
    }
}

}  // namespace

DisplayModel display_model(const std::string& path) {
    Glb glb = read_glb(path);
    DisplayModel model;
    model.triangles = triangles_of(glb.json);
    model.textures_resized = shrink_textures(glb, path);
    if (model.triangles > kDisplayTriangles) simplify_triangles(glb, model.triangles, path);
    model.shown_triangles = triangles_of(glb.json);
    model.glb = glb_bytes(glb);
    return model;
}

}  // namespace a4d
