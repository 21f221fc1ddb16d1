#include "attention4d/pipeline/study_aggregate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/core/row_file.hpp"
#include "attention4d/core/table_reader.hpp"
#include "attention4d/core/table_text.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/gaze/attention_export.hpp"
#include "attention4d/objects/object_config.hpp"
#include "attention4d/pipeline/attention_files.hpp"
#include "attention4d/pipeline/joint_recording.hpp"
#include "attention4d/pipeline/object_tables.hpp"
#include "attention4d/pipeline/report.hpp"
#include "attention4d/pipeline/run_record.hpp"
#include "attention4d/pipeline/scene_loading.hpp"
#include "attention4d/pipeline/study_job_record.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// A finished recording: what the group outputs are made of.
struct Member {
    const StudyRecording* recording = nullptr;
    std::string folder;
    nlohmann::json summary;
};

std::string label_header(const Study& study) {
    std::string header = "participant,recording";
    for (const std::string& key : study.label_keys) header += "," + csv_field(key);
    return header;
}

std::string label_fields(const Study& study, const StudyRecording& recording) {
    std::string fields = csv_field(recording.participant) + "," + csv_field(recording.name);
    for (const std::string& key : study.label_keys) {
        const auto label = recording.labels.find(key);
        fields += "," + (label == recording.labels.end() ? std::string() : csv_field(label->second));
    }
    return fields;
}

std::string joined(const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csv_field(fields[i]);
    return line;
}

// A recording's table: its header and rows, read whole (aoi_metrics.csv and fixations.csv are small).
struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::size_t column(const std::string& name, const std::string& path) const {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end()) throw Error(path + ": no column '" + name + "'");
        return static_cast<std::size_t>(it - header.begin());
    }
};

Table read_table(const std::string& path) {
    TableReader reader(path, "table (the recording's outputs are incomplete)");
    Table table{reader.header(), {}};
    for (std::vector<std::string> fields; reader.next(fields);) table.rows.push_back(fields);
    return table;
}

// Every member's `name` table in one, the label columns first.
void concatenate_table(const Study& study, const std::vector<Member>& members, const std::string& name, const std::string& out) {
    std::vector<std::string> header;
    std::optional<RowFile> file;
    for (const Member& member : members) {
        const std::string path = member.folder + "/" + name;
        const Table table = read_table(path);
        if (!file) {
            header = table.header;
            file.emplace(out + "/" + name, label_header(study) + "," + joined(header) + "\n");
        } else if (table.header != header) {
            throw Error(path + ": its columns differ from the other recordings' (made by another version of a4d?)");
        }
        const std::string prefix = label_fields(study, *member.recording) + ",";
        for (const auto& row : table.rows) file->append(prefix + joined(row) + "\n");
    }
    if (!file) file.emplace(out + "/" + name, label_header(study) + "\n");  // no recording finished: the header alone
    file->flush();
}

// What each recording's gaze_hits.csv is: concatenated, a study's would be gigabytes.
void write_gaze_hits_files(const Study& study, const std::vector<Member>& members, const std::string& out) {
    RowFile file(out + "/gaze_hits_files.csv", label_header(study) + ",file,rows\n");
    for (const Member& member : members) {
        const std::string relative = fs::relative(member.folder + "/gaze_hits.csv", out).generic_string();
        file.append(label_fields(study, *member.recording) + "," + csv_field(relative) + "," +
                    std::to_string(member.summary.value("gaze_rows", std::uint64_t{0})) + "\n");
    }
    file.flush();
}

// --- aoi_metrics_summary.csv ---

struct AoiKey {
    long long object_id = 0;
    std::string object, aoi;
    bool operator<(const AoiKey& o) const { return std::tie(object_id, object, aoi) < std::tie(o.object_id, o.object, o.aoi); }
};

// The metrics summarised, as aoi_metrics.csv names them; a recording without a row for an AOI
// had 0 of each but time to first fixation, which it has none of (the last).
constexpr std::array<const char*, 6> kMetrics = {"total_fixation_duration_ms", "fixation_count", "visits", "total_visit_duration_ms",
                                                 "percent_time_seen", "time_to_first_fixation_ms"};
constexpr std::size_t kFirstFixation = kMetrics.size() - 1;
using Metrics = std::array<double, kMetrics.size()>;

Metrics unseen() {
    Metrics m{};
    m[kFirstFixation] = std::nan("");
    return m;
}

std::map<AoiKey, Metrics> read_aoi_metrics(const std::string& path) {
    const Table table = read_table(path);
    const std::size_t id = table.column("object_id", path), object = table.column("object", path), aoi = table.column("aoi", path);
    std::array<std::size_t, kMetrics.size()> columns{};
    for (std::size_t m = 0; m < kMetrics.size(); ++m) columns[m] = table.column(kMetrics[m], path);
    std::map<AoiKey, Metrics> rows;
    for (const auto& row : table.rows) {
        Metrics metrics = unseen();
        for (std::size_t m = 0; m < kMetrics.size(); ++m) {
            if (row[columns[m]].empty()) continue;
            char* end = nullptr;
            metrics[m] = std::strtod(row[columns[m]].c_str(), &end);
            if (end == row[columns[m]].c_str()) throw Error(path + ": " + kMetrics[m] + " '" + row[columns[m]] + "' is not a number");
        }
        rows[{std::atoll(row[id].c_str()), row[object], row[aoi]}] = metrics;
    }
    return rows;
}

struct Statistics {
    double mean = std::nan(""), sd = std::nan(""), median = std::nan("");
};

Statistics statistics(std::vector<double> values) {
    Statistics s;
    if (values.empty()) return s;
    double sum = 0;
    for (double v : values) sum += v;
    s.mean = sum / double(values.size());
    if (values.size() > 1) {
        double squares = 0;
        for (double v : values) squares += (v - s.mean) * (v - s.mean);
        s.sd = std::sqrt(squares / double(values.size() - 1));  // the sample SD, as Pro Lab and Pupil Cloud report
    }
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
    return s;
}

void write_aoi_metrics_summary(const Study& study, const std::vector<Member>& members, const std::string& out) {
    std::vector<std::map<AoiKey, Metrics>> per_member;
    std::set<AoiKey> keys;
    for (const Member& member : members) {
        per_member.push_back(read_aoi_metrics(member.folder + "/aoi_metrics.csv"));
        for (const auto& [key, metrics] : per_member.back()) keys.insert(key);
    }
    // The groups: everyone, then each value of each label.
    std::vector<std::pair<std::string, std::string>> groups{{"all", ""}};
    for (const std::string& label : study.label_keys) {
        std::set<std::string> values;
        for (const Member& member : members) {
            const auto it = member.recording->labels.find(label);
            if (it != member.recording->labels.end()) values.insert(it->second);
        }
        for (const std::string& value : values) groups.emplace_back(label, value);
    }
    std::string header = "group_by,group,object_id,object,aoi,participants,recordings,participants_fixated";
    for (const char* metric : kMetrics) header += std::string(",") + metric + "_mean," + metric + "_sd," + metric + "_median";
    RowFile file(out + "/aoi_metrics_summary.csv", header + "\n");
    for (const auto& [label, value] : groups) {
        std::vector<std::size_t> in_group;
        for (std::size_t i = 0; i < members.size(); ++i) {
            const auto& labels = members[i].recording->labels;
            const auto it = labels.find(label);
            if (label == "all" ? true : it != labels.end() && it->second == value) in_group.push_back(i);
        }
        for (const AoiKey& key : keys) {
            // Per participant: the mean over their recordings in the group.
            std::array<std::vector<double>, kMetrics.size()> per_participant;
            std::size_t participants = 0;
            for (const std::string& participant : study.participants) {
                Metrics sum{};
                std::size_t recordings = 0, fixated = 0;
                double first_fixation = 0;
                for (std::size_t i : in_group) {
                    if (members[i].recording->participant != participant) continue;
                    const auto row = per_member[i].find(key);
                    const Metrics m = row == per_member[i].end() ? unseen() : row->second;
                    for (std::size_t k = 0; k < kFirstFixation; ++k) sum[k] += m[k];
                    if (std::isfinite(m[kFirstFixation])) first_fixation += m[kFirstFixation], ++fixated;
                    ++recordings;
                }
                if (recordings == 0) continue;
                ++participants;
                for (std::size_t k = 0; k < kFirstFixation; ++k) per_participant[k].push_back(sum[k] / double(recordings));
                if (fixated > 0) per_participant[kFirstFixation].push_back(first_fixation / double(fixated));
            }
            if (participants == 0) continue;
            std::string row = csv_field(label) + "," + csv_field(value) + "," + std::to_string(key.object_id) + "," + csv_field(key.object) + "," +
                              csv_field(key.aoi) + "," + std::to_string(participants) + "," + std::to_string(in_group.size()) + "," +
                              std::to_string(per_participant[kFirstFixation].size());
            for (const auto& values : per_participant) {
                const Statistics s = statistics(values);
                row += "," + ten_digit_decimal(s.mean) + "," + ten_digit_decimal(s.sd) + "," + ten_digit_decimal(s.median);
            }
            file.append(row + "\n");
        }
    }
    file.flush();
}

// --- group attention ---

struct GroupModel {
    std::string name;
    std::shared_ptr<const SceneData> model;
    std::optional<Eigen::Isometry3d> world_from_model;  // in attention.glb; none: left out
};

// A member's attention pages of `name` (attention/NAME_pageN.tiff), by page number.
std::map<std::uint32_t, std::string> page_files(const std::string& folder, const std::string& name) {
    std::map<std::uint32_t, std::string> pages;
    const std::string prefix = name + "_page";
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(folder + "/attention", error)) {
        const std::string file = entry.path().filename().string();
        if (file.size() <= prefix.size() + 5 || file.compare(0, prefix.size(), prefix) != 0 || entry.path().extension() != ".tiff") continue;
        const std::string number = file.substr(prefix.size(), file.size() - prefix.size() - 5);
        if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos) continue;
        pages[static_cast<std::uint32_t>(std::stoul(number))] = entry.path().string();
    }
    return pages;
}

using Pages = std::map<std::uint32_t, std::vector<double>>;

void add_page(Pages& pages, const AttentionPage& page, const SceneData& model, const std::string& path, double scale = 1) {
    if (page.page >= model.texel_pages.size() || model.texel_pages[page.page].width != page.width ||
        model.texel_pages[page.page].height != page.height) {
        throw Error(path + ": the page does not fit the study's model " + model.source + " (processed with another map or objects file?)");
    }
    std::vector<double>& sum = pages[page.page];
    sum.resize(page.seconds.size(), 0.0);
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += scale * double(page.seconds[i]);
}

AttentionAccumulator accumulator_of(const Pages& pages, const SceneData& model) {
    AttentionAccumulator attention;
    std::vector<AttentionShare> shares;
    for (const auto& [page, values] : pages) {
        shares.clear();
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (values[i] != 0) shares.push_back({0, model.texel_pages[page].base + static_cast<std::uint32_t>(i), values[i]});
        }
        attention.add_shares(shares);
    }
    return attention;
}

// Writes one kind of group attention ("sum" or "mean") of every model into `folder`.
void write_group_attention(const std::vector<GroupModel>& models, const std::vector<Pages>& pages, const std::string& folder) {
    std::vector<AttentionAccumulator> attention;
    attention.reserve(models.size());  // never reallocated: `files` points into it
    std::vector<AttentionModel> files;
    for (std::size_t m = 0; m < models.size(); ++m) {
        attention.push_back(accumulator_of(pages[m], *models[m].model));
        files.push_back({models[m].name, models[m].model.get(), &attention.back(), 0, models[m].world_from_model});
    }
    write_attention_files(files, folder);
}

// The study's models: the map, then every object of the objects file, each placed in attention.glb
// where the first member's run last had it (its objects/NAME.tum), or at its fixed pose.
std::vector<GroupModel> group_models(const Study& study, const std::vector<Member>& members, std::vector<std::string>& notes) {
    std::vector<GroupModel> models{{"map", load_map(study.map), Eigen::Isometry3d::Identity()}};
    if (study.objects.empty()) return models;
    for (const ObjectSpec& spec : read_objects_file(study.objects)) {
        GroupModel model{spec.name, std::make_shared<SceneData>(load_gltf(spec.model)), std::nullopt};
        for (const Member& member : members) {
            const std::string track = member.folder + "/objects/" + object_file_stem(spec.name) + ".tum";
            if (!fs::exists(track)) continue;
            const Trajectory trajectory = read_tum(track);
            if (!trajectory.empty()) model.world_from_model = trajectory.back().pose;
            break;
        }
        if (!model.world_from_model && spec.pose.source == ObjectPoseSource::fixed) model.world_from_model = spec.pose.world_from_object;
        if (!model.world_from_model) {
            notes.push_back("attention.glb: " + spec.name + " has no one place in the group (not fixed, no pose track): in " + spec.name +
                            "_attention.glb only");
        }
        models.push_back(std::move(model));
    }
    return models;
}

// Summed seconds, and the mean over participants of each one's attention divided by their
// attended seconds (summary.json's attention_attributed_s over their recordings): every
// participant weighs the same however long they looked. Pages are read one recording at a time.
void write_attention(const Study& study, const std::vector<Member>& members, const std::string& out, std::vector<std::string>& notes) {
    const std::vector<GroupModel> models = group_models(study, members, notes);
    std::vector<Pages> sums(models.size()), means(models.size());
    std::size_t participants = 0;
    for (const std::string& participant : study.participants) {
        std::vector<Pages> own(models.size());
        double attended_s = 0;
        bool any = false;
        for (const Member& member : members) {
            if (member.recording->participant != participant) continue;
            any = true;
            attended_s += member.summary.value("attention_attributed_s", 0.0);
            for (std::size_t m = 0; m < models.size(); ++m) {
                for (const auto& [page, path] : page_files(member.folder, models[m].name)) {
                    const AttentionPage read = read_attention_tiff(path, page);
                    add_page(own[m], read, *models[m].model, path);
                    add_page(sums[m], read, *models[m].model, path);
                }
            }
        }
        if (!any) continue;
        ++participants;
        if (attended_s <= 0) continue;  // looked at nothing: a zero share everywhere
        for (std::size_t m = 0; m < models.size(); ++m) {
            for (const auto& [page, values] : own[m]) {
                std::vector<double>& mean = means[m][page];
                mean.resize(values.size(), 0.0);
                for (std::size_t i = 0; i < values.size(); ++i) mean[i] += values[i] / attended_s;
            }
        }
    }
    for (Pages& pages : means)
        for (auto& [page, values] : pages)
            for (double& v : values) v /= double(std::max<std::size_t>(participants, 1));
    write_group_attention(models, sums, out + "/attention/sum");
    write_group_attention(models, means, out + "/attention/mean");
}

// --- study_summary.json ---

nlohmann::json recording_entry(const StudyRecording& recording, const std::string& folder, const std::string& out,
                               const std::string& state, const std::string& error, const nlohmann::json& summary) {
    nlohmann::json entry;
    entry["participant"] = recording.participant;
    entry["recording"] = recording.name;
    entry["labels"] = recording.labels;
    entry["folder"] = fs::relative(folder, out).generic_string();
    entry["state"] = state;
    if (!error.empty()) entry["error"] = error;
    for (const char* key : {"frames", "tracked_frames", "tracking_success_rate", "gaze_samples", "gaze_rows_by_status", "fixations",
                            "recording_duration_s", "wall_time_s", "real_time_factor"}) {
        if (summary.is_object() && summary.contains(key)) entry[key] = summary[key];
    }
    entry["warnings"] = summary.is_object() && summary.contains("warnings") ? summary["warnings"] : nlohmann::json::array();
    return entry;
}

}  // namespace

StudyAggregate aggregate_study(const Study& study, const std::string& out, bool quiet) {
    StudyAggregate result;
    fs::create_directories(out);
    for (const char* name : {"aoi_metrics.csv", "aoi_metrics_summary.csv", "fixations.csv", "gaze_hits_files.csv", "attention", "study_summary.json",
                             "report.html"}) {
        fs::remove_all(out + "/" + name);  // what is there is this aggregate's
    }
    std::vector<Member> members;
    nlohmann::json entries = nlohmann::json::array();
    double wall_s = 0;
    for (const StudyRecording& recording : study.recordings) {
        ++result.recordings;
        const std::string folder = recording_out_folder(out, recording);
        nlohmann::json record = read_job_record(folder);
        nlohmann::json summary;
        if (fs::exists(folder + "/summary.json")) summary = read_json_file(folder + "/summary.json", "summary of a study recording");
        // A recording without a record never finished a job: not run, or killed part-way.
        std::string state = record.is_object() ? record["state"].get<std::string>() : summary.is_object() ? "incomplete" : "not_run";
        if (state == "finished" && summary.value("state", "") != "finished") state = "incomplete";
        const std::string error = record.is_object() ? record.value("error", "") : std::string();
        entries.push_back(recording_entry(recording, folder, out, state, error, summary));
        if (summary.is_object()) wall_s += summary.value("wall_time_s", 0.0);
        if (state == "finished") {
            members.push_back({&recording, folder, summary});
        } else {
            result.not_aggregated.push_back(recording.key() + ": " + state + (error.empty() ? "" : " (" + error + ")"));
        }
    }
    result.aggregated = members.size();
    std::set<std::string> participants;
    for (const Member& member : members) participants.insert(member.recording->participant);
    result.participants = participants.size();
    if (!quiet) std::printf("study %s: aggregating %zu of %zu recordings (%zu participants)\n", study.name.c_str(), result.aggregated,
                            result.recordings, result.participants);

    std::vector<std::string> notes;
    concatenate_table(study, members, "aoi_metrics.csv", out);
    write_aoi_metrics_summary(study, members, out);
    concatenate_table(study, members, "fixations.csv", out);
    write_gaze_hits_files(study, members, out);
    write_attention(study, members, out, notes);

    nlohmann::json summary;
    summary["study"] = study.name;
    summary["study_file"] = fs::absolute(study.file).lexically_normal().string();
    summary["recordings_total"] = result.recordings;
    summary["recordings_aggregated"] = result.aggregated;
    summary["participants_aggregated"] = result.participants;
    summary["not_aggregated"] = result.not_aggregated;
    summary["label_keys"] = study.label_keys;
    summary["wall_time_s"] = wall_s;  // the recordings' runs, summed
    summary["notes"] = notes;
    summary["recordings"] = entries;
    // The joint recordings as their last second pass left them (a4d study run or joint).
    nlohmann::json joint = nlohmann::json::array();
    for (const JointRecording& j : study.joint_recordings) {
        const std::string folder = joint_out_folder(out, j);
        nlohmann::json entry = {{"id", j.id}, {"folder", "joint/" + j.id}, {"state", "not_run"}};
        try {
            if (fs::exists(folder + "/joint_summary.json")) {
                const nlohmann::json js = read_json_file(folder + "/joint_summary.json", "joint recording summary");
                entry["state"] = js.value("state", "");
                if (js.contains("error")) entry["error"] = js["error"];
                if (js.contains("episodes")) entry["episodes"] = js["episodes"];
            }
        } catch (const Error& e) {
            entry["state"] = "unreadable";
            entry["error"] = e.what();
        }
        entry["report"] = fs::exists(folder + "/report.html") ? nlohmann::json("joint/" + j.id + "/report.html") : nlohmann::json();
        joint.push_back(entry);
    }
    summary["joint_recordings"] = joint;
    write_json_file(out + "/study_summary.json", summary);
    // The group's report; one that cannot be written costs the aggregate nothing but itself.
    try {
        write_study_report(out, summary);
    } catch (const Error& e) {
        summary["notes"].push_back(std::string("report.html was not written: ") + e.what());
        write_json_file(out + "/study_summary.json", summary);
    }
    if (!quiet) {
        for (const std::string& missing : result.not_aggregated) std::printf("  not aggregated: %s\n", missing.c_str());
        std::printf("group outputs → %s (aoi_metrics_summary.csv, attention/sum, attention/mean, study_summary.json, report.html)\n", out.c_str());
    }
    return result;
}

}  // namespace a4d
