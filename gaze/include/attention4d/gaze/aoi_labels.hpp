// Areas of interest (AOIs) of a model: labels for the surfaces a gaze hit can land on, from the
// model's own structure (glTF node and mesh names) or from a label texture painted in its UV
// space, so that every hit can say "visor" or "poster" rather than only a triangle number.
//
// AOI file (JSON), one entry per model; `model` is the name the caller gives the model (its
// object name, or "map"):
//   {"models": [{"model": "FlightHelmet",
//                "default": "helmet",
//                "nodes": {"Hose_low": "hose"},            // a node and everything under it
//                "meshes": {"GlassPlastic_low": "visor"},
//                "label_textures": [{"image": "labels.png",   // relative to the AOI file
//                                    "material": "LeatherPartsMat",  // optional: only parts of this material
//                                    "labels": {"#ff0000": "strap", "#00ff00": "buckle"}}]}]}
// Label-texture keys are "#rrggbb" colours, or grey levels "0".."255" for a greyscale image.
// A hit takes the first label found: label texture, then the nearest labelled node (the hit
// part's node, its parent, …), then the mesh, then the model's default; none: "".
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct LabelTexture {
    std::string source;  // the image file, for messages
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint32_t> values;  // per pixel, row-major from the top (glTF UV v = 0): grey level or 0xRRGGBB
    bool greyscale = false;
    std::string material;  // only parts of this material; empty: every part with UVs
    std::map<std::uint32_t, std::string> labels;  // pixel value → AOI label

    // The pixel at a UV (nearest, repeating as the glTF default sampler does).
    std::uint32_t value_at(const Eigen::Vector2d& uv) const;
};

struct AoiLabels {
    std::string default_label;
    std::map<std::string, std::string> nodes;   // node name → label
    std::map<std::string, std::string> meshes;  // mesh name → label
    std::vector<LabelTexture> textures;

    // The AOI label of a hit on `primitive` at texture coordinate `uv` of `model`.
    std::string label(const SceneData& model, std::uint32_t primitive, const Eigen::Vector2d& uv) const;
    // Every distinct label these definitions can give.
    std::vector<std::string> all_labels() const;
    // Throws a4d::Error when a node, mesh or material named here is not in the model (a typo
    // would otherwise leave an AOI silently empty); the message lists what the model has.
    void check_against(const SceneData& model, const std::string& what) const;
};

// A model's AOIs from its own structure: every named node is labelled with its name (a hit
// takes the name of the nearest named node above its part), as users name the parts of a map in
// their scanning and modelling tools. Unnamed models get none.
AoiLabels aois_from_node_names(const SceneData& model);

// Reads an AOI file; throws a4d::Error naming the file and the entry when it is malformed or
// a label texture cannot be read.
std::map<std::string, AoiLabels> read_aoi_file(const std::string& path);

}  // namespace a4d
