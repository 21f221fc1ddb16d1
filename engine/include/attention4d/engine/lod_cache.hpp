// Simplified nodes (mesh_lod.hpp) cost seconds for a scan of a million triangles, and a map is
// tracked against many times (every recording of a study). They are kept in a cache folder under
// a hash of everything they are made from — every part's vertices, indices and ranges, the LOD
// options and the format's version — so a changed map never meets an old file. A file that is
// damaged, cut short or of another version is rebuilt and written again, never trusted.
#pragma once

#include <filesystem>

#include "attention4d/engine/mesh_lod.hpp"

namespace a4d {

// A4D_CACHE_DIR when set (empty: no cache), else $XDG_CACHE_HOME/attention4d, else
// $HOME/.cache/attention4d; empty when there is none of these.
std::filesystem::path default_cache_folder();

struct CachedLods {
    PartLods lods;
    bool from_cache = false;  // read from the folder rather than built
};

// The model's simplified nodes from `folder` (its lod/ subfolder) when a file of the same content
// is there, else built and written there (a folder that cannot be written is no error: the nodes
// are just not kept). An empty folder: always built.
CachedLods cached_part_lods(const SceneData& scene, const std::filesystem::path& folder, const LodOptions& options = {});

}  // namespace a4d
