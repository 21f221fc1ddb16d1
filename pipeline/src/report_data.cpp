#include "attention4d/pipeline/report_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_reader.hpp"
#include "attention4d/pipeline/object_tables.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// Numbers as the page needs them: positions to 0.1 mm, rotations to 1e-6, NID to 1e-4 (the
// page's size grows with every digit of 10^5 samples).
double rounded(double value, double step) { return std::isfinite(value) ? std::round(value / step) * step : 0.0; }

std::string whole_file(const std::string& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open the " + what + " (report.html needs it)");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Index of a name in a growing list.
int index_of(std::vector<std::string>& names, const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
    names.push_back(name);
    return static_cast<int>(names.size() - 1);
}

nlohmann::json frames_of(const std::string& out) {
    TableReader table(out + "/tracking.csv", "tracking table (report.html needs it)");
    const std::size_t time = table.column("time_s"), status = table.column("status"), nid = table.column("final_nid");
    const std::size_t tx = table.column("tx");
    std::vector<std::string> statuses;
    nlohmann::json t = nlohmann::json::array(), code = nlohmann::json::array(), nids = nlohmann::json::array();
    nlohmann::json pose_t = nlohmann::json::array(), poses = nlohmann::json::array();
    for (std::vector<std::string> f; table.next(f);) {
        const double at = table.number(f[time]);
        t.push_back(at);
        code.push_back(index_of(statuses, f[status]));
        const double n = table.number(f[nid]);
        nids.push_back(std::isfinite(n) ? nlohmann::json(rounded(n, 1e-4)) : nlohmann::json());
        if (!f[tx].empty()) {
            pose_t.push_back(at);
            for (std::size_t c = 0; c < 7; ++c) poses.push_back(rounded(table.number(f[tx + c]), c < 3 ? 1e-4 : 1e-6));
        }
    }
    return {{"t", t}, {"status", code}, {"status_names", statuses}, {"nid", nids}, {"pose_t", pose_t}, {"pose", poses}};
}

// gaze_hits.csv as columns; hits also by label (object / AOI) and world point.
nlohmann::json samples_of(const std::string& out, std::vector<std::pair<std::string, std::string>>& labels) {
    TableReader table(out + "/gaze_hits.csv", "gaze table (report.html needs it)");
    const std::size_t time = table.column("time_s"), status = table.column("status"), source = table.column("pose_source");
    const std::size_t object = table.column("object"), aoi = table.column("aoi"), part = table.column("part");
    const std::size_t x = table.column("world_x_m");
    std::vector<std::string> statuses, sources;
    std::map<std::pair<std::string, std::string>, int> label_index;
    for (std::size_t i = 0; i < labels.size(); ++i) label_index[labels[i]] = static_cast<int>(i);
    nlohmann::json t = nlohmann::json::array(), code = nlohmann::json::array(), pose = nlohmann::json::array();
    nlohmann::json label = nlohmann::json::array(), parts = nlohmann::json::array(), points = nlohmann::json::array();
    for (std::vector<std::string> f; table.next(f);) {
        t.push_back(table.number(f[time]));
        code.push_back(index_of(statuses, f[status]));
        pose.push_back(index_of(sources, f[source]));
        if (f[status] != "hit") {
            label.push_back(-1);
            parts.push_back(-1);
            continue;
        }
        const auto key = std::make_pair(f[object], f[aoi]);
        const auto [at, fresh] = label_index.emplace(key, static_cast<int>(labels.size()));
        if (fresh) labels.push_back(key);
        label.push_back(at->second);
        parts.push_back(f[part].empty() ? -1 : std::stoi(f[part]));
        for (std::size_t c = 0; c < 3; ++c) points.push_back(rounded(table.number(f[x + c]), 1e-4));
    }
    return {{"t", t}, {"status", code}, {"status_names", statuses}, {"pose_source", pose}, {"pose_source_names", sources},
            {"label", label}, {"part", parts}, {"hit_point", points}};
}

nlohmann::json fixations_of(const std::string& path, std::vector<std::pair<std::string, std::string>>& labels, bool with_recording) {
    TableReader table(path, "fixation table (report.html needs it)");
    const std::size_t start = table.column("start_s"), end = table.column("end_s"), status = table.column("status");
    const std::size_t object = table.column("object"), aoi = table.column("aoi");
    const std::size_t participant = with_recording ? table.column("participant") : 0, recording = with_recording ? table.column("recording") : 0;
    nlohmann::json s = nlohmann::json::array(), e = nlohmann::json::array(), label = nlohmann::json::array(), who = nlohmann::json::array();
    for (std::vector<std::string> f; table.next(f);) {
        s.push_back(table.number(f[start]));
        e.push_back(table.number(f[end]));
        int index = -1;
        if (f[status] == "hit") {
            const auto key = std::make_pair(f[object], f[aoi]);
            const auto found = std::find(labels.begin(), labels.end(), key);
            index = static_cast<int>(found - labels.begin());
            if (found == labels.end()) labels.push_back(key);
        }
        label.push_back(index);
        if (with_recording) who.push_back(f[participant] + "/" + f[recording]);
    }
    nlohmann::json result = {{"start", s}, {"end", e}, {"label", label}};
    if (with_recording) result["recording"] = who;
    return result;
}

// events.csv (sync port, annotations): times and a name each ("type name value").
nlohmann::json events_of(const std::string& path) {
    TableReader table(path, "events table (report.html needs it)");
    const std::size_t time = table.column("time_s"), type = table.column("type"), name = table.column("name"), value = table.column("value");
    nlohmann::json t = nlohmann::json::array(), names = nlohmann::json::array();
    for (std::vector<std::string> f; table.next(f);) {
        t.push_back(table.number(f[time]));
        names.push_back(f[type] + (f[name] != f[type] ? " " + f[name] : "") + (f[value].empty() ? "" : " " + f[value]));
    }
    return {{"t", t}, {"name", names}};
}

nlohmann::json labels_json(const std::vector<std::pair<std::string, std::string>>& labels) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [object, aoi] : labels) list.push_back({{"object", object}, {"aoi", aoi}});
    return list;
}

// An object's trajectory as the page interpolates it: times, and 7 numbers a pose.
nlohmann::json trajectory_json(const Trajectory& trajectory) {
    nlohmann::json t = nlohmann::json::array(), pose = nlohmann::json::array();
    for (const StampedPose& p : trajectory) {
        t.push_back(p.time);
        const Eigen::Quaterniond q(p.pose.linear());
        for (const double v : {p.pose.translation().x(), p.pose.translation().y(), p.pose.translation().z()}) pose.push_back(rounded(v, 1e-4));
        for (const double v : {q.x(), q.y(), q.z(), q.w()}) pose.push_back(rounded(v, 1e-6));
    }
    return {{"t", t}, {"pose", pose}};
}

// objects/NAME_joints.jsonl, at most ~15 bodies a second (the page poses the person between them).
nlohmann::json joints_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open the person's joint table");
    std::vector<std::string> names;
    nlohmann::json t = nlohmann::json::array(), rotations = nlohmann::json::array();
    double last = -1e300;
    std::size_t line_number = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_number;
        if (line.empty()) continue;
        nlohmann::json body;
        try {
            body = nlohmann::json::parse(line);
        } catch (const nlohmann::json::exception& e) {
            throw Error(path + ": line " + std::to_string(line_number) + " is not JSON (" + e.what() + ")");
        }
        const double time = body.at("t").get<double>();
        if (time - last < 1.0 / 15 - 1e-9) continue;
        last = time;
        if (names.empty())
            for (const auto& [name, q] : body.at("joints").items()) names.push_back(name);
        t.push_back(time);
        for (const std::string& name : names) {
            const nlohmann::json& q = body.at("joints").at(name);
            for (int c = 0; c < 4; ++c) rotations.push_back(rounded(q.at(c).get<double>(), 1e-6));
        }
    }
    return {{"names", names}, {"t", t}, {"rotation", rotations}};
}

// The overlay's codec, for the page to say so where a browser will not play it: H.264's sample
// entry ('avc1') sits in the moov box, at the front (faststart) or the end.
bool plays_in_browsers(const std::string& video) {
    std::ifstream in(video, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    return bytes.find("avc1") != std::string::npos;
}

nlohmann::json files_json(const std::string& out, const std::vector<std::string>& names) {
    nlohmann::json files = nlohmann::json::array();
    for (const std::string& name : names) {
        std::error_code error;
        const auto size = fs::file_size(out + "/" + name, error);
        if (!error) files.push_back({{"name", name}, {"bytes", size}});
    }
    return files;
}

// Times of a table the page reads shifted onto a joint recording's clock.
void shift_times(nlohmann::json& times, double offset) {
    for (nlohmann::json& t : times)
        if (t.is_number()) t = t.get<double>() + offset;
}

}  // namespace

std::vector<ReportModel> run_report_models(const std::string& out, std::vector<std::string>* not_shown) {
    const std::string map_glb = out + "/attention/map_attention.glb";
    if (!fs::exists(map_glb)) throw Error(map_glb + ": missing (report.html draws the map from it)");
    std::vector<ReportModel> models{{"map", map_glb}};
    std::vector<fs::path> files;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(out + "/attention", error)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());  // the page the same whatever order the folder lists
    for (const fs::path& path : files) {
        const std::string file = path.filename().string();
        const std::string suffix = "_attention.glb";
        if (file.size() <= suffix.size() || file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
        const std::string name = file.substr(0, file.size() - suffix.size());
        if (name == "map") continue;
        if (fs::exists(out + "/objects/" + object_file_stem(name) + ".tum")) {
            models.push_back({name, path.string()});
        } else if (not_shown) {
            not_shown->push_back(name);
        }
    }
    return models;
}

ReportData run_report_data(const std::string& out, const nlohmann::json& summary) {
    ReportData report;
    nlohmann::json& page = report.page;
    page["kind"] = "run";
    page["summary"] = summary;
    page["frames"] = frames_of(out);
    std::vector<std::pair<std::string, std::string>> labels;
    page["samples"] = samples_of(out, labels);
    page["fixations"] = fixations_of(out + "/fixations.csv", labels, false);
    page["labels"] = labels_json(labels);
    page["aoi_metrics_csv"] = whole_file(out + "/aoi_metrics.csv", "AOI metrics table");
    page["events"] = fs::exists(out + "/events.csv") ? events_of(out + "/events.csv") : nlohmann::json();

    nlohmann::json models = nlohmann::json::array();
    std::vector<std::string> not_shown;
    report.models = run_report_models(out, &not_shown);
    for (const ReportModel& m : report.models) {
        nlohmann::json model = {{"name", m.name}};
        if (m.name != "map") {  // objects, posed along their trajectories; a person's body by its joints
            const std::string stem = out + "/objects/" + object_file_stem(m.name);
            model["trajectory"] = trajectory_json(read_tum(stem + ".tum"));
            if (fs::exists(stem + "_joints.jsonl")) model["joints"] = joints_json(stem + "_joints.jsonl");
        }
        models.push_back(model);
    }
    page["models"] = models;
    page["objects_not_shown"] = not_shown;  // baked, but with no trajectory to place them by
    const bool video = fs::exists(out + "/overlay.mp4");
    page["video"] = video ? nlohmann::json{{"file", "overlay.mp4"}, {"plays_in_browsers", plays_in_browsers(out + "/overlay.mp4")}} : nlohmann::json();
    page["files"] = files_json(out, {"gaze_hits.csv", "fixations.csv", "aoi_metrics.csv", "tracking.csv", "events.csv", "trajectory.tum",
                                     "trajectory_imu.tum", "summary.json", "profile.json", "overlay.mp4", "attention/attention.glb"});
    return report;
}

ReportData study_report_data(const std::string& out, const nlohmann::json& study_summary) {
    ReportData report;
    nlohmann::json& page = report.page;
    page["kind"] = "study";
    page["summary"] = study_summary;
    std::vector<std::pair<std::string, std::string>> labels;
    if (fs::exists(out + "/fixations.csv")) page["fixations"] = fixations_of(out + "/fixations.csv", labels, true);
    page["labels"] = labels_json(labels);
    page["aoi_metrics_csv"] = fs::exists(out + "/aoi_metrics.csv") ? whole_file(out + "/aoi_metrics.csv", "AOI metrics table") : "";
    page["aoi_metrics_summary_csv"] =
        fs::exists(out + "/aoi_metrics_summary.csv") ? whole_file(out + "/aoi_metrics_summary.csv", "AOI summary table") : "";
    nlohmann::json reports = nlohmann::json::array();
    for (const nlohmann::json& entry : study_summary.value("recordings", nlohmann::json::array())) {
        const std::string report_file = entry.value("folder", "") + "/report.html";
        reports.push_back(fs::exists(out + "/" + report_file) ? nlohmann::json(report_file) : nlohmann::json());
    }
    page["recording_reports"] = reports;
    nlohmann::json models = nlohmann::json::array();
    const std::string mean = out + "/attention/mean/attention.glb";
    if (fs::exists(mean)) {
        models.push_back({{"name", "group attention (mean)"}});
        report.models.push_back({"group attention (mean)", mean});
    }
    page["models"] = models;
    page["objects_not_shown"] = nlohmann::json::array();
    page["video"] = nullptr;
    std::vector<std::string> files = {"aoi_metrics.csv", "aoi_metrics_summary.csv", "fixations.csv", "gaze_hits_files.csv", "study_summary.json",
                                      "attention/mean/attention.glb", "attention/sum/attention.glb"};
    for (const nlohmann::json& joint : study_summary.value("joint_recordings", nlohmann::json::array()))  // their own pages
        if (joint.value("report", nlohmann::json()).is_string()) files.push_back(joint["report"].get<std::string>());
    page["files"] = files_json(out, files);
    return report;
}

ReportData joint_report_data(const std::string& folder, const nlohmann::json& joint_summary) {
    ReportData report;
    nlohmann::json& page = report.page;
    page["kind"] = "joint";
    page["summary"] = joint_summary;
    std::vector<std::pair<std::string, std::string>> labels;
    std::vector<std::string> names;
    std::map<std::string, double> offsets;
    for (const nlohmann::json& w : joint_summary.at("wearers")) {
        names.push_back(w.at("name").get<std::string>());
        offsets[names.back()] = w.at("offset_s").get<double>();
    }
    if (names.empty()) throw Error(folder + "/joint_summary.json: no wearers");
    // Each wearer: their path and what their gaze hit (with the others in the world), on the joint clock.
    nlohmann::json wearers = nlohmann::json::array();
    for (const std::string& name : names) {
        const std::string run = folder + "/" + name;
        nlohmann::json frames = frames_of(run), samples = samples_of(run, labels);
        shift_times(frames["pose_t"], offsets[name]);
        shift_times(samples["t"], offsets[name]);
        wearers.push_back({{"name", name}, {"path", {{"t", frames["pose_t"]}, {"pose", frames["pose"]}}}, {"samples", samples},
                           {"report", fs::exists(run + "/report.html") ? nlohmann::json(name + "/report.html") : nlohmann::json()}});
    }
    page["wearers"] = wearers;
    page["labels"] = labels_json(labels);
    // The map as the first wearer's run baked it; every wearer as a figure, from a run that had
    // them in its world (another wearer's), posed along their own head on the joint clock.
    report.models.push_back({"map", folder + "/" + names[0] + "/attention/map_attention.glb"});
    if (!fs::exists(report.models.back().glb)) throw Error(report.models.back().glb + ": missing (report.html draws the map from it)");
    nlohmann::json models = nlohmann::json::array({{{"name", "map"}, {"attention_of", names[0]}}});
    for (const std::string& name : names) {
        for (const std::string& other : names) {
            if (other == name) continue;
            const std::string stem = folder + "/" + other + "/objects/" + object_file_stem(name);
            const std::string glb = folder + "/" + other + "/attention/" + name + "_attention.glb";
            if (!fs::exists(stem + ".tum") || !fs::exists(glb)) continue;
            nlohmann::json model = {{"name", name}, {"attention_of", other}, {"trajectory", trajectory_json(read_tum(stem + ".tum"))}};
            shift_times(model["trajectory"]["t"], offsets[other]);
            if (fs::exists(stem + "_joints.jsonl")) {
                model["joints"] = joints_json(stem + "_joints.jsonl");
                shift_times(model["joints"]["t"], offsets[other]);
            }
            models.push_back(model);
            report.models.push_back({name, glb});
            break;
        }
    }
    page["models"] = models;
    page["objects_not_shown"] = nlohmann::json::array();
    page["social_metrics_csv"] = whole_file(folder + "/social_metrics.csv", "social metrics table");
    page["social_episodes_csv"] = whole_file(folder + "/social_episodes.csv", "social episodes table");
    page["video"] = nullptr;
    std::vector<std::string> files = {"social_metrics.csv", "social_episodes.csv", "joint_summary.json"};
    for (const std::string& name : names) files.push_back(name + "/report.html");
    page["files"] = files_json(folder, files);
    return report;
}

}  // namespace a4d
