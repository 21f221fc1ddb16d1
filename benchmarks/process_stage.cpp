#include "process_stage.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/localization/nid_evaluator.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "attention4d/pipeline/process.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"

namespace fs = std::filesystem;

namespace a4d::bench {

namespace {

// Total milliseconds of the trace's spans by name.
std::map<std::string, double> span_totals(const std::string& profile) {
    std::map<std::string, double> totals;
    const nlohmann::json trace = read_json_file(profile, "trace");  // kept: a range-for over a temporary's member dangles
    for (const auto& event : trace["traceEvents"]) {
        if (event.value("ph", "") == "X") totals[event["name"].get<std::string>()] += event["dur"].get<double>() * 1e-3;
    }
    return totals;
}

}  // namespace

std::vector<BenchRecord> run_process_stage(const BenchOptions& options) {
    const fs::path folder = fs::temp_directory_path() / ("a4d_bench_process_" + std::to_string(::getpid()));
    fs::remove_all(folder);
    SynthOptions synth;
    synth.out = (folder / "recording").string();
    synth.duration_s = options.quick ? 2.0 : 10.0;
    if (options.quick) synth.width = 640, synth.height = 360;
    synth.quiet = true;
    synth.codec = SynthCodec::mpeg4;  // what the baselines were measured on
    const SynthSummary made = write_synthetic_recording(synth);
    const Trajectory truth = read_tum(synth.out + "/truth/camera.tum");
    const std::string name = std::to_string(synth.width) + "x" + std::to_string(synth.height) + "_" +
                             std::to_string(static_cast<int>(synth.duration_s)) + "s";

    std::vector<BenchRecord> records;
    // Each tracking width with the device's own NID kernel; at 320 also with its Vulkan shader
    // where that is not the default (on a CPU device: the native kernel's gain, in the same run).
    struct Case {
        std::uint32_t width;
        std::string nid_kernel;
    };
    std::vector<Case> cases = {{320, "auto"}};
    if (default_nid_kernel(*Context::create()) == NidKernel::native_cpu) cases.push_back({320, "private-chunks"});
    if (!options.quick) cases.push_back({640, "auto"});
    for (const auto& [width, nid_kernel] : cases) {
        ProcessOptions process;
        process.recording = synth.out;
        process.map = "demo";
        process.initial_pose = parse_pose(made.initial_pose);
        process.out = (folder / ("out_" + std::to_string(width) + "_" + nid_kernel)).string();
        process.tracking_width = width;
        process.nid_kernel = nid_kernel;
        process.quiet = true;
        run_process(process);
        const nlohmann::json summary = read_json_file(process.out + "/summary.json", "summary");
        const std::string c = name + "_track" + std::to_string(width) + (nid_kernel == "auto" ? "" : "_" + nid_kernel);
        const double frames = summary["frames"].get<double>();
        records.push_back({"process", c, "real_time_factor", summary["real_time_factor"].get<double>(), "x"});
        records.push_back({"process", c, "wall_s", summary["wall_time_s"].get<double>(), "s"});
        records.push_back({"process", c, "tracked_share", summary["tracking_success_rate"].get<double>(), "fraction"});
        const std::map<std::string, double> spans = span_totals(process.out + "/profile.json");
        for (const char* stage : {"decode", "undistort", "track", "apriltags"}) {
            const auto found = spans.find(stage);
            if (found != spans.end()) records.push_back({"process", c, std::string(stage) + "_ms_per_frame", found->second / frames, "ms"});
        }
        for (const char* stage : {"gaze batch", "attention outputs", "overlay video", "device and pipelines"}) {
            const auto found = spans.find(stage);
            if (found != spans.end()) {
                std::string metric = stage;
                for (char& ch : metric) ch = ch == ' ' ? '_' : ch;
                records.push_back({"process", c, metric + "_s", found->second * 1e-3, "s"});
            }
        }
        // The trajectory against the truth at the frames' times.
        const Trajectory tracked = read_tum(process.out + "/trajectory.tum");
        double sum = 0, worst = 0;
        std::size_t matched = 0;
        for (const StampedPose& p : tracked) {
            Eigen::Isometry3d at;
            if (!interpolate_pose(truth, p.time, at, 0.05)) continue;
            const double e = (p.pose.translation() - at.translation()).norm();
            sum += e, worst = std::max(worst, e), ++matched;
        }
        records.push_back({"process", c, "trajectory_mean_error_mm", matched ? 1e3 * sum / matched : std::nan(""), "mm"});
        records.push_back({"process", c, "trajectory_max_error_mm", 1e3 * worst, "mm"});
    }
    fs::remove_all(folder);
    return records;
}

}  // namespace a4d::bench
