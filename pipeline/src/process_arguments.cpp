#include "attention4d/pipeline/process_arguments.hpp"

#include <algorithm>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"

namespace a4d {

namespace {

// Options given as a JSON object whose keys are the options' long names without the dashes
// ("tracking-width": 320, "no-imu": true, …), each set unless the command line gave it; errors
// name `where` (the file, and where in it).
void apply_options(CLI::App& command, const nlohmann::json& options, const std::string& where) {
    if (!options.is_object()) throw Error(where + ": options are a JSON object of option names and values");
    for (const auto& [key, value] : options.items()) {
        CLI::Option* option = nullptr;
        try {
            option = command.get_option("--" + key);
        } catch (const CLI::OptionNotFound&) {
            throw Error(where + ": unknown option \"" + key + "\" (see a4d process --help)");
        }
        if (key == "config") throw Error(where + ": options cannot name a config file");
        if (option->count() > 0) continue;  // given on the command line
        std::string text = value.is_string() ? value.get<std::string>() : value.dump();
        try {
            // A flag's value as the command line would give it: true for "--no-imu" sets what
            // the flag's own default says (use_imu false), not the word "true".
            if (option->get_expected_min() == 0) text = option->get_flag_value(key, text);
            option->add_result(text);
            option->run_callback();
        } catch (const CLI::ParseError& e) {
            throw Error(where + ": option \"" + key + "\": " + e.what());
        }
    }
}

// --config FILE: the options of apply_options in a file; the command line wins over the file.
void apply_config(CLI::App& command, const std::string& path) {
    const nlohmann::json config = read_json_file(path, "config file");
    if (!config.is_object()) throw Error(path + ": a config file is a JSON object of option names and values");
    apply_options(command, config, path);
}

}  // namespace

void add_process_options(CLI::App& command, ProcessArguments& a) {
    ProcessOptions* o = &a.options;
    command.add_option("--config", a.config, "read options from this JSON file ({\"tracking-width\": 320, …}); the command line wins");
    command.add_option("--recording", o->recording, "Tobii Pro Glasses 3 folder, Pupil Cloud export or Pupil Player export");
    command.add_option("--camera", o->camera_file,
                       "scene camera calibration: a JSON camera_matrix + dist_coefs (as Pupil Cloud's scene_camera.json) or Pupil's "
                       ".intrinsics; replaces the recording's (a Pupil Player export has none)");
    command.add_option("--map", o->map, "the map: a glTF, OBJ or PLY file, or \"demo\" for the bundled room");
    command.add_option("--objects", o->objects, "objects.json (objects and people in the scene)");
    command.add_option("--wearers", o->wearers,
                       "the other wearers of a joint recording, in objects.json's format (what a4d study writes; docs/study.md)");
    command.add_option("--map-aoi", o->map_aoi, "AOI file for the map (gaze/aoi_labels.hpp's format); without one, the map's named nodes are its AOIs");
    command.add_flag("!--no-map-node-aois", o->map_aoi_from_names, "without --map-aoi, give the map no AOIs (rather than one per named node)");
    command.add_option("--initial-pose", a.initial_pose,
                       "camera-to-world pose at the first frame, \"tx ty tz qx qy qz qw\" (default: from anchor tags in --objects, "
                       "else searched for over the whole map)");
    command.add_option("--out", o->out, "output folder");
    command.add_option("--hint-radius", o->hint_radius_m, "treat --initial-pose as a hint: search the first frame's pose within this many metres")
        ->capture_default_str();
    command.add_option("--hint-angle", o->hint_angle_deg, "… and within this many degrees")->capture_default_str();
    command.add_option("--hint-candidates", o->hint_candidates, "poses tried by the search")->capture_default_str();
    command.add_flag("!--no-map-search", o->map_search,
                     "never search the whole map for the camera (neither the first pose without --initial-pose or anchor tags, nor after a loss)");
    command.add_option("--map-search-after-loss", o->map_search_after_loss_s,
                       "search the whole map for a camera lost this many seconds (0: never)")
        ->capture_default_str();
    command.add_option("--clock-offset", o->clock_offset_s, "seconds added to gaze times to put them on the video's clock")->capture_default_str();
    command.add_option("--tracking-width", o->tracking_width, "frames are tracked at this width in pixels (default: 320 for nid, 960 for features)");
    command
        .add_option("--localizer", o->localizer,
                    "nid: direct NID tracking, gaze through the ID pass; features: the paper's baseline (ORB + PnP, Embree gaze rays)")
        ->check(CLI::IsMember({"nid", "features"}))
        ->capture_default_str();
    command
        .add_option("--nid-kernel", o->nid_kernel,
                    "where nid computes NID: auto (native-cpu on a CPU device such as lavapipe, shared-atomics on a GPU), native-cpu, "
                    "shared-atomics or private-chunks (the Vulkan kernels)")
        ->check(CLI::IsMember({"auto", "native-cpu", "shared-atomics", "private-chunks"}))
        ->capture_default_str();
    command.add_option("--max-pose-gap", o->max_pose_gap_s, "gaze between tracked frames further apart than this many seconds gets no tracked pose")
        ->capture_default_str();
    command
        .add_option("--imu-horizon", o->imu_only_horizon_s,
                    "with an IMU: gaze up to this many seconds after the last tracked frame gets the filter's pose (pose_source imu_only); 0: none")
        ->capture_default_str();
    command
        .add_option("--imu-bridge", o->imu_bridge_max_s,
                    "with an IMU: gaze between two tracked frames with untracked ones between them, up to this many seconds apart, gets "
                    "the IMU's motion pinned at both ends (pose_source imu_bridged); 0: none")
        ->capture_default_str();
    command.add_option("--foveal-sigma", o->foveal_sigma_deg, "foveal attention's Gaussian, degrees")->capture_default_str();
    command.add_option("--ivt-threshold", o->ivt_threshold_deg_s, "I-VT velocity threshold, degrees per second")->capture_default_str();
    command.add_flag("!--no-imu", o->use_imu, "track without the IMU even when the recording has one");
    command.add_option("--gravity", a.gravity, "gravity in the map's frame, \"x y z\" m/s² (glTF maps are y-up)")->capture_default_str();
    command.add_flag("--quiet", o->quiet, "print nothing but errors");
    command.add_flag("!--no-overlay", o->overlay, "skip overlay.mp4 (the second pass over the video)");
    command.add_flag("!--no-report", o->report, "skip report.html (the results as a page for a browser)");
    command.add_flag("--resume", o->resume,
                     "continue the run in --out that stopped (an error, Ctrl-C, a kill): frames in its tracking.csv are kept, the rest tracked");
}

ProcessOptions finish_process_options(CLI::App& command, ProcessArguments& a) {
    if (!a.config.empty()) apply_config(command, a.config);
    ProcessOptions o = a.options;
    for (const auto& [name, value] :
         {std::pair<const char*, const std::string*>{"--recording", &o.recording}, {"--map", &o.map}, {"--out", &o.out}}) {
        if (value->empty()) throw Error(std::string(name) + " is required (on the command line or in --config)");
    }
    if (!a.initial_pose.empty()) o.initial_pose = parse_pose(a.initial_pose);
    std::istringstream g(a.gravity);
    if (!(g >> o.gravity_world.x() >> o.gravity_world.y() >> o.gravity_world.z())) {
        throw Error("--gravity must be three numbers \"x y z\", got '" + a.gravity + "'");
    }
    return o;
}

ProcessOptions parse_process_options(const nlohmann::json& options, const std::string& where) {
    CLI::App command{"a4d process", "process"};
    ProcessArguments parsed;
    add_process_options(command, parsed);
    apply_options(command, options, where);
    try {
        return finish_process_options(command, parsed);
    } catch (const Error& e) {
        throw Error(where + ": " + e.what());
    }
}

ProcessOptions parse_process_arguments(const std::vector<std::string>& arguments) {
    CLI::App command{"a4d process", "process"};
    ProcessArguments parsed;
    add_process_options(command, parsed);
    std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());  // CLI11 takes them last first
    try {
        command.parse(reversed);
    } catch (const CLI::ParseError& e) {
        throw Error(std::string("a4d process options: ") + e.what());
    }
    return finish_process_options(command, parsed);
}

}  // namespace a4d
