#include "attention4d/objects/object_config.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "json_fields.hpp"

namespace a4d {

namespace {

double number_of(const nlohmann::json& j, const char* key, double fallback, const std::string& where) {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_number() || !std::isfinite(j[key].get<double>())) throw Error(where + ": \"" + key + "\" must be a number");
    return j[key].get<double>();
}

std::string string_of(const nlohmann::json& j, const char* key, const std::string& where, bool required) {
    if (!j.contains(key)) {
        if (required) throw Error(where + ": \"" + key + "\" is missing");
        return "";
    }
    if (!j[key].is_string() || j[key].get<std::string>().empty()) throw Error(where + ": \"" + key + "\" must be a non-empty string");
    return j[key].get<std::string>();
}

void check_keys(const nlohmann::json& j, const std::set<std::string>& known, const std::string& where) {
    for (const auto& [key, value] : j.items()) {
        if (!known.count(key)) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            throw Error(where + ": unknown key \"" + key + "\" (known: " + list + ")");
        }
    }
}

void read_tags(const nlohmann::json& j, const std::string& where, PoseSourceSpec& spec) {
    if (j.contains("family")) spec.family = string_of(j, "family", where, true);
    if (j.contains("transfer")) spec.transfer = transfer_curve_named(string_of(j, "transfer", where, true), where + ".transfer");
    spec.tag_size = number_of(j, "tag_size", 0, where);
    if (!(spec.tag_size > 0)) throw Error(where + ": \"tag_size\" (the black square's edge, metres) must be positive");
    if (!j.contains("tags") || !j["tags"].is_array() || j["tags"].empty()) {
        throw Error(where + ": \"tags\" must list the tags on the object: [{\"id\": N, \"object_from_tag\": [...]}]");
    }
    std::set<int> ids;
    for (std::size_t t = 0; t < j["tags"].size(); ++t) {
        const nlohmann::json& tag = j["tags"][t];
        const std::string at = where + ".tags[" + std::to_string(t) + "]";
        if (!tag.is_object() || !tag.contains("id") || !tag["id"].is_number_integer()) throw Error(at + " needs an integer \"id\"");
        TagMount mount;
        mount.id = tag["id"].get<int>();
        if (!ids.insert(mount.id).second) throw Error(at + ": tag " + std::to_string(mount.id) + " is listed twice");
        if (tag.contains("object_from_tag")) mount.object_from_tag = json_fields::pose(tag["object_from_tag"], at + ".object_from_tag");
        spec.tags.push_back(mount);
    }
}

PoseSourceSpec read_pose_source(const nlohmann::json& j, const std::filesystem::path& folder, const std::string& name,
                                const std::string& where) {
    if (!j.is_object()) throw Error(where + " must be an object with \"source\"");
    PoseSourceSpec spec;
    const std::string source = string_of(j, "source", where, true);
    spec.max_gap_s = number_of(j, "max_gap_s", spec.max_gap_s, where);
    spec.smoothing_s = number_of(j, "smoothing_s", 0, where);
    if (!(spec.max_gap_s > 0) || spec.smoothing_s < 0) throw Error(where + ": \"max_gap_s\" must be positive, \"smoothing_s\" not negative");
    if (source == "fixed") {
        check_keys(j, {"source", "world_from_object", "family", "tag_size", "tags", "transfer"}, where);
        spec.source = ObjectPoseSource::fixed;
        if (!j.contains("world_from_object")) throw Error(where + ": a fixed pose needs \"world_from_object\"");
        spec.world_from_object = json_fields::pose(j["world_from_object"], where + ".world_from_object");
        // Tags on a fixed object anchor the map: seen in a frame, they give the camera's pose.
        if (j.contains("tags")) read_tags(j, where, spec);
    } else if (source == "stream") {
        check_keys(j, {"source", "file", "object", "max_gap_s", "smoothing_s"}, where);
        spec.source = ObjectPoseSource::stream;
        spec.stream_file = (folder / string_of(j, "file", where, true)).string();
        spec.stream_object = j.contains("object") ? string_of(j, "object", where, true) : name;
    } else if (source == "apriltag") {
        check_keys(j, {"source", "family", "tag_size", "tags", "max_gap_s", "smoothing_s", "predict_s", "transfer"}, where);
        spec.source = ObjectPoseSource::apriltag;
        spec.predict_s = number_of(j, "predict_s", spec.predict_s, where);
        if (spec.predict_s < 0) throw Error(where + ": \"predict_s\" (seconds an unseen object is carried on) must not be negative");
        read_tags(j, where, spec);
    } else if (source == "animation") {
        check_keys(j, {"source", "clip", "world_from_object", "start_s", "speed", "loop"}, where);
        spec.source = ObjectPoseSource::animation;
        if (j.contains("clip")) {
            if (j["clip"].is_number_integer()) {
                spec.clip = std::to_string(j["clip"].get<int>());
            } else {
                spec.clip = string_of(j, "clip", where, true);
            }
        }
        if (j.contains("world_from_object")) spec.world_from_object = json_fields::pose(j["world_from_object"], where + ".world_from_object");
        spec.start_s = number_of(j, "start_s", 0, where);
        spec.speed = number_of(j, "speed", 1, where);
        if (j.contains("loop")) {
            if (!j["loop"].is_boolean()) throw Error(where + ": \"loop\" must be true or false");
            spec.loop = j["loop"].get<bool>();
        }
    } else if (source == "joints") {
        check_keys(j, {"source", "file", "object", "max_gap_s"}, where);
        spec.source = ObjectPoseSource::joints;
        spec.stream_file = (folder / string_of(j, "file", where, true)).string();
        spec.stream_object = j.contains("object") ? string_of(j, "object", where, true) : name;
    } else {
        throw Error(where + ": unknown pose source \"" + source + "\" (known: fixed, stream, apriltag, animation, joints)");
    }
    return spec;
}

}  // namespace

std::vector<ObjectSpec> read_objects_file(const std::string& path) {
    const nlohmann::json root = read_json_file(path, "objects file");
    if (!root.is_object() || !root.contains("objects") || !root["objects"].is_array()) {
        throw Error(path + ": an objects file is an object with \"objects\", an array");
    }
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    std::map<std::string, std::uint8_t> categories{{"map", 1}, {"object", 2}, {"human", 3}};
    std::set<std::string> names;
    std::vector<ObjectSpec> out;
    for (std::size_t i = 0; i < root["objects"].size(); ++i) {
        const nlohmann::json& j = root["objects"][i];
        std::string where = path + ": objects[" + std::to_string(i) + "]";
        if (!j.is_object()) throw Error(where + " must be an object");
        ObjectSpec spec;
        spec.name = string_of(j, "name", where, true);
        where += " ('" + spec.name + "')";
        check_keys(j, {"name", "model", "category", "visible", "aoi", "node_aois", "wearer", "pose"}, where);
        if (!names.insert(spec.name).second) throw Error(where + ": the name is used twice");
        spec.model = (folder / string_of(j, "model", where, true)).string();
        if (!std::filesystem::exists(spec.model)) throw Error(where + ": model file " + spec.model + " does not exist");
        if (j.contains("category")) spec.category_name = string_of(j, "category", where, true);
        auto category = categories.find(spec.category_name);
        if (category == categories.end()) {
            if (categories.size() >= 255) throw Error(where + ": more than 255 categories");
            category = categories.emplace(spec.category_name, static_cast<std::uint8_t>(categories.size() + 1)).first;
        }
        spec.category = category->second;
        if (j.contains("visible")) {
            const nlohmann::json& v = j["visible"];
            if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() || v[0].get<double>() > v[1].get<double>()) {
                throw Error(where + ": \"visible\" must be [from, to] in seconds, from ≤ to");
            }
            spec.visible = std::make_pair(v[0].get<double>(), v[1].get<double>());
        }
        if (j.contains("aoi")) {
            spec.aoi_file = (folder / string_of(j, "aoi", where, true)).string();
            if (!std::filesystem::exists(spec.aoi_file)) throw Error(where + ": AOI file " + spec.aoi_file + " does not exist");
        }
        for (const auto& [key, flag] : {std::pair<const char*, bool*>{"node_aois", &spec.aois_from_node_names}, {"wearer", &spec.wearer}}) {
            if (!j.contains(key)) continue;
            if (!j[key].is_boolean()) throw Error(where + ": \"" + key + "\" must be true or false");
            *flag = j[key].get<bool>();
        }
        if (spec.aois_from_node_names && !spec.aoi_file.empty()) throw Error(where + ": give \"aoi\" or \"node_aois\", not both");
        if (!j.contains("pose")) throw Error(where + ": \"pose\" (its pose source) is missing");
        spec.pose = read_pose_source(j["pose"], folder, spec.name, where + ".pose");
        out.push_back(std::move(spec));
    }
    return out;
}

}  // namespace a4d
