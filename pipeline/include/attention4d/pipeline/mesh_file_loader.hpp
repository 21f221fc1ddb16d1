// Maps as scanners and photogrammetry deliver them besides glTF: OBJ + MTL + texture atlases
// (Polycam, Matterport, Meshroom, RealityCapture) and PLY with per-vertex colour (Open3D,
// KinectFusion-style reconstructions), read through Assimp into the same CPU model a glTF
// becomes. Each named node, group or object keeps its name (AOIs by name, as for glTF); vertex
// colours become the base colour, a diffuse texture the base-colour texture.
#pragma once

#include <string>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

// Throws a4d::SceneLoadError naming the file and what is wrong with it: unreadable, no
// triangles (a point cloud), a texture named but missing or undecodable, a textured mesh
// without texture coordinates.
SceneData load_mesh_file(const std::string& path);

// Whether a path names a file load_mesh_file reads (by its extension: .obj, .ply, and the
// other formats Assimp knows), rather than glTF.
bool is_mesh_file(const std::string& path);

}  // namespace a4d
