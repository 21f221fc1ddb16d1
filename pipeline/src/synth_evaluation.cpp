#include "attention4d/pipeline/synth_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/pipeline/synth_scenarios.hpp"
#include "attention4d/pipeline/top_view_plot.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

struct MappedPoint {
    bool hit = false;
    std::string object;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

struct TruthRow {
    double time = 0;
    bool fixation = false;
    MappedPoint exact, floor;
};

MappedPoint mapped(const CsvRows& csv, const std::vector<std::string>& f, std::size_t status, std::size_t object, std::size_t x) {
    MappedPoint m;
    m.hit = f[status] == "hit";
    if (!m.hit) return m;
    m.object = f[object];
    for (int c = 0; c < 3; ++c) m.point[c] = csv.number(f, x + static_cast<std::size_t>(c));
    return m;
}

std::vector<TruthRow> read_truth_gaze(const std::string& path) {
    CsvRows csv(path);
    const std::size_t time = csv.column("time_s"), phase = csv.column("phase"), status = csv.column("status"), object = csv.column("object"),
                      x = csv.column("gaze_x_m"), floor_status = csv.column("floor_status"), floor_object = csv.column("floor_object"),
                      floor_x = csv.column("floor_x_m");
    if (csv.column("gaze_y_m") != x + 1 || csv.column("gaze_z_m") != x + 2 || csv.column("floor_z_m") != floor_x + 2)
        throw Error(path + ": the gaze and floor coordinates are not in x, y, z order");
    std::vector<TruthRow> rows;
    std::vector<std::string> f;
    while (csv.next(f)) {
        TruthRow r;
        r.time = csv.number(f, time);
        r.fixation = f[phase] == "fixation";
        r.exact = mapped(csv, f, status, object, x);
        r.floor = mapped(csv, f, floor_status, floor_object, floor_x);
        rows.push_back(std::move(r));
    }
    return rows;
}

struct ResultRow {
    double time = 0;
    MappedPoint mapped;
};

std::vector<ResultRow> read_gaze_hits(const std::string& path) {
    CsvRows csv(path);
    const std::size_t time = csv.column("time_s"), status = csv.column("status"), object = csv.column("object"), x = csv.column("world_x_m");
    if (csv.column("world_z_m") != x + 2) throw Error(path + ": world_x_m, world_y_m, world_z_m are not side by side");
    std::vector<ResultRow> rows;
    std::vector<std::string> f;
    while (csv.next(f)) rows.push_back({csv.number(f, time), mapped(csv, f, status, object, x)});
    std::stable_sort(rows.begin(), rows.end(), [](const ResultRow& a, const ResultRow& b) { return a.time < b.time; });
    return rows;
}

// `a4d eval --truth`'s argument, the recording a4d synth wrote or its truth/ folder, as both.
struct SynthFolders {
    fs::path recording, truth;
};
SynthFolders synth_folders(const std::string& argument) {
    const fs::path given(argument);
    const SynthFolders folders = fs::exists(given / "truth" / "gaze.csv") ? SynthFolders{given, given / "truth"} : SynthFolders{given.parent_path(), given};
    if (!fs::exists(folders.truth / "gaze.csv"))
        throw Error(argument + ": not a recording a4d synth wrote (no truth/gaze.csv there or gaze.csv in it)");
    return folders;
}

GazePointError point_error(const std::vector<Eigen::Vector3d>& estimate, const std::vector<Eigen::Vector3d>& truth) {
    GazePointError e;
    e.samples = estimate.size();
    if (estimate.empty()) return e;
    double sum = 0, squares = 0;
    for (std::size_t k = 0; k < estimate.size(); ++k) {
        const double d = (estimate[k] - truth[k]).norm();
        sum += d, squares += d * d;
    }
    const double n = double(estimate.size());
    e.ape_mean_m = sum / n;
    e.ape_std_m = std::sqrt(std::max(0.0, squares / n - e.ape_mean_m * e.ape_mean_m));
    if (estimate.size() >= 3) e.ate_m = aligned_point_error(estimate, truth, false).rmse_m;
    return e;
}

// The result's objects/NAME.tum against truth/NAME.tum (object → world both).
std::optional<ObjectTrajectoryEvaluation> object_error(const fs::path& estimate_file, const fs::path& truth_file, const Trajectory& camera,
                                                       const Trajectory& true_camera) {
    const Trajectory estimate = read_tum(estimate_file.string()), truth = read_tum(truth_file.string());
    // How each pose was known, line for line (the companion's times are the TUM file's).
    std::vector<std::string> origin(estimate.size());
    const fs::path sources_file = estimate_file.parent_path() / (estimate_file.stem().string() + "_sources.csv");
    if (fs::exists(sources_file)) {
        CsvRows csv(sources_file.string());
        const std::size_t time = csv.column("time_s"), source = csv.column("source");
        std::vector<std::string> f;
        std::size_t k = 0;
        while (csv.next(f)) {
            if (k >= estimate.size() || std::abs(csv.number(f, time) - estimate[k].time) > 1e-6)
                throw Error(sources_file.string() + ":" + std::to_string(csv.line_number()) + ": not line for line with " + estimate_file.string());
            origin[k++] = f[source];
        }
        if (k != estimate.size()) throw Error(sources_file.string() + ": has " + std::to_string(k) + " rows, " + estimate_file.string() + " " +
                                              std::to_string(estimate.size()) + " poses");
    }
    ObjectTrajectoryEvaluation e;
    e.object = estimate_file.stem().string();
    std::map<std::string, std::size_t> counted;
    double squares = 0;
    for (std::size_t k = 0; k < estimate.size(); ++k) {
        Eigen::Isometry3d true_pose;
        if (!interpolate_pose(truth, estimate[k].time, true_pose, 0.1)) continue;
        const double d = (estimate[k].pose.translation() - true_pose.translation()).norm();
        const double deg = Eigen::AngleAxisd(estimate[k].pose.linear().transpose() * true_pose.linear()).angle() * 180 / 3.14159265358979323846;
        ++e.poses;
        ++counted[origin[k].empty() ? "unknown" : origin[k]];
        e.translation_mean_m += d, squares += d * d, e.translation_max_m = std::max(e.translation_max_m, d);
        e.rotation_mean_deg += deg, e.rotation_max_deg = std::max(e.rotation_max_deg, deg);
        // The depth the tags gave: along the ray from the camera that saw them.
        Eigen::Isometry3d seen_from, truly_from;
        if (origin[k] != "measured" || !interpolate_pose(camera, estimate[k].time, seen_from, 0.05) ||
            !interpolate_pose(true_camera, estimate[k].time, truly_from, 0.1))
            continue;
        const double distance = (truly_from.inverse() * true_pose.translation()).norm();
        const double measured = (seen_from.inverse() * estimate[k].pose.translation()).norm();
        if (!(distance > 0)) continue;
        const double percent = 100 * (measured - distance) / distance;
        ++e.depth_poses;
        e.depth_error_mean_percent += percent;
        e.depth_error_mean_abs_percent += std::abs(percent);
        e.depth_error_max_abs_percent = std::max(e.depth_error_max_abs_percent, std::abs(percent));
    }
    if (e.poses == 0) return std::nullopt;
    const double n = double(e.poses);
    e.translation_rmse_m = std::sqrt(squares / n);
    e.translation_mean_m /= n;
    e.rotation_mean_deg /= n;
    if (e.depth_poses > 0) {
        e.depth_error_mean_percent /= double(e.depth_poses);
        e.depth_error_mean_abs_percent /= double(e.depth_poses);
    }
    for (const auto& [name, count] : counted) e.sources.emplace_back(name, count);
    return e;
}

}  // namespace

SynthEvaluation evaluate_synthetic_result(const std::string& result, const std::string& truth_argument) {
    const std::string truth = synth_folders(truth_argument).truth.string();
    SynthEvaluation e;
    const std::string description = truth + "/synth.json";
    if (fs::exists(description)) e.scenario = read_json_file(description, "a4d synth's description").value("scenario", "");
    const std::vector<TruthRow> rows = read_truth_gaze(truth + "/gaze.csv");
    const std::vector<ResultRow> results = read_gaze_hits(result + "/gaze_hits.csv");
    e.truth_samples = rows.size();
    e.result_rows = results.size();

    // Pair each true sample with the result's row at its time (the times go through the Tobii
    // files at microseconds: pairs within 0.5 ms).
    struct Group {
        std::vector<Eigen::Vector3d> ours, ours_truth, floor, floor_truth;
        std::size_t fixations = 0, unmapped = 0;
    };
    std::map<std::string, Group> groups;
    std::size_t correct = 0, floor_correct = 0;
    for (const TruthRow& row : rows) {
        auto found = std::lower_bound(results.begin(), results.end(), row.time - 5e-4, [](const ResultRow& r, double t) { return r.time < t; });
        const bool paired = found != results.end() && std::abs(found->time - row.time) <= 5e-4;
        e.matched += paired;
        const MappedPoint none;
        const MappedPoint& ours = paired ? found->mapped : none;
        if (row.exact.hit) {
            ++e.labelled;
            correct += ours.hit && ours.object == row.exact.object;
            floor_correct += row.floor.hit && row.floor.object == row.exact.object;
        }
        if (!row.fixation || !row.exact.hit) continue;
        for (const std::string& name : {std::string("all"), row.exact.object}) {
            Group& g = groups[name];
            ++g.fixations;
            if (!ours.hit) {
                ++g.unmapped;
                continue;
            }
            if (!row.floor.hit) continue;  // the noise took the ray off everything: nothing to compare
            g.ours.push_back(ours.point), g.ours_truth.push_back(row.exact.point);
            g.floor.push_back(row.floor.point), g.floor_truth.push_back(row.exact.point);
        }
    }
    if (e.matched == 0) throw Error(result + "/gaze_hits.csv: no row at the times of " + truth + "/gaze.csv (another recording's result?)");
    e.hit_accuracy = e.labelled ? double(correct) / double(e.labelled) : 0.0;
    e.floor_hit_accuracy = e.labelled ? double(floor_correct) / double(e.labelled) : 0.0;
    const auto add_group = [&](const std::string& name, const Group& g) {
        GazeEvaluationGroup out;
        out.object = name;
        out.fixation_samples = g.fixations;
        out.unmapped = g.unmapped;
        out.ours = point_error(g.ours, g.ours_truth);
        out.floor = point_error(g.floor, g.floor_truth);
        if (out.floor.samples > 0 && out.floor.ape_mean_m > 0) out.ratio = out.ours.ape_mean_m / out.floor.ape_mean_m;
        e.groups.push_back(std::move(out));
    };
    add_group("all", groups["all"]);
    for (const auto& [name, g] : groups)
        if (name != "all") add_group(name, g);

    const std::string trajectory = result + "/trajectory.tum";
    const Trajectory tracked_camera = fs::exists(trajectory) ? read_tum(trajectory) : Trajectory{};
    const Trajectory truth_camera = fs::exists(truth + "/camera.tum") ? read_tum(truth + "/camera.tum") : Trajectory{};
    if (fs::is_directory(result + "/objects")) {
        std::vector<fs::path> tracks;
        for (const auto& entry : fs::directory_iterator(result + "/objects"))
            if (entry.path().extension() == ".tum" && fs::exists(fs::path(truth) / entry.path().filename())) tracks.push_back(entry.path());
        std::sort(tracks.begin(), tracks.end());
        for (const fs::path& track : tracks)
            if (auto scored = object_error(track, fs::path(truth) / track.filename(), tracked_camera, truth_camera)) e.objects.push_back(*scored);
    }
    if (fs::exists(trajectory) && fs::exists(truth + "/camera.tum")) {
        const Trajectory& estimate = tracked_camera;
        const Trajectory& true_camera = truth_camera;
        if (estimate.size() >= 3) e.camera_ate = absolute_trajectory_error(estimate, true_camera, false);
        try {
            e.camera_rpe = relative_pose_error(estimate, true_camera, 1.0);
        } catch (const Error&) {
            // shorter than a second of tracked frames: no RPE
        }
    }
    return e;
}

nlohmann::json to_json(const SynthEvaluation& e) {
    using nlohmann::json;
    const auto error = [](const GazePointError& p) {
        return json{{"samples", p.samples}, {"ape_mean_m", p.ape_mean_m}, {"ape_std_m", p.ape_std_m}, {"ate_m", p.ate_m ? json(*p.ate_m) : json(nullptr)}};
    };
    json groups = json::array();
    for (const GazeEvaluationGroup& g : e.groups) {
        groups.push_back({{"object", g.object}, {"fixation_samples", g.fixation_samples}, {"unmapped", g.unmapped}, {"ours", error(g.ours)},
                          {"floor", error(g.floor)}, {"ratio_to_floor", g.ratio ? json(*g.ratio) : json(nullptr)}});
    }
    json out = {{"scenario", e.scenario}, {"truth_samples", e.truth_samples}, {"result_rows", e.result_rows}, {"matched", e.matched},
                {"gaze", groups}, {"labelled_samples", e.labelled}, {"hit_accuracy", e.hit_accuracy}, {"floor_hit_accuracy", e.floor_hit_accuracy}};
    if (e.camera_ate) out["camera_ate"] = {{"pairs", e.camera_ate->pairs}, {"rmse_m", e.camera_ate->rmse_m}, {"max_m", e.camera_ate->max_m}};
    if (e.camera_rpe)
        out["camera_rpe"] = {{"pairs", e.camera_rpe->pairs}, {"delta_s", e.camera_rpe->delta_s}, {"translation_rmse_m", e.camera_rpe->translation_rmse_m},
                             {"rotation_rmse_deg", e.camera_rpe->rotation_rmse_deg}};
    json objects = json::array();
    for (const ObjectTrajectoryEvaluation& o : e.objects) {
        json sources = json::object();
        for (const auto& [name, count] : o.sources) sources[name] = count;
        json entry = {{"object", o.object}, {"poses", o.poses}, {"sources", sources}, {"translation_mean_m", o.translation_mean_m},
                      {"translation_rmse_m", o.translation_rmse_m}, {"translation_max_m", o.translation_max_m},
                      {"rotation_mean_deg", o.rotation_mean_deg}, {"rotation_max_deg", o.rotation_max_deg}, {"depth_poses", o.depth_poses}};
        if (o.depth_poses > 0) {
            entry["depth_error_mean_percent"] = o.depth_error_mean_percent;
            entry["depth_error_mean_abs_percent"] = o.depth_error_mean_abs_percent;
            entry["depth_error_max_abs_percent"] = o.depth_error_max_abs_percent;
        }
        objects.push_back(entry);
    }
    out["objects"] = objects;
    return out;
}

std::string evaluation_table(const SynthEvaluation& e) {
    std::string text;
    char line[512];
    std::snprintf(line, sizeof line, "scenario %s: %zu gaze samples, %zu result rows, %zu paired\n", e.scenario.empty() ? "(unnamed)" : e.scenario.c_str(),
                  e.truth_samples, e.result_rows, e.matched);
    text += line;
    std::snprintf(line, sizeof line, "%-10s %9s %9s %22s %9s %22s %9s %7s\n", "object", "fixation", "unmapped", "APE mean ± std (m)", "ATE (m)",
                  "floor APE (m)", "floor ATE", "ratio");
    text += line;
    const auto ate = [](const std::optional<double>& a) {
        char s[32];
        if (a) std::snprintf(s, sizeof s, "%.4f", *a);
        else std::snprintf(s, sizeof s, "-");
        return std::string(s);
    };
    for (const GazeEvaluationGroup& g : e.groups) {
        char ours[64], floor[64], ratio[32];
        std::snprintf(ours, sizeof ours, "%.4f ± %.4f", g.ours.ape_mean_m, g.ours.ape_std_m);
        std::snprintf(floor, sizeof floor, "%.4f ± %.4f", g.floor.ape_mean_m, g.floor.ape_std_m);
        if (g.ratio) std::snprintf(ratio, sizeof ratio, "%.3f", *g.ratio);
        else std::snprintf(ratio, sizeof ratio, "-");
        std::snprintf(line, sizeof line, "%-10s %9zu %9zu %22s %9s %22s %9s %7s\n", g.object.c_str(), g.fixation_samples, g.unmapped, ours,
                      ate(g.ours.ate_m).c_str(), floor, ate(g.floor.ate_m).c_str(), ratio);
        text += line;
    }
    std::snprintf(line, sizeof line, "hit accuracy: %.4f (floor %.4f) over %zu samples with a true hit\n", e.hit_accuracy, e.floor_hit_accuracy, e.labelled);
    text += line;
    if (e.camera_ate) {
        std::snprintf(line, sizeof line, "camera: ATE %.4f m (max %.4f m, %zu poses)", e.camera_ate->rmse_m, e.camera_ate->max_m, e.camera_ate->pairs);
        text += line;
        if (e.camera_rpe) {
            std::snprintf(line, sizeof line, ", RPE over %.0f s %.4f m / %.3f deg (%zu pairs)", e.camera_rpe->delta_s, e.camera_rpe->translation_rmse_m,
                          e.camera_rpe->rotation_rmse_deg, e.camera_rpe->pairs);
            text += line;
        }
        text += "\n";
    }
    for (const ObjectTrajectoryEvaluation& o : e.objects) {
        std::string sources;
        for (const auto& [name, count] : o.sources) sources += (sources.empty() ? "" : ", ") + std::to_string(count) + " " + name;
        std::snprintf(line, sizeof line, "object %s: %zu poses (%s): translation mean %.4f m, RMSE %.4f m, max %.4f m; rotation mean %.2f deg, max %.2f deg",
                      o.object.c_str(), o.poses, sources.c_str(), o.translation_mean_m, o.translation_rmse_m, o.translation_max_m, o.rotation_mean_deg,
                      o.rotation_max_deg);
        text += line;
        if (o.depth_poses > 0) {
            std::snprintf(line, sizeof line, "; depth along the camera ray %+.2f %% mean (|mean| %.2f %%, max %.2f %%, %zu measured poses)",
                          o.depth_error_mean_percent, o.depth_error_mean_abs_percent, o.depth_error_max_abs_percent, o.depth_poses);
            text += line;
        }
        text += "\n";
    }
    return text;
}

namespace {

// Table I of Oishi et al. 2021: gaze APE of the proposed method (m), by scenario; the
// feature-based baseline's (Paletta et al. 2013) 0.115 m is the static walking row's.
const std::map<std::string, std::string>& paper_figures() {
    static const std::map<std::string, std::string> figures{
        {"static-walk", "0.034 ± 0.015 (baseline 0.115)"}, {"dynamic-still-1.0", "0.028"}, {"dynamic-still-1.5", "0.034"},
        {"dynamic-still-2.0", "0.049"}, {"dynamic-still-2.5", "0.070"}, {"dynamic-follow", "0.046"}};
    return figures;
}

}  // namespace

std::string table_one_markdown(const std::string& folder) {
    if (!fs::is_directory(folder)) throw Error(folder + ": no such folder (scripts/table1's output)");
    std::vector<fs::path> scenarios;
    for (const auto& entry : fs::directory_iterator(folder))
        if (fs::exists(entry.path() / "recording" / "truth" / "gaze.csv")) scenarios.push_back(entry.path());
    if (scenarios.empty()) throw Error(folder + ": no SCENARIO/recording/truth/gaze.csv in it (scripts/table1's output)");
    // a4d synth's order (the paper's first), then any other folder by name.
    const auto rank = [](const fs::path& p) {
        const std::vector<std::string>& order = synth_scenario_names();
        const auto found = std::find(order.begin(), order.end(), p.filename().string());
        return std::make_pair(static_cast<std::size_t>(found - order.begin()), p.filename().string());
    };
    std::sort(scenarios.begin(), scenarios.end(), [&](const fs::path& a, const fs::path& b) { return rank(a) < rank(b); });
    std::string text =
        "| scenario | localizer | gaze APE mean ± std (m) | gaze ATE (m) | floor APE (m) | ratio to floor | hit accuracy | unmapped | camera ATE (m) | paper APE (m) |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    char row[1024];
    for (const fs::path& scenario : scenarios) {
        std::vector<fs::path> results;
        for (const auto& entry : fs::directory_iterator(scenario))
            if (fs::exists(entry.path() / "gaze_hits.csv")) results.push_back(entry.path());
        std::sort(results.begin(), results.end());
        for (const fs::path& result : results) {
            const SynthEvaluation e = evaluate_synthetic_result(result.string(), (scenario / "recording").string());
            const GazeEvaluationGroup& all = e.groups.front();
            const auto paper = paper_figures().find(scenario.filename().string());
            const auto figure = [](const std::optional<double>& value, const char* format) {
                char text[32] = "-";
                if (value) std::snprintf(text, sizeof text, format, *value);
                return std::string(text);
            };
            const std::optional<double> camera = e.camera_ate ? std::optional<double>(e.camera_ate->rmse_m) : std::nullopt;
            std::snprintf(row, sizeof row, "| %s | %s | %.4f ± %.4f | %s | %.4f ± %.4f | %s | %.4f | %zu / %zu | %s | %s |\n",
                          scenario.filename().c_str(), result.filename().c_str(), all.ours.ape_mean_m, all.ours.ape_std_m,
                          figure(all.ours.ate_m, "%.4f").c_str(), all.floor.ape_mean_m, all.floor.ape_std_m, figure(all.ratio, "%.3f").c_str(),
                          e.hit_accuracy, all.unmapped, all.fixation_samples, figure(camera, "%.4f").c_str(),
                          paper == paper_figures().end() ? "" : paper->second.c_str());
            text += row;
        }
    }
    return text;
}

void write_evaluation_plot(const std::string& result, const std::string& truth_argument, const std::string& png) {
    const SynthFolders folders = synth_folders(truth_argument);
    const auto positions = [](const Trajectory& trajectory) {
        std::vector<Eigen::Vector3d> points;
        for (const StampedPose& p : trajectory) points.push_back(p.pose.translation());
        return points;
    };
    std::vector<Eigen::Vector3d> gaze;
    for (const ResultRow& row : read_gaze_hits(result + "/gaze_hits.csv"))
        if (row.mapped.hit) gaze.push_back(row.mapped.point);
    std::vector<PlotPath> paths{{gaze, {60, 200, 255}, "gaze points (mapped)", true}};
    for (const auto& [file, label, colour] : {std::tuple{"board.tum", "board (true)", Eigen::Vector3i(255, 140, 40)},
                                              std::tuple{"person.tum", "person (true)", Eigen::Vector3i(200, 90, 230)}}) {
        if (fs::exists(folders.truth / file)) paths.push_back({positions(read_tum((folders.truth / file).string())), colour, label});
    }
    paths.push_back({positions(read_tum((folders.truth / "camera.tum").string())), {80, 220, 80}, "camera (true)"});
    if (fs::exists(result + "/trajectory.tum")) paths.push_back({positions(read_tum(result + "/trajectory.tum")), {60, 60, 255}, "camera (tracked)"});
    write_top_view_plot(load_gltf((folders.recording / "map.glb").string()), paths, png);
}

}  // namespace a4d
