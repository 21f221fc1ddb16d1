#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "attention4d/engine/error.hpp"
#include "attention4d/recordings/trajectory_error.hpp"
#include "commands.hpp"

namespace a4d::app {

// `a4d eval --trajectory EST.tum --truth GT.tum [--sim3]`: absolute trajectory error (the part of
// issue 8's a4d eval for plain trajectories; --result/--truth folders are still to come).
void add_eval_command(CLI::App& app) {
    struct Options {
        std::string trajectory, truth;
        bool sim3 = false, json = false;
        double max_difference = 0.01;
    };
    auto o = std::make_shared<Options>();
    auto* command = app.add_subcommand("eval", "Absolute trajectory error of a TUM trajectory against the truth (Umeyama alignment)");
    command->add_option("--trajectory", o->trajectory, "estimated trajectory (TUM: t tx ty tz qx qy qz qw)")->required();
    command->add_option("--truth", o->truth, "ground-truth trajectory (TUM)")->required();
    command->add_flag("--sim3", o->sim3, "align with scale too (monocular estimates)");
    command->add_option("--max-time-difference", o->max_difference, "seconds within which poses pair up")->capture_default_str();
    command->add_flag("--json", o->json, "print one JSON object");
    command->callback([o] {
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
