#include "attention4d/pipeline/study_file.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/pipeline/process_arguments.hpp"
#include "attention4d/recordings/recording.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// Options the study sets itself, or that name a run's place: never in a study's "options".
const char* const kStudyOwnedOptions[] = {"recording", "map", "objects", "map-aoi", "out", "resume", "config", "initial-pose"};
// Options whose value is a path, resolved like the study's other paths.
const char* const kPathOptions[] = {"camera"};

// Checks that `object` (a JSON object, at `where`) has no key but `known`.
void check_keys(const nlohmann::json& object, const std::string& where, std::initializer_list<const char*> known) {
    if (!object.is_object()) throw Error(where + ": must be a JSON object");
    for (const auto& item : object.items()) {
        const std::string& key = item.key();  // a name, not a structured binding: the lambda below captures it
        if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
            std::string list;
            for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string("\"") + k + "\"";
            throw Error(where + ": unknown key \"" + key + "\" (known: " + list + ")");
        }
    }
}

std::string text_value(const nlohmann::json& object, const char* key, const std::string& where, bool required) {
    if (!object.contains(key)) {
        if (required) throw Error(where + ": \"" + key + "\" is required");
        return {};
    }
    const nlohmann::json& value = object[key];
    if (!value.is_string() || value.get<std::string>().empty()) throw Error(where + ": \"" + key + "\" must be a non-empty string");
    return value.get<std::string>();
}

// A path of the study file, relative to its folder unless absolute.
std::string resolved(const fs::path& folder, const std::string& path) {
    if (path.empty() || path == "demo") return path;
    const fs::path p(path);
    return (p.is_absolute() ? p : folder / p).lexically_normal().string();
}

// Ids become folder names (OUT/recordings/P/R) and Snakemake wildcards.
void check_id(const std::string& id, const std::string& where) {
    const bool ok = !id.empty() && id != "." && id != ".." && std::all_of(id.begin(), id.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
    });
    if (!ok) throw Error(where + ": \"id\" must be letters, digits, '.', '-' and '_' (it names a folder), got \"" + id + "\"");
}

std::map<std::string, std::string> read_labels(const nlohmann::json& object, const std::string& where) {
    std::map<std::string, std::string> labels;
    if (!object.contains("labels")) return labels;
    const nlohmann::json& given = object["labels"];
    if (!given.is_object()) throw Error(where + ": \"labels\" must be an object of names and values ({\"condition\": \"A\"})");
    for (const auto& [key, value] : given.items()) {
        if (key.empty() || key == "participant" || key == "recording") {
            throw Error(where + ": label \"" + key + "\" is not allowed (the tables' own columns are participant and recording)");
        }
        if (value.is_string()) {
            labels[key] = value.get<std::string>();
        } else if (value.is_number() || value.is_boolean()) {
            labels[key] = value.dump();
        } else {
            throw Error(where + ": label \"" + key + "\" must be a string or a number");
        }
    }
    return labels;
}

StudyResources read_resources(const nlohmann::json& object, const std::string& where, StudyResources resources) {
    if (!object.contains("resources")) return resources;
    const std::string at = where + ": \"resources\"";
    check_keys(object["resources"], at, {"threads", "memory_mb"});
    for (const auto& [key, target] : {std::pair<const char*, int*>{"threads", &resources.threads}, {"memory_mb", &resources.memory_mb}}) {
        if (!object["resources"].contains(key)) continue;
        const nlohmann::json& value = object["resources"][key];
        if (!value.is_number_integer() || value.get<long long>() < 1 || value.get<long long>() > 1'000'000'000) {
            throw Error(at + ": \"" + key + "\" must be a positive whole number");
        }
        *target = value.get<int>();
    }
    return resources;
}

// The "options" of the study or of a recording: a4d process's options by long name.
nlohmann::json read_options(const nlohmann::json& object, const std::string& where, const fs::path& folder) {
    if (!object.contains("options")) return nlohmann::json::object();
    nlohmann::json options = object["options"];
    if (!options.is_object()) throw Error(where + ": \"options\" must be an object of a4d process options ({\"tracking-width\": 320})");
    for (const char* key : kStudyOwnedOptions) {
        if (options.contains(key)) {
            throw Error(where + ": \"options\" cannot set \"" + key + "\": the study file's own keys do (docs/study.md)");
        }
    }
    for (const char* key : kPathOptions) {
        if (options.contains(key) && options[key].is_string()) options[key] = resolved(folder, options[key].get<std::string>());
    }
    return options;
}

std::string pose_text(const nlohmann::json& value, const std::string& where) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_array() && value.size() == 7 && std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_number(); })) {
        std::string text;
        for (const auto& v : value) {
            if (!text.empty()) text += ' ';
            text += v.dump();
        }
        return text;
    }
    throw Error(where + ": a pose is \"tx ty tz qx qy qz qw\" or an array of those seven numbers");
}

// The folder exists and can be read (else this throws), and a reader knows it (its metadata read,
// nothing decoded; else `problem` says why).
void check_recording_folder(StudyRecording& recording, const std::string& where) {
    std::error_code error;
    if (!fs::is_directory(recording.folder, error)) throw Error(where + ": recording folder " + recording.folder + " does not exist");
    fs::directory_iterator listing(recording.folder, error);
    if (error) throw Error(where + ": recording folder " + recording.folder + " cannot be read (" + error.message() + ")");
    RecordingOptions options;
    if (recording.options.contains("camera")) options.camera_file = recording.options["camera"].get<std::string>();
    try {
        recording.duration_s = open_recording(recording.folder, options)->duration_s().value_or(0.0);
    } catch (const Error& e) {
        recording.problem = e.what();
    }
}

// Whether `only` ("", "PARTICIPANT" or "PARTICIPANT/RECORDING") names the recording.
bool is_selected(const StudyRecording& recording, const std::string& only) {
    if (only.empty()) return true;
    const std::size_t slash = only.find('/');
    const std::string name = slash == std::string::npos ? std::string() : only.substr(slash + 1);
    return recording.participant == only.substr(0, slash) && (name.empty() || recording.name == name);
}

// "joint_recordings": each names its wearers' recordings as "PARTICIPANT/RECORDING".
std::vector<JointRecording> read_joint_recordings(const nlohmann::json& file, const std::string& path, const fs::path& folder,
                                                  const std::vector<StudyRecording>& recordings) {
    std::vector<JointRecording> out;
    if (!file.contains("joint_recordings")) return out;
    if (!file["joint_recordings"].is_array()) throw Error(path + ": \"joint_recordings\" must be an array");
    std::set<std::string> ids;
    for (std::size_t j = 0; j < file["joint_recordings"].size(); ++j) {
        const nlohmann::json& entry = file["joint_recordings"][j];
        std::string where = path + ": joint_recordings[" + std::to_string(j) + "]";
        check_keys(entry, where, {"id", "sync_event", "joint_attention_lag_s", "wearers"});
        JointRecording joint;
        joint.id = text_value(entry, "id", where, true);
        where += " (\"" + joint.id + "\")";
        check_id(joint.id, where);
        if (!ids.insert(joint.id).second) throw Error(where + ": joint recording \"" + joint.id + "\" is listed twice");
        joint.sync_event = text_value(entry, "sync_event", where, false);
        if (entry.contains("joint_attention_lag_s")) {
            const nlohmann::json& lag = entry["joint_attention_lag_s"];
            if (!lag.is_number() || !(lag.get<double>() >= 0) || lag.get<double>() > 60) {
                throw Error(where + ": \"joint_attention_lag_s\" must be seconds between 0 and 60");
            }
            joint.joint_attention_lag_s = lag.get<double>();
        }
        if (!entry.contains("wearers") || !entry["wearers"].is_array() || entry["wearers"].size() < 2) {
            throw Error(where + ": \"wearers\" must be an array of two or more");
        }
        std::set<std::string> names;
        std::set<std::size_t> used;
        for (std::size_t w = 0; w < entry["wearers"].size(); ++w) {
            const nlohmann::json& given = entry["wearers"][w];
            std::string at = where + ": wearers[" + std::to_string(w) + "]";
            check_keys(given, at, {"recording", "name", "model", "aoi", "head_joint", "eyes", "offset_s"});
            JointWearer wearer;
            const std::string key = text_value(given, "recording", at, true);
            const auto found = std::find_if(recordings.begin(), recordings.end(), [&](const StudyRecording& r) { return r.key() == key; });
            if (found == recordings.end()) throw Error(at + ": no recording \"" + key + "\" in the study (name it PARTICIPANT/RECORDING)");
            wearer.recording = static_cast<std::size_t>(found - recordings.begin());
            if (!used.insert(wearer.recording).second) throw Error(at + ": recording \"" + key + "\" is already a wearer of this joint recording");
            wearer.name = given.contains("name") ? text_value(given, "name", at, true) : found->participant;
            at += " (\"" + wearer.name + "\")";
            if (!names.insert(wearer.name).second) throw Error(at + ": two wearers are named \"" + wearer.name + "\"");
            wearer.model = resolved(folder, text_value(given, "model", at, false));
            wearer.aoi = resolved(folder, text_value(given, "aoi", at, false));
            for (const auto& [name, file_path] : {std::pair<const char*, const std::string*>{"model", &wearer.model}, {"aoi", &wearer.aoi}}) {
                if (!file_path->empty() && !fs::is_regular_file(*file_path)) throw Error(at + ": \"" + name + "\": " + *file_path + " does not exist");
            }
            if (given.contains("head_joint")) wearer.head_joint = text_value(given, "head_joint", at, true);
            if (given.contains("eyes")) {
                const nlohmann::json& eyes = given["eyes"];
                if (!eyes.is_array() || eyes.size() != 3 || !std::all_of(eyes.begin(), eyes.end(), [](const auto& v) { return v.is_number(); })) {
                    throw Error(at + ": \"eyes\" must be [x, y, z]: the scene camera on the model in its rest pose, metres");
                }
                wearer.eyes = Eigen::Vector3d(eyes[0].get<double>(), eyes[1].get<double>(), eyes[2].get<double>());
            }
            if (given.contains("offset_s")) {
                if (!given["offset_s"].is_number()) throw Error(at + ": \"offset_s\" must be seconds");
                wearer.offset_s = given["offset_s"].get<double>();
            }
            if (joint.sync_event.empty() && w > 0 && !wearer.offset_s) {
                throw Error(at + ": without \"sync_event\", every wearer after the first needs \"offset_s\" (how their clock meets the first's)");
            }
            joint.wearers.push_back(std::move(wearer));
        }
        out.push_back(std::move(joint));
    }
    return out;
}

}  // namespace

Study read_study_file(const std::string& path, bool check_recordings, const std::string& only) {
    const nlohmann::json file = read_json_file(path, "study file");
    Study study;
    study.file = path;
    const fs::path folder = fs::absolute(path).parent_path();
    check_keys(file, path, {"name", "map", "objects", "map_aoi", "options", "resources", "participants", "joint_recordings"});
    study.name = file.contains("name") ? text_value(file, "name", path, false) : fs::path(path).stem().string();
    study.map = resolved(folder, text_value(file, "map", path, true));
    study.objects = resolved(folder, text_value(file, "objects", path, false));
    study.map_aoi = resolved(folder, text_value(file, "map_aoi", path, false));
    for (const auto& [key, file_path] : {std::pair<const char*, const std::string*>{"map", &study.map}, {"objects", &study.objects}, {"map_aoi", &study.map_aoi}}) {
        if (!file_path->empty() && *file_path != "demo" && !fs::is_regular_file(*file_path)) {
            throw Error(path + ": \"" + key + "\": " + *file_path + " does not exist");
        }
    }
    const nlohmann::json shared = read_options(file, path, folder);
    const StudyResources shared_resources = read_resources(file, path, {});
    if (!file.contains("participants") || !file["participants"].is_array() || file["participants"].empty()) {
        throw Error(path + ": \"participants\" must be a non-empty array");
    }
    std::set<std::string> label_keys;
    std::set<std::string> participant_ids;
    for (std::size_t p = 0; p < file["participants"].size(); ++p) {
        const nlohmann::json& participant = file["participants"][p];
        std::string where = path + ": participants[" + std::to_string(p) + "]";
        check_keys(participant, where, {"id", "labels", "options", "resources", "recordings"});
        const std::string id = text_value(participant, "id", where, true);
        where += " (\"" + id + "\")";
        check_id(id, where);
        if (!participant_ids.insert(id).second) throw Error(where + ": participant \"" + id + "\" is listed twice");
        study.participants.push_back(id);
        const std::map<std::string, std::string> participant_labels = read_labels(participant, where);
        nlohmann::json participant_options = shared;
        participant_options.update(read_options(participant, where, folder));
        const StudyResources participant_resources = read_resources(participant, where, shared_resources);
        if (!participant.contains("recordings") || !participant["recordings"].is_array() || participant["recordings"].empty()) {
            throw Error(where + ": \"recordings\" must be a non-empty array");
        }
        std::set<std::string> recording_ids;
        for (std::size_t r = 0; r < participant["recordings"].size(); ++r) {
            const nlohmann::json& entry = participant["recordings"][r];
            std::string at = where + ": recordings[" + std::to_string(r) + "]";
            check_keys(entry, at, {"id", "folder", "initial_pose", "hint", "labels", "options", "resources"});
            StudyRecording recording;
            recording.participant = id;
            recording.folder = resolved(folder, text_value(entry, "folder", at, true));
            recording.name = entry.contains("id") ? text_value(entry, "id", at, true) : fs::path(recording.folder).filename().string();
            at += " (\"" + recording.name + "\")";
            check_id(recording.name, at);
            if (!recording_ids.insert(recording.name).second) throw Error(at + ": recording \"" + recording.name + "\" is listed twice");
            recording.labels = participant_labels;
            for (auto& [key, value] : read_labels(entry, at)) recording.labels[key] = value;
            for (const auto& [key, value] : recording.labels) label_keys.insert(key);
            recording.resources = read_resources(entry, at, participant_resources);
            recording.options = participant_options;
            recording.options.update(read_options(entry, at, folder));
            if (entry.contains("initial_pose") && entry.contains("hint")) throw Error(at + ": give \"initial_pose\" or \"hint\", not both");
            if (entry.contains("initial_pose")) recording.options["initial-pose"] = pose_text(entry["initial_pose"], at + ": \"initial_pose\"");
            if (entry.contains("hint")) {
                const std::string hint_at = at + ": \"hint\"";
                check_keys(entry["hint"], hint_at, {"pose", "radius_m", "angle_deg", "candidates"});
                if (!entry["hint"].contains("pose")) throw Error(hint_at + ": \"pose\" is required");
                recording.options["initial-pose"] = pose_text(entry["hint"]["pose"], hint_at + ": \"pose\"");
                for (const auto& [key, option] : {std::pair<const char*, const char*>{"radius_m", "hint-radius"}, {"angle_deg", "hint-angle"},
                                                  {"candidates", "hint-candidates"}}) {
                    if (entry["hint"].contains(key)) recording.options[option] = entry["hint"][key];
                }
            }
            recording.options["recording"] = recording.folder;
            recording.options["map"] = study.map;
            if (!study.objects.empty()) recording.options["objects"] = study.objects;
            if (!study.map_aoi.empty()) recording.options["map-aoi"] = study.map_aoi;
            try {  // the options parse as a4d process parses them, or this names the recording
                recording_process_options(recording, ".");
            } catch (const Error& e) {
                throw Error(at + ": " + e.what());
            }
            if (check_recordings && is_selected(recording, only)) check_recording_folder(recording, at);
            study.recordings.push_back(std::move(recording));
        }
    }
    study.label_keys.assign(label_keys.begin(), label_keys.end());
    study.joint_recordings = read_joint_recordings(file, path, folder, study.recordings);
    return study;
}

std::vector<const StudyRecording*> select_recordings(const Study& study, const std::string& only) {
    std::vector<const StudyRecording*> selected;
    for (const StudyRecording& recording : study.recordings)
        if (is_selected(recording, only)) selected.push_back(&recording);
    if (selected.empty()) {
        throw Error(study.file + ": no recording \"" + only + "\" (--only takes PARTICIPANT or PARTICIPANT/RECORDING as the study file names them)");
    }
    return selected;
}

std::string recording_out_folder(const std::string& out, const StudyRecording& recording) {
    return (fs::path(out) / "recordings" / recording.participant / recording.name).string();
}

ProcessOptions recording_process_options(const StudyRecording& recording, const std::string& out_folder) {
    nlohmann::json options = recording.options;
    options["out"] = out_folder;
    return parse_process_options(options, "options");
}

}  // namespace a4d
