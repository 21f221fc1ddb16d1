#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/inspect.hpp"
#include "commands.hpp"

namespace a4d::app {

namespace {

void run_inspect(const std::string& folder, const std::string& camera_file, bool json) {
    const nlohmann::json out = inspect_recording(folder, {camera_file});
    if (json) {
        std::printf("%s\n", out.dump(2).c_str());
        return;
    }
    const auto count = [&](const char* key) { return static_cast<unsigned long long>(out[key].get<std::uint64_t>()); };
    const nlohmann::json& k = out["camera"];
    std::printf("%s recording in %s\n", out["format"].get<std::string>().c_str(), out["folder"].get<std::string>().c_str());
    std::printf("  duration      %.3f s (%s)\n", out["duration_s"].get<double>(),
                out["duration_source"] == "metadata" ? "from the metadata" : "span of the gaze samples");
    std::printf("  scene frames  %llu at %.2f Hz\n", count("frames"), out["frame_rate_hz"].get<double>());
    std::printf("  gaze samples  %llu: %llu valid (%llu from one eye only), %llu empty (blinks, tracking loss); %.1f Hz\n", count("gaze_samples"),
                count("valid_gaze_samples"), count("one_eye_gaze_samples"), count("empty_gaze_samples"), out["gaze_rate_hz"].get<double>());
    std::printf("  IMU samples   %llu\n", count("imu_samples"));
    std::printf("  scene camera  %ux%u, f = (%.2f, %.2f), c = (%.2f, %.2f), %s%s\n", k["width"].get<unsigned>(), k["height"].get<unsigned>(),
                k["fx"].get<double>(), k["fy"].get<double>(), k["cx"].get<double>(), k["cy"].get<double>(), k["model"].get<std::string>().c_str(),
                k["calibrated"].get<bool>() ? "" : " (nominal: no calibration in the folder; give one with --camera)");
    for (const auto& w : out["warnings"]) std::printf("  warning: %s\n", w.get<std::string>().c_str());
}

}  // namespace

void add_inspect_command(CLI::App& app) {
    auto folder = std::make_shared<std::string>();
    auto camera_file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto* command = app.add_subcommand("inspect", "Says what a recording folder holds: format, duration, frames, gaze and IMU samples, camera model");
    command->add_option("recording", *folder, "Tobii Pro Glasses 3 folder, Pupil Cloud export or Pupil Player export")->required();
    command->add_option("--camera", *camera_file,
                        "scene camera calibration: a JSON camera_matrix + dist_coefs or Pupil's .intrinsics; replaces the recording's");
    command->add_flag("--json", *json, "print one JSON object");
    command->callback([folder, camera_file, json] { run_inspect(*folder, *camera_file, *json); });
}

}  // namespace a4d::app
