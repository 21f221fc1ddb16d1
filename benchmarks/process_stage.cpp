#include "process_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/localization/nid_evaluator.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "attention4d/pipeline/process.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"
#include "peak_memory.hpp"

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

// The sum of a CSV file's numeric column (empty fields, as lost frames have, count 0).
double column_sum(const std::string& path, const std::string& name) {
    CsvRows rows(path);
    const std::size_t column = rows.column(name);
    double sum = 0;
    for (std::vector<std::string> fields; rows.next(fields);)
        if (!fields[column].empty()) sum += rows.number(fields, column);
    return sum;
}

// The photographs of the field case: --photos, else the shared data's AprilTag photographs
// (A4D_DATA_DIR, else ../shared/data from where the bench runs); empty where there are none.
std::string field_photos(const BenchOptions& options) {
    if (!options.photos.empty()) return options.photos;
    const char* data = std::getenv("A4D_DATA_DIR");
    const fs::path folder = fs::path(data ? data : "../shared/data") / "apriltag-real";
    return fs::is_directory(folder) ? folder.string() : std::string();
}

// `a4d process` with these options (the initial pose as the synth wrote it) in a process of its
// own (this program again), and that process's peak resident memory in MB: nothing an earlier
// case left in this one counts. The peak is its VmHWM, read while it runs (a high-water mark:
// the last read before it exits is its peak); not wait4's ru_maxrss, which Linux carries across
// exec from the parent's.
std::optional<double> process_in_child(const ProcessOptions& o, const std::string& initial_pose) {
    std::vector<std::string> arguments{"a4d", "process", "--recording", o.recording, "--map", o.map, "--out", o.out, "--tracking-width",
                                       std::to_string(o.tracking_width), "--nid-kernel", o.nid_kernel, "--quiet"};
    if (!o.objects.empty()) arguments.insert(arguments.end(), {"--objects", o.objects});
    if (!initial_pose.empty()) arguments.insert(arguments.end(), {"--initial-pose", initial_pose});
    std::vector<char*> argv;
    for (std::string& a : arguments) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t child = 0;
    if (posix_spawn(&child, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) throw Error("bench process: cannot start a4d process");
    const std::string status_file = "/proc/" + std::to_string(child) + "/status";
    std::optional<double> peak_mb;
    int status = 0;
    while (waitpid(child, &status, WNOHANG) == 0) {
        if (const auto read = peak_memory_mb(status_file)) peak_mb = read;
        usleep(20'000);
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw Error("bench process: a4d process on " + o.recording + " failed");
    return peak_mb;
}

}  // namespace

std::vector<BenchRecord> run_process_stage(const BenchOptions& options) {
    const fs::path folder = fs::temp_directory_path() / ("a4d_bench_process_" + std::to_string(::getpid()));
    fs::remove_all(folder);
    std::vector<BenchRecord> records;
    // One recording's cases: each tracking width with the device's own NID kernel, or the one named.
    struct Case {
        std::uint32_t width;
        std::string nid_kernel;
    };
    // own_process: each case in an `a4d process` of its own (its peak memory its alone).
    const auto run_cases = [&](const SynthOptions& synth, const std::string& name, bool with_objects, const std::vector<Case>& cases,
                               bool own_process = false) {
        const SynthSummary made = write_synthetic_recording(synth);
        const Trajectory truth = read_tum(synth.out + "/truth/camera.tum");
        for (const auto& [width, nid_kernel] : cases) {
            ProcessOptions process;
            process.recording = synth.out;
            process.map = with_objects ? synth.out + "/map.glb" : "demo";
            if (with_objects) process.objects = synth.out + "/objects.json";
            process.initial_pose = parse_pose(made.initial_pose);
            process.out = (folder / (name + "_out_" + std::to_string(width) + "_" + nid_kernel)).string();
            process.tracking_width = width;
            process.nid_kernel = nid_kernel;
            process.quiet = true;
            std::optional<double> peak_mb;
            if (own_process) {
                peak_mb = process_in_child(process, made.initial_pose);
            } else {
                const bool measured_memory = reset_peak_memory();
                run_process(process);
                if (measured_memory) peak_mb = peak_memory_mb();
            }
            const nlohmann::json summary = read_json_file(process.out + "/summary.json", "summary");
            const std::string c = name + "_track" + std::to_string(width) + (nid_kernel == "auto" ? "" : "_" + nid_kernel);
            const double frames = summary["frames"].get<double>();
            records.push_back({"process", c, "real_time_factor", summary["real_time_factor"].get<double>(), "x"});
            records.push_back({"process", c, "wall_s", summary["wall_time_s"].get<double>(), "s"});
            records.push_back({"process", c, "tracked_share", summary["tracking_success_rate"].get<double>(), "fraction"});
            if (peak_mb) records.push_back({"process", c, "peak_rss_mb", *peak_mb, "MB"});
            const std::map<std::string, double> spans = span_totals(process.out + "/profile.json");
            // A span's total as a record: its name with underscores, per frame (ms) or whole (s).
            const auto span_record = [&](const std::string& stage, double scale, const std::string& suffix, const std::string& unit) {
                const auto found = spans.find(stage);
                if (found == spans.end()) return;
                std::string metric = stage;
                std::replace(metric.begin(), metric.end(), ' ', '_');
                records.push_back({"process", c, metric + suffix, found->second * scale, unit});
            };
            // AprilTags run beside the tracking; what the frame loop waits for them is its own span.
            for (const char* stage : {"decode", "undistort", "track", "apriltags", "wait for apriltags"})
                span_record(stage, 1.0 / frames, "_ms_per_frame", "ms");
            for (const char* stage : {"gaze batch", "attention outputs", "overlay video", "device and pipelines"})
                span_record(stage, 1e-3, "_s", "s");
            // NID evaluations a frame, from tracking.csv (lost frames' recovery searches included).
            records.push_back({"process", c, "evaluations_per_frame", column_sum(process.out + "/tracking.csv", "evaluations") / frames, "evaluations"});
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
    };

    // The walk round the demo room: the bundled map, no objects.
    SynthOptions walk;
    walk.out = (folder / "walk").string();
    walk.duration_s = options.quick ? 2.0 : 10.0;
    if (options.quick) walk.width = 640, walk.height = 360;
    walk.quiet = true;
    walk.codec = VideoCodec::mpeg4;  // what the baselines were measured on
    std::vector<Case> cases = {{320, "auto"}};
    if (default_nid_kernel(*Context::create()) == NidKernel::native_cpu) cases.push_back({320, "private-chunks"});
    if (!options.quick) cases.push_back({640, "auto"});
    run_cases(walk, std::to_string(walk.width) + "x" + std::to_string(walk.height) + "_" + std::to_string(static_cast<int>(walk.duration_s)) + "s", false,
              cases);

    // Long recordings: the same walk at 320×180 for 10 s and for 10 minutes. Peak memory must not
    // grow with the length: the long case's peak over the short one's, each in a process of its
    // own (in this one, what the cases before left behind would count, and more for the later).
    if (!options.quick) {
        const auto peak_of = [&](const std::string& c) -> std::optional<double> {
            for (const BenchRecord& r : records)
                if (r.case_name == c && r.metric == "peak_rss_mb") return r.value;
            return std::nullopt;
        };
        std::vector<std::string> names;
        for (double seconds : {10.0, 600.0}) {
            SynthOptions small = walk;
            small.out = (folder / ("walk_" + std::to_string(static_cast<int>(seconds)) + "s")).string();
            small.duration_s = seconds;
            small.width = 320, small.height = 180;
            names.push_back("320x180_" + std::to_string(static_cast<int>(seconds)) + "s");
            run_cases(small, names.back(), false, {{320, "auto"}}, true);
            fs::remove_all(small.out);  // 10 minutes of video
        }
        const auto short_peak = peak_of(names[0] + "_track320"), long_peak = peak_of(names[1] + "_track320");
        if (short_peak && long_peak) records.push_back({"process", names[1] + "_track320", "peak_rss_vs_10s", *long_peak / *short_peak, "x"});
    }

    // The field case: photographs on walls, floor and poster, a scanned map, the board carried,
    // a person walking, looks away at up to ~200°/s.
    const std::string photos = options.quick ? std::string() : field_photos(options);
    if (!options.quick && photos.empty()) {
        std::fprintf(stderr, "bench process: the field case is left out: no photographs (--photos DIR, or A4D_DATA_DIR/apriltag-real)\n");
    } else if (!photos.empty()) {
        SynthOptions field;
        field.scenario = "field";
        field.out = (folder / "field").string();
        field.duration_s = 10.0;
        field.width = 1280, field.height = 720;
        field.photos = photos;
        field.person_model = kBuiltInFigure;
        field.map_gap = true;
        field.quiet = true;
        field.codec = VideoCodec::mpeg4;
        run_cases(field, "1280x720_10s_field", true, {{320, "auto"}});
        // The scan case: the same, tracked against the scan as a scanner's mesh would be, a
        // million triangles.
        SynthOptions scan = field;
        scan.out = (folder / "scan").string();
        scan.scan_triangles = 1'000'000;
        run_cases(scan, "1280x720_10s_scan1m", true, {{320, "auto"}});
    }
    fs::remove_all(folder);
    return records;
}

}  // namespace a4d::bench
