#include "attention4d/pipeline/study_job_record.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

constexpr const char* kRecordName = "study_job.json";

void add_file(std::set<std::string>& files, const fs::path& path) {
    std::error_code error;
    if (fs::is_regular_file(path, error)) files.insert(fs::absolute(path).lexically_normal().string());
}

// Every string of the objects file that names a file beside it: its models, streams and AOI files.
void add_named_files(std::set<std::string>& files, const nlohmann::json& value, const fs::path& folder) {
    if (value.is_string()) {
        const fs::path named(value.get<std::string>());
        if (!named.empty()) add_file(files, named.is_absolute() ? named : folder / named);
    } else if (value.is_structured()) {
        for (const auto& item : value) add_named_files(files, item, folder);
    }
}

}  // namespace

nlohmann::json recording_inputs(const StudyRecording& recording) {
    std::set<std::string> files;
    std::error_code error;
    for (fs::recursive_directory_iterator it(recording.folder, error), end; !error && it != end; it.increment(error)) {
        add_file(files, it->path());
    }
    for (const char* option : {"map", "map-aoi", "camera"}) {
        if (recording.options.contains(option) && recording.options[option].is_string()) add_file(files, recording.options[option].get<std::string>());
    }
    if (recording.options.contains("objects")) {
        const std::string objects = recording.options["objects"].get<std::string>();
        add_file(files, objects);
        add_named_files(files, read_json_file(objects, "objects file"), fs::path(objects).parent_path());
    }
    nlohmann::json inputs = nlohmann::json::array();
    for (const std::string& file : files) {
        const auto size = fs::file_size(file, error);
        const auto written = std::chrono::file_clock::to_sys(fs::last_write_time(file, error));
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(written.time_since_epoch()).count();  // since 1970
        inputs.push_back({file, error ? 0 : size, error ? 0 : ns});
    }
    return inputs;
}

nlohmann::json job_record(const StudyRecording& recording, const std::string& state, const std::string& error,
                          const nlohmann::json& settings, const nlohmann::json& inputs) {
    nlohmann::json record;
    record["participant"] = recording.participant;
    record["recording"] = recording.name;
    record["state"] = state;
    if (!error.empty()) record["error"] = error;
    record["settings"] = settings;
    record["inputs"] = inputs;
    return record;
}

nlohmann::json read_job_record(const std::string& out_folder) {
    const std::string path = out_folder + "/" + kRecordName;
    if (!fs::exists(path)) return nullptr;
    nlohmann::json record = read_json_file(path, "study job record");
    if (!record.is_object() || !record.contains("state")) throw Error(path + ": not a study job record (no \"state\")");
    return record;
}

void write_job_record(const std::string& out_folder, const nlohmann::json& record) {
    fs::create_directories(out_folder);
    write_json_file(out_folder + "/" + kRecordName, record);
}

}  // namespace a4d
