#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/recordings/trajectory_error.hpp"
#include "commands.hpp"
#include "attention4d/pipeline/joint_evaluation.hpp"
#include "attention4d/pipeline/synth_evaluation.hpp"

namespace a4d::app {

// `a4d eval --result OUT --truth DIR`: a4d process's outputs against a4d synth's truth (gaze APE
// and ATE per object, the floor and our ratio to it, hit accuracy, camera ATE and RPE).
// `a4d eval --joint OUT/joint/ID --truth DIR`: a joint recording against a4d synth's two-wearers
// truth (joint_evaluation.hpp).
// `a4d eval --trajectory EST.tum --truth GT.tum [--sim3]`: absolute trajectory error of any
// trajectory.
void add_eval_command(CLI::App& app) {
    struct Options {
        std::string result, trajectory, truth, plot, table, joint;
        bool sim3 = false, json = false;
        double max_difference = 0.01;
    };
    auto o = std::make_shared<Options>();
    auto* command = app.add_subcommand("eval", "Accuracy against the truth: a4d process's result against a4d synth's truth, or a TUM trajectory's ATE");
    auto* result = command->add_option("--result", o->result, "a4d process's output folder (with --truth: the a4d synth recording)");
    auto* trajectory = command->add_option("--trajectory", o->trajectory, "estimated trajectory (TUM: t tx ty tz qx qy qz qw)");
    auto* table = command->add_option("--table", o->table, "scripts/table1's output folder: Table I as Markdown, every scenario and localizer");
    auto* joint = command->add_option("--joint", o->joint, "a joint recording's folder (a4d study's OUT/joint/ID; with --truth: the a4d synth --scenario two-wearers folder)");
    result->excludes(trajectory);
    table->excludes(result)->excludes(trajectory);
    joint->excludes(result)->excludes(trajectory)->excludes(table);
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
        if (o->truth.empty()) throw Error("a4d eval: --truth is required with --result, --joint and --trajectory");
        if (!o->joint.empty()) {
            const JointEvaluation e = evaluate_joint_recording(o->joint, o->truth);
            std::printf("%s", o->json ? (to_json(e).dump(2) + "\n").c_str() : joint_evaluation_table(e).c_str());
            return;
        }
        if (!o->result.empty()) {
            const SynthEvaluation e = evaluate_synthetic_result(o->result, o->truth);
            if (!o->plot.empty()) write_evaluation_plot(o->result, o->truth, o->plot);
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
