#include "attention4d/engine/lod_cache.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <system_error>
#include <unistd.h>

namespace a4d {

namespace {

// The layout of the file and of what build_part_lods makes: a new one whenever either changes,
// so that files of the old one are rebuilt.
constexpr char kMagic[8] = {'A', '4', 'D', 'L', 'O', 'D', '0', '1'};

// 64-bit FNV-1a over 8-byte words (the model's arrays are tens of megabytes: a word at a time).
class ContentHash {
public:
    void add(const void* data, std::size_t bytes) {
        const auto* p = static_cast<const unsigned char*>(data);
        std::size_t i = 0;
        for (; i + 8 <= bytes; i += 8) {
            std::uint64_t word;
            std::memcpy(&word, p + i, 8);
            mix(word);
        }
        std::uint64_t tail = 0;
        if (bytes > i) std::memcpy(&tail, p + i, bytes - i);
        mix(tail ^ (std::uint64_t(bytes) << 56));
    }
    template <typename T>
    void add_value(const T& value) { add(&value, sizeof value); }
    std::uint64_t value() const { return hash_; }

private:
    void mix(std::uint64_t word) {
        hash_ ^= word;
        hash_ *= 0x100000001B3ull;
        hash_ ^= hash_ >> 29;
    }
    std::uint64_t hash_ = 0xCBF29CE484222325ull;
};

std::uint64_t content_key(const SceneData& scene, const LodOptions& options) {
    ContentHash hash;
    hash.add(kMagic, sizeof kMagic);
    hash.add_value(options.min_part_triangles);
    hash.add_value(options.reduction);
    hash.add(scene.vertices.data(), scene.vertices.size() * sizeof(Vertex));
    hash.add(scene.indices.data(), scene.indices.size() * sizeof(std::uint32_t));
    for (const Part& part : scene.parts) {
        hash.add_value(part.first_index);
        hash.add_value(part.index_count);
        hash.add_value(part.vertex_offset);
        hash.add_value(part.vertex_count);
        hash.add_value(part.skin);
        hash.add_value(static_cast<std::uint64_t>(part.clusters.size()));
        hash.add_value(part.clusters.empty() ? 0u : part.clusters.front().triangle_count);
        hash.add_value(static_cast<std::uint64_t>(part.cluster_levels.size()));
    }
    return hash.value();
}

template <typename T>
void put(std::ostream& out, const T& value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

template <typename T>
bool get(std::istream& in, T& value) {
    return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof value));
}

void write_lods(const std::filesystem::path& path, std::uint64_t key, const PartLods& lods) {
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (error) return;
    // Written beside, then renamed: a reader never sees half a file, two runs never mix theirs.
    const std::filesystem::path partial = path.string() + "." + std::to_string(::getpid()) + ".partial";
    {
        std::ofstream out(partial, std::ios::binary);
        if (!out) return;
        out.write(kMagic, sizeof kMagic);
        put(out, key);
        put(out, lods.source_triangles);
        put(out, static_cast<std::uint64_t>(lods.parts.size()));
        for (const PartLod& part : lods.parts) {
            put(out, part.first_level);
            put(out, static_cast<std::uint64_t>(part.levels.size()));
            for (const std::vector<LodNode>& level : part.levels) {
                put(out, static_cast<std::uint64_t>(level.size()));
                out.write(reinterpret_cast<const char*>(level.data()), std::streamsize(level.size() * sizeof(LodNode)));
            }
        }
        put(out, static_cast<std::uint64_t>(lods.indices.size()));
        out.write(reinterpret_cast<const char*>(lods.indices.data()), std::streamsize(lods.indices.size() * sizeof(std::uint32_t)));
        if (!out) {
            out.close();
            std::filesystem::remove(partial, error);
            return;
        }
    }
    std::filesystem::rename(partial, path, error);
    if (error) std::filesystem::remove(partial, error);
}

// The file's nodes when it is whole and fits the model (every count and index in range), else false.
bool read_lods(const std::filesystem::path& path, std::uint64_t key, const SceneData& scene, PartLods& lods) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    char magic[sizeof kMagic];
    std::uint64_t stored_key = 0, part_count = 0, index_count = 0;
    if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0) return false;
    if (!get(in, stored_key) || stored_key != key || !get(in, lods.source_triangles) || !get(in, part_count)) return false;
    if (part_count != scene.parts.size()) return false;
    lods.parts.assign(part_count, {});
    for (std::size_t p = 0; p < part_count; ++p) {
        PartLod& part = lods.parts[p];
        std::uint64_t levels = 0;
        if (!get(in, part.first_level) || !get(in, levels)) return false;
        if (levels > 0 && part.first_level + levels != scene.parts[p].cluster_levels.size()) return false;
        part.levels.resize(levels);
        for (std::size_t l = 0; l < levels; ++l) {
            std::uint64_t nodes = 0;
            if (!get(in, nodes) || nodes != scene.parts[p].cluster_levels[part.first_level + l].size()) return false;
            part.levels[l].resize(nodes);
            if (!in.read(reinterpret_cast<char*>(part.levels[l].data()), std::streamsize(nodes * sizeof(LodNode)))) return false;
        }
    }
    if (!get(in, index_count) || index_count > std::uint64_t(1) << 34) return false;
    lods.indices.resize(index_count);
    if (!in.read(reinterpret_cast<char*>(lods.indices.data()), std::streamsize(index_count * sizeof(std::uint32_t)))) return false;
    for (std::size_t p = 0; p < part_count; ++p) {
        for (const std::vector<LodNode>& level : lods.parts[p].levels) {
            for (const LodNode& node : level) {
                if (node.index_count % 3 != 0 || std::uint64_t(node.first_index) + node.index_count > index_count) return false;
                for (std::uint32_t i = node.first_index; i < node.first_index + node.index_count; ++i) {
                    if (lods.indices[i] >= scene.parts[p].vertex_count) return false;
                }
            }
        }
    }
    return true;
}

}  // namespace

std::filesystem::path default_cache_folder() {
    if (const char* folder = std::getenv("A4D_CACHE_DIR")) return folder;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "attention4d";
    if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "attention4d";
    return {};
}

CachedLods cached_part_lods(const SceneData& scene, const std::filesystem::path& folder, const LodOptions& options) {
    CachedLods out;
    bool any = false;
    for (const Part& part : scene.parts) any |= simplifies(part, options);
    if (folder.empty() || !any) {
        out.lods = build_part_lods(scene, options);
        return out;
    }
    const std::uint64_t key = content_key(scene, options);
    std::ostringstream name;
    name << std::hex << std::setw(16) << std::setfill('0') << key << ".lod";
    const std::filesystem::path path = folder / "lod" / name.str();
    if (read_lods(path, key, scene, out.lods)) {
        out.from_cache = true;
        return out;
    }
    out.lods = build_part_lods(scene, options);
    write_lods(path, key, out.lods);
    return out;
}

}  // namespace a4d
