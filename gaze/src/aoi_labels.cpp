#include "attention4d/gaze/aoi_labels.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"

namespace a4d {

std::uint32_t LabelTexture::value_at(const Eigen::Vector2d& uv) const {
    if (width == 0 || height == 0) return 0;
    const double u = uv.x() - std::floor(uv.x()), v = uv.y() - std::floor(uv.y());
    const auto column = std::min<std::uint32_t>(width - 1, static_cast<std::uint32_t>(u * width));
    const auto row = std::min<std::uint32_t>(height - 1, static_cast<std::uint32_t>(v * height));
    return values[std::size_t(row) * width + column];
}

std::string AoiLabels::label(const SceneData& model, std::uint32_t primitive, const Eigen::Vector2d& uv) const {
    const Part* part = model.part_of(primitive);
    if (!part) return default_label;
    if (part->has_uv) {
        for (const LabelTexture& texture : textures) {
            if (!texture.material.empty()) {
                if (part->material < 0 || model.materials[static_cast<std::size_t>(part->material)].name != texture.material) continue;
            }
            const auto found = texture.labels.find(texture.value_at(uv));
            if (found != texture.labels.end()) return found->second;
        }
    }
    for (int node = part->node; node >= 0 && !nodes.empty(); node = model.nodes[static_cast<std::size_t>(node)].parent) {
        const auto found = nodes.find(model.nodes[static_cast<std::size_t>(node)].name);
        if (found != nodes.end()) return found->second;
    }
    if (part->mesh >= 0 && static_cast<std::size_t>(part->mesh) < model.mesh_names.size()) {
        const auto found = meshes.find(model.mesh_names[static_cast<std::size_t>(part->mesh)]);
        if (found != meshes.end()) return found->second;
    }
    return default_label;
}

std::vector<std::string> AoiLabels::all_labels() const {
    std::set<std::string> labels;
    if (!default_label.empty()) labels.insert(default_label);
    for (const auto& [name, label] : nodes) labels.insert(label);
    for (const auto& [name, label] : meshes) labels.insert(label);
    for (const LabelTexture& texture : textures)
        for (const auto& [value, label] : texture.labels) labels.insert(label);
    return {labels.begin(), labels.end()};
}

namespace {

template <typename Names>
std::string listing(const Names& names) {
    std::string out;
    for (const auto& name : names) out += (out.empty() ? "" : ", ") + ("'" + name + "'");
    return out.empty() ? "none" : out;
}

}  // namespace

void AoiLabels::check_against(const SceneData& model, const std::string& what) const {
    std::set<std::string> node_names, material_names;
    for (const Node& node : model.nodes) node_names.insert(node.name);
    for (const Material& material : model.materials) material_names.insert(material.name);
    const std::set<std::string> mesh_names(model.mesh_names.begin(), model.mesh_names.end());
    for (const auto& [name, label] : nodes) {
        if (!node_names.count(name)) {
            throw Error(what + ": AOI '" + label + "' names node '" + name + "', which " + model.source +
                        " does not have; its nodes: " + listing(node_names));
        }
    }
    for (const auto& [name, label] : meshes) {
        if (!mesh_names.count(name)) {
            throw Error(what + ": AOI '" + label + "' names mesh '" + name + "', which " + model.source +
                        " does not have; its meshes: " + listing(mesh_names));
        }
    }
    for (const LabelTexture& texture : textures) {
        if (!texture.material.empty() && !material_names.count(texture.material)) {
            throw Error(what + ": label texture " + texture.source + " is for material '" + texture.material + "', which " +
                        model.source + " does not have; its materials: " + listing(material_names));
        }
    }
}

namespace {

std::map<std::string, std::string> read_name_labels(const nlohmann::json& entry, const char* key, const std::string& where) {
    std::map<std::string, std::string> out;
    if (!entry.contains(key)) return out;
    if (!entry[key].is_object()) throw Error(where + ": \"" + key + "\" must be an object of name → AOI label");
    for (const auto& [name, label] : entry[key].items()) {
        if (!label.is_string()) throw Error(where + ": \"" + key + "\" entry '" + name + "' must be a string label");
        out[name] = label.get<std::string>();
    }
    return out;
}

LabelTexture read_label_texture(const nlohmann::json& entry, const std::filesystem::path& folder, const std::string& where) {
    if (!entry.is_object() || !entry.contains("image") || !entry["image"].is_string()) {
        throw Error(where + ": a label texture needs \"image\" (a file name)");
    }
    LabelTexture texture;
    const std::filesystem::path image = folder / entry["image"].get<std::string>();
    texture.source = image.string();
    const cv::Mat pixels = cv::imread(texture.source, cv::IMREAD_UNCHANGED);
    if (pixels.empty()) throw Error(texture.source + ": cannot read the label texture (" + where + ")");
    if (pixels.depth() != CV_8U) throw Error(texture.source + ": a label texture must have 8 bits per channel");
    texture.width = static_cast<std::uint32_t>(pixels.cols);
    texture.height = static_cast<std::uint32_t>(pixels.rows);
    texture.greyscale = pixels.channels() == 1;
    texture.values.resize(std::size_t(texture.width) * texture.height);
    for (int row = 0; row < pixels.rows; ++row) {
        const std::uint8_t* p = pixels.ptr<std::uint8_t>(row);
        for (int column = 0; column < pixels.cols; ++column) {
            const std::uint8_t* c = p + column * pixels.channels();
            // OpenCV's order is BGR(A); alpha plays no part in the label.
            texture.values[std::size_t(row) * texture.width + column] =
                texture.greyscale ? c[0] : (std::uint32_t(c[2]) << 16) | (std::uint32_t(c[1]) << 8) | c[0];
        }
    }
    if (entry.contains("material")) {
        if (!entry["material"].is_string()) throw Error(where + ": \"material\" must be a material name");
        texture.material = entry["material"].get<std::string>();
    }
    if (!entry.contains("labels") || !entry["labels"].is_object() || entry["labels"].empty()) {
        throw Error(where + ": label texture " + texture.source + " needs \"labels\", an object of pixel value → AOI label");
    }
    for (const auto& [key, label] : entry["labels"].items()) {
        if (!label.is_string()) throw Error(where + ": label of value '" + key + "' must be a string");
        std::uint32_t value = 0;
        if (key.size() == 7 && key[0] == '#' && key.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos) {
            if (texture.greyscale) {
                throw Error(where + ": " + texture.source + " is greyscale; give its labels as grey levels 0..255, not '" + key + "'");
            }
            value = static_cast<std::uint32_t>(std::stoul(key.substr(1), nullptr, 16));
        } else if (!key.empty() && key.size() <= 3 && key.find_first_not_of("0123456789") == std::string::npos &&
                   std::stoul(key) <= 255) {
            if (!texture.greyscale) {
                throw Error(where + ": " + texture.source + " is in colour; give its labels as \"#rrggbb\", not '" + key + "'");
            }
            value = static_cast<std::uint32_t>(std::stoul(key));
        } else {
            throw Error(where + ": label-texture value '" + key + "' is neither \"#rrggbb\" nor a grey level 0..255");
        }
        texture.labels[value] = label.get<std::string>();
    }
    return texture;
}

}  // namespace

std::map<std::string, AoiLabels> read_aoi_file(const std::string& path) {
    const nlohmann::json root = read_json_file(path, "AOI file");
    if (!root.is_object() || !root.contains("models") || !root["models"].is_array()) {
        throw Error(path + ": an AOI file is an object with \"models\", an array of per-model AOI definitions");
    }
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    std::map<std::string, AoiLabels> out;
    for (std::size_t i = 0; i < root["models"].size(); ++i) {
        const nlohmann::json& entry = root["models"][i];
        const std::string where = path + ": models[" + std::to_string(i) + "]";
        if (!entry.is_object() || !entry.contains("model") || !entry["model"].is_string()) {
            throw Error(where + " needs \"model\", the name of the model it labels");
        }
        static const std::set<std::string> known{"model", "default", "nodes", "meshes", "label_textures"};
        for (const auto& [key, value] : entry.items()) {
            if (!known.count(key)) throw Error(where + ": unknown key \"" + key + "\" (known: " + listing(known) + ")");
        }
        const std::string name = entry["model"].get<std::string>();
        if (out.count(name)) throw Error(where + ": model '" + name + "' is defined twice");
        AoiLabels& labels = out[name];
        if (entry.contains("default")) {
            if (!entry["default"].is_string()) throw Error(where + ": \"default\" must be a string label");
            labels.default_label = entry["default"].get<std::string>();
        }
        labels.nodes = read_name_labels(entry, "nodes", where);
        labels.meshes = read_name_labels(entry, "meshes", where);
        if (entry.contains("label_textures")) {
            if (!entry["label_textures"].is_array()) throw Error(where + ": \"label_textures\" must be an array");
            for (std::size_t t = 0; t < entry["label_textures"].size(); ++t) {
                labels.textures.push_back(read_label_texture(entry["label_textures"][t], folder,
                                                             where + ".label_textures[" + std::to_string(t) + "]"));
            }
        }
    }
    return out;
}

AoiLabels aois_from_node_names(const SceneData& model) {
    AoiLabels labels;
    for (const Node& node : model.nodes) {
        if (!node.name.empty()) labels.nodes.emplace(node.name, node.name);
    }
    return labels;
}

}  // namespace a4d
