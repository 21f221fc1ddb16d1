#include <cstdio>
#include <filesystem>
#include <memory>
#include <tuple>

#include <nlohmann/json.hpp>

#include "attention4d/engine/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/trajectory_error.hpp"
#include "commands.hpp"
#include "synth_evaluation.hpp"
#include "top_view_plot.hpp"

namespace fs = std::filesystem;

namespace a4d::app {

namespace {

// The top view of a result against a4d synth's truth: the map, the true and estimated camera
// paths, the objects' true paths and the mapped gaze points.
void plot_result(const std::string& result, const std::string& truth_argument, const std::string& png) {
    const fs::path recording = fs::exists(fs::path(truth_argument) / "truth") ? fs::path(truth_argument) : fs::path(truth_argument).parent_path();
    const auto positions = [](const Trajectory& trajectory) {
        std::vector<Eigen::Vector3d> points;
        for (const StampedPose& p : trajectory) points.push_back(p.pose.translation());
        return points;
    };
    std::vector<PlotPath> paths;
    std::vector<Eigen::Vector3d> gaze;
    CsvRows csv(result + "/gaze_hits.csv");
    const std::size_t status = csv.column("status"), x = csv.column("world_x_m");
    std::vector<std::string> f;
    while (csv.next(f))
        if (f[status] == "hit") gaze.emplace_back(csv.number(f, x), csv.number(f, x + 1), csv.number(f, x + 2));
    paths.push_back({gaze, {60, 200, 255}, "gaze points (mapped)", true});
    for (const auto& [file, label, colour] : {std::tuple{"board.tum", "board (true)", Eigen::Vector3i(255, 140, 40)},
                                              std::tuple{"person.tum", "person (true)", Eigen::Vector3i(200, 90, 230)}}) {
        if (fs::exists(recording / "truth" / file)) paths.push_back({positions(read_tum((recording / "truth" / file).string())), colour, label});
    }
    paths.push_back({positions(read_tum((recording / "truth" / "camera.tum").string())), {80, 220, 80}, "camera (true)"});
    if (fs::exists(result + "/trajectory.tum")) paths.push_back({positions(read_tum(result + "/trajectory.tum")), {60, 60, 255}, "camera (tracked)"});
    write_top_view_plot(load_gltf((recording / "map.glb").string()), paths, png);
}

}  // namespace

// `a4d eval --result OUT --truth DIR`: a4d process's outputs against a4d synth's truth (gaze APE
// and ATE per object, the floor and our ratio to it, hit accuracy, camera ATE and RPE).
// `a4d eval --trajectory EST.tum --truth GT.tum [--sim3]`: absolute trajectory error of any
// trajectory.
void add_eval_command(CLI::App& app) {
    struct Options {
        std::string result, trajectory, truth, plot, table;
        bool sim3 = false, json = false;
        double max_difference = 0.01;
    };
    auto o = std::make_shared<Options>();
    auto* command = app.add_subcommand("eval", "Accuracy against the truth: a4d process's result against a4d synth's truth, or a TUM trajectory's ATE");
    auto* result = command->add_option("--result", o->result, "a4d process's output folder (with --truth: the a4d synth recording)");
    auto* trajectory = command->add_option("--trajectory", o->trajectory, "estimated trajectory (TUM: t tx ty tz qx qy qz qw)");
    auto* table = command->add_option("--table", o->table, "scripts/table1's output folder: Table I as Markdown, every scenario and localizer");
    result->excludes(trajectory);
    table->excludes(result)->excludes(trajectory);
    command->add_option("--truth", o->truth, "the a4d synth recording (with --result) or a ground-truth TUM trajectory (with --trajectory)");
    command->add_option("--plot", o->plot, "--result: also draw a top view of the true and estimated paths and the gaze points (PNG)");
    command->add_flag("--sim3", o->sim3, "--trajectory: align with scale too (monocular estimates)");
    command->add_option("--max-time-difference", o->max_difference, "--trajectory: seconds within which poses pair up")->capture_default_str();
    command->add_flag("--json", o->json, "print one JSON object");
    command->callback([o] {
        if (!o->table.empty()) {
            std::printf("%s", table_one_markdown(o->table).c_str());
            return;
        }
        if (o->truth.empty()) throw Error("a4d eval: --truth is required with --result and --trajectory");
        if (!o->result.empty()) {
            const SynthEvaluation e = evaluate_synthetic_result(o->result, o->truth);
            if (!o->plot.empty()) plot_result(o->result, o->truth, o->plot);
            std::printf("%s", o->json ? (to_json(e).dump(2) + "\n").c_str() : evaluation_table(e).c_str());
            return;
        }
        if (o->trajectory.empty()) throw Error("a4d eval: give --result (a4d process's output) or --trajectory (a TUM file)");
        const TrajectoryError e = absolute_trajectory_error(read_tum(o->trajectory), read_tum(o->truth), o->sim3, o->max_difference);
        if (o->json) {
            const nlohmann::json out = {{"pairs", e.pairs}, {"alignment", o->sim3 ? "sim3" : "se3"}, {"ate_rmse_m", e.rmse_m},
                                        {"ate_mean_m", e.mean_m}, {"ate_max_m", e.max_m}, {"scale", e.scale}};
            std::printf("%s\n", out.dump(2).c_str());
        } else {
            std::printf("%zu pairs, %s alignment: ATE RMSE %.5f m (mean %.5f m, max %.5f m), scale %.4f\n", e.pairs, o->sim3 ? "Sim3" : "SE3",
                        e.rmse_m, e.mean_m, e.max_m, e.scale);
        }
    });
}

}  // namespace a4d::app
