// A model on the CPU: what a glTF file (or a procedural generator) describes, flattened into one
// vertex and index array and a list of parts, each a glTF primitive placed by its node. The GPU
// copy is built from it; the CPU copy stays for exact ray–triangle work and for naming hits.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace a4d {

// Matches the vertex input of shaders/id_pass.vert.
struct Vertex {
    float position[3];
    float uv[2];
    // RGBA8, R in the low byte; white when the model has no vertex colours. RGB are sRGB code
    // values, as a texture holds them (the shader turns them into light), not glTF's linear
    // COLOR_0: eight bits of light leave shadows a few steps (an sRGB 20 is linear 1.8/255),
    // which drew a scan's dark vertex colours as a patchwork. Alpha is linear.
    std::uint32_t color;
};
static_assert(sizeof(Vertex) == 24);

struct TextureImage {
    std::string name;
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4
};

struct Material {
    std::string name;
    Eigen::Vector4f base_color_factor = Eigen::Vector4f::Ones();
    int base_color_texture = -1;  // index into SceneData::textures
    // glTF's doubleSided (false when a file leaves it out): a single-sided surface seen from
    // behind is not drawn in the images a camera would see (RenderView::cull_back_faces).
    bool double_sided = false;
};

// One page of a model's ID texture. Texel ids of the page are base + row * width + column; a
// page of a part without UVs numbers its triangles instead (width = triangle count, height = 1).
// The page's grid spans the whole UV range its parts use, [uv_origin, uv_origin + uv_extent]
// (whole numbers), not just [0, 1]: a texture repeated across a floor then gets distinct texels
// on every repeat, so attention on one tile does not appear on all of them.
struct TexelPage {
    std::uint32_t base = 0;
    std::uint32_t width = 0, height = 0;
    int material = -1;
    bool per_triangle = false;
    Eigen::Vector2f uv_origin = Eigen::Vector2f::Zero();
    Eigen::Vector2f uv_extent = Eigen::Vector2f::Ones();

    // The texel id at a UV of one of the page's parts (what the ID pass writes there).
    std::uint32_t texel_at(const Eigen::Vector2d& uv) const;
};

// A run of a part's triangles with its own bounds, so the renderer can cull pieces of a large
// mesh (a 1M-triangle map seen through a 32×32 gaze window draws only the clusters in view).
struct Cluster {
    std::uint32_t first_triangle = 0;  // within the part
    std::uint32_t triangle_count = 0;
    Eigen::AlignedBox3d bounds;        // in part coordinates
};

struct Part {
    std::uint32_t first_index = 0;   // into SceneData::indices
    std::uint32_t index_count = 0;   // a multiple of 3 (triangle lists only)
    std::int32_t vertex_offset = 0;  // added to every index of the part
    std::uint32_t vertex_count = 0;
    std::uint32_t triangle_offset = 0;  // primitive ids of this part start here (unique in the model)
    int material = -1;
    int node = -1;
    int mesh = -1;  // index into SceneData::mesh_names (-1: a generated part)
    int skin = -1;  // index into SceneData::skins: the part deforms with that skin's joints
    std::uint32_t texel_page = 0;
    bool has_uv = false;
    Eigen::Matrix4d model_from_part = Eigen::Matrix4d::Identity();  // the node's world transform
    Eigen::AlignedBox3d bounds;  // of the part's vertices, in part coordinates
    std::vector<Cluster> clusters;  // consecutive runs of triangles covering the part
    // Bounds of runs of clusters, level by level: node i of level 0 covers clusters
    // [i·kClusterFanout, (i+1)·kClusterFanout), node i of level k covers nodes of level k − 1 the
    // same way; the last level has one node. Culling descends from the top instead of testing
    // every cluster (a 1M-triangle part has thousands). Empty for a part of one cluster.
    std::vector<std::vector<Eigen::AlignedBox3d>> cluster_levels;
};

// Where one source mesh's triangles and vertices lie in SceneData's arrays: a mesh that several
// nodes place is copied once and drawn by a part per node.
struct MeshSpan {
    std::uint32_t first_index = 0, index_count = 0;
    std::uint32_t vertex_offset = 0, vertex_count = 0;
};

// The part that draws `span` where a node places it (model_from_part: the node's world transform).
Part part_of_span(const MeshSpan& span, int material, int node, int mesh, bool has_uv, const Eigen::Matrix4d& model_from_part);

inline constexpr std::uint32_t kClusterFanout = 8;
inline constexpr std::uint32_t kDefaultClusterTriangles = 16;

struct Node {
    std::string name;
    int parent = -1;
    Eigen::Matrix4d model_from_node = Eigen::Matrix4d::Identity();  // in the rest pose
    // The local transform, parent_from_node = T · R · S, which animations drive (glTF's TRS; a
    // node given as a matrix keeps it in `local` and is not animated).
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    bool has_matrix = false;
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
};

// Per vertex of a skinned part: up to four joints (indices into its skin's joint list) and
// their weights (summing to 1).
struct VertexSkin {
    std::uint16_t joints[4] = {0, 0, 0, 0};
    float weights[4] = {0, 0, 0, 0};
};
static_assert(sizeof(VertexSkin) == 24);

struct Skin {
    std::string name;
    std::vector<int> joints;                     // node indices
    std::vector<Eigen::Matrix4d> inverse_bind;   // per joint: joint_from_model in the bind pose
};

// A glTF animation clip: keyframed node translations, rotations and scales.
struct AnimationSampler {
    enum class Interpolation { linear, step, cubic_spline };
    Interpolation interpolation = Interpolation::linear;
    std::vector<double> times;
    // Per keyframe one value (xyz or quaternion xyzw); cubic splines store in-tangent, value,
    // out-tangent for each keyframe.
    std::vector<Eigen::Vector4d> values;
};

struct AnimationChannel {
    enum class Path { translation, rotation, scale };
    int node = -1;
    Path path = Path::translation;
    int sampler = -1;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    double duration = 0;  // the last keyframe's time
};

struct SceneData {
    std::string source;  // file it was loaded from, or the generator's name
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<Part> parts;
    std::vector<Material> materials;
    std::vector<TextureImage> textures;
    std::vector<Node> nodes;
    std::vector<std::string> mesh_names;  // of the glTF meshes, by index
    std::vector<Skin> skins;
    std::vector<VertexSkin> vertex_skins;  // parallel to `vertices` when any part is skinned, else empty
    std::vector<Animation> animations;
    std::vector<TexelPage> texel_pages;
    std::uint32_t triangle_count = 0;
    std::uint32_t texel_count = 0;  // total over all pages
    std::vector<std::string> warnings;  // what the loader skipped (points, lines, unknown extensions)
    // For each triangle slot of `indices`, the triangle's index in its source primitive (the
    // glTF file's order): large parts are re-ordered spatially for culling (finalize_parts).
    std::vector<std::uint32_t> source_triangle_of_slot;

    // Bounds of the whole model in model coordinates.
    Eigen::AlignedBox3d bounds() const;
    // The index, in its source primitive's own order, of the triangle a primitive id names.
    std::uint32_t source_triangle(std::uint32_t primitive_id) const;
    // The part a primitive id (triangle) belongs to; null when out of range.
    const Part* part_of(std::uint32_t primitive_id) const;
    // The three model-space vertices of a primitive id (triangle), and its part; false when out of range.
    bool triangle(std::uint32_t primitive_id, Eigen::Vector3d corners[3], const Part** part = nullptr) const;
};

// Lays out the ID-texture pages of a model once its parts and materials are known: one page per
// part with UVs (its UV range, whole tiles, at the density of its material's base-colour
// texture, or of `default_page_size` when it has none; each side capped at `max_page_size`;
// halved until the model's ids fit in 32 bits), and one per-triangle page for each part without
// UVs. Sets Part::texel_page, SceneData::texel_pages and texel_count; throws a4d::Error when the
// ids would not fit in 32 bits.
void assign_texel_pages(SceneData& scene, std::uint32_t default_page_size = 512, std::uint32_t max_page_size = 4096);

// Fills Part::bounds, clusters and triangle offsets from the vertex/index data (after parts are
// listed). Parts with more than `cluster_triangles` triangles are first re-ordered along a Morton
// curve of their centroids (source_triangle() still gives the original order), then cut into
// clusters of that many consecutive triangles, each compact in space, with a tree of their bounds.
// Small clusters let a one-pixel gaze window draw few triangles; the renderer merges runs of
// consecutive visible clusters into one draw, so a full view still costs a few draws per part.
void finalize_parts(SceneData& scene, std::uint32_t cluster_triangles = kDefaultClusterTriangles);

// Rebuilds Part::cluster_levels from the clusters' bounds (after they change, as when posed).
void build_cluster_tree(Part& part);

}  // namespace a4d
