#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"
#include "bench_record.hpp"
#include "commands.hpp"
#include "gaze_stage.hpp"
#include "imu_stage.hpp"
#include "nid_stage.hpp"
#include "process_stage.hpp"
#include "render_stage.hpp"

namespace a4d::app {

namespace {
struct BenchCommandOptions {
    std::vector<std::string> stages;
    bool json = false;
    bench::BenchOptions bench;
};
const std::vector<std::string> kStages = {"render", "imu", "nid", "gaze"};
// Named only: the whole job on a 10 s recording takes minutes.
const std::vector<std::string> kNamedStages = {"process"};
}  // namespace

void add_bench_command(CLI::App& app) {
    auto* command = app.add_subcommand("bench", "Measure each stage against its baseline (stages: render, imu, nid, gaze; and process when named)");
    auto o = std::make_shared<BenchCommandOptions>();
    command->add_option("stages", o->stages, "stages to run (default: all)");
    command->add_flag("--json", o->json, "print one JSON array of {stage, case, metric, value, unit}");
    command->add_option("--iterations", o->bench.iterations, "timed repetitions per case")->capture_default_str();
    command->add_flag("--quick", o->bench.quick, "small cases only");
    command->add_option("--photos", o->bench.photos,
                        "process's field case: a folder of photographs for its walls (default: A4D_DATA_DIR/apriltag-real, else ../shared/data/apriltag-real; none: the case is left out)");
    command->callback([o] {
        std::vector<std::string> stages = o->stages.empty() ? kStages : o->stages;
        for (const auto& stage : stages) {
            if (std::find(kStages.begin(), kStages.end(), stage) == kStages.end() &&
                std::find(kNamedStages.begin(), kNamedStages.end(), stage) == kNamedStages.end()) {
                throw Error("unknown bench stage '" + stage + "' (known: render, imu, nid, gaze, process)");
            }
        }
        std::vector<bench::BenchRecord> records;
        std::unique_ptr<Context> context;  // only the GPU stages need one
        for (const auto& stage : stages) {
            std::vector<bench::BenchRecord> r;
            if (stage == "render") {
                if (!context) context = Context::create();
                r = bench::run_render_stage(*context, o->bench);
            } else if (stage == "nid") {
                if (!context) context = Context::create();
                r = bench::run_nid_stage(*context, o->bench);
            } else if (stage == "gaze") {
                if (!context) context = Context::create();
                r = bench::run_gaze_stage(*context, o->bench);
            } else if (stage == "imu") {
                r = bench::run_imu_stage(o->bench);
            } else if (stage == "process") {
                r = bench::run_process_stage(o->bench);
            }
            records.insert(records.end(), r.begin(), r.end());
        }
        std::printf("%s\n", (o->json ? bench::to_json(records) : bench::to_table(records)).c_str());
        // Out before the device goes (its validation count goes to stderr then): into a pipe, a
        // report longer than stdout's buffer was cut by that line.
        std::fflush(stdout);
    });
}

}  // namespace a4d::app
