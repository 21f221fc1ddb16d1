#include <cstdio>
#include <memory>
#include <sstream>

#include "attention4d/core/error.hpp"
#include "commands.hpp"
#include "attention4d/pipeline/synth_scenarios.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"

namespace a4d::app {

void add_synth_command(CLI::App& app) {
    auto o = std::make_shared<SynthOptions>();
    auto size = std::make_shared<std::string>("1920x1080");
    auto codec = std::make_shared<std::string>("h264");
    auto* command = app.add_subcommand("synth", "Write a recording with known truth (Tobii Pro Glasses 3 layout, truth/ beside it)");
    std::string scenarios;
    for (const std::string& name : synth_scenario_names()) scenarios += (scenarios.empty() ? "" : ", ") + name;
    command->add_option("--scenario", o->scenario, "what happens in it: " + scenarios)->capture_default_str();
    command->add_option("--out", o->out, "the recording folder to write")->required();
    command->add_option("--seed", o->seed, "random seed (noise, fixations, blinks)")->capture_default_str();
    command->add_option("--duration", o->duration_s, "seconds")->capture_default_str();
    command->add_option("--size", *size, "scene camera WxH")->capture_default_str();
    command->add_option("--fps", o->fps, "scene video frame rate")->capture_default_str();
    command->add_option("--gaze-rate", o->gaze_hz, "gaze samples per second")->capture_default_str();
    command->add_option("--imu-rate", o->imu_hz, "IMU samples per second")->capture_default_str();
    command->add_option("--gaze-noise", o->gaze_noise_deg, "angular gaze noise, degrees (1 sigma)")->capture_default_str();
    command->add_option("--gaze-bias", o->gaze_bias_deg, "constant calibration error, degrees")->capture_default_str();
    command->add_option("--motion-blur", o->motion_blur_ms, "exposure time the video is blurred over, ms (0: sharp)")->capture_default_str();
    command->add_option("--codec", *codec, "scene video: h264 (libx264 through the ffmpeg tool, with B-frames, as users' videos are) or mpeg4 (OpenCV's, no B-frames)")->capture_default_str();
    command->add_option("--b-frames", o->b_frames, "H.264 B-frames between reference frames (default 3; 0: none)");
    command->add_option("--photos", o->photos, "a folder of photographs (JPEG/PNG) for the walls, floor and poster instead of the procedural patterns; tags listed in a <photo>.txt beside one are painted out (e.g. ../shared/data/apriltag-real)");
    command->add_flag("--map-gap", o->map_gap, "write map.glb as a scan of the world: another exposure and white balance, blurred textures, mm of geometry noise, small objects missing (the world: truth/world.glb)");
    command->add_option("--scan-triangles", o->scan_triangles, "with --map-gap: cut the scan's surfaces as densely as a scanner's mesh, to at least this many triangles (e.g. 1000000)");
    command->add_option("--person", o->person_model, "a skinned person who walks about: \"figure\" (the project's own) or a glTF with a skin and a walk clip, e.g. CesiumMan.glb");
    command->add_flag("--quiet", o->quiet, "print nothing but errors");
    command->callback([o, size, codec] {
        o->codec = video_codec(*codec);
        if (o->scan_triangles > 0 && !o->map_gap) throw Error("a4d synth: --scan-triangles makes the map a dense scan; it needs --map-gap");
        char x = 0;
        std::istringstream in(*size);
        if (!(in >> o->width >> x >> o->height) || x != 'x') throw Error("--size must be WxH, e.g. 1920x1080, got '" + *size + "'");
        if (!o->quiet && o->person_model.empty() && synth_scenario(o->scenario).person)
            std::printf("note: scenario %s has a person walking about: give --person figure (or a skinned glTF); written without\n",
                        o->scenario.c_str());
        const SynthSummary s = write_synthetic_recording(*o);
        if (!o->quiet) {
            std::printf("%s: %llu frames, %llu gaze samples (%llu valid), %llu IMU samples\ninitial pose: %s\n", o->out.c_str(),
                        static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.gaze_samples),
                        static_cast<unsigned long long>(s.valid_gaze_samples), static_cast<unsigned long long>(s.imu_samples),
                        s.initial_pose.c_str());
        }
    });
}

}  // namespace a4d::app
