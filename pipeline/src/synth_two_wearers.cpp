// `a4d synth --scenario two-wearers`: two recordings of one world, a study of them with their
// joint recording, and the truth of what their eyes did together.
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/core/table_reader.hpp"
#include "attention4d/pipeline/social_metrics.hpp"
#include "attention4d/pipeline/synth_scenarios.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace a4d {

namespace {

// A wearer's truth/gaze.csv as social_metrics reads gaze: the exact gaze's hits (truth) or the
// written gaze's with the true poses (floor), on the joint clock.
WearerGaze truth_gaze(const std::string& path, const std::string& name, double offset, bool floor) {
    TableReader table(path, "synthetic gaze truth");
    const std::size_t time = table.column("time_s"), status = table.column(floor ? "floor_status" : "status"),
                      object = table.column(floor ? "floor_object" : "object"), aoi = table.column(floor ? "floor_aoi" : "aoi");
    WearerGaze gaze;
    gaze.name = name;
    std::vector<std::string> f;
    while (table.next(f)) gaze.samples.push_back({table.number(f[time]) + offset, f[status] == "hit", f[object], f[aoi]});
    return gaze;
}

std::string first_line(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line;
}

}  // namespace

SynthSummary write_two_wearer_recordings(const SynthOptions& o) {
    if (o.out.empty()) throw Error("a4d synth: --out is required");
    if (o.duration_s < 13.0) throw Error("a4d synth: two-wearers needs --duration 13 or more (its story ends at 13 s)");
    const TwoWearerScenarios scenarios = two_wearer_scenarios();
    const std::pair<const char*, const SynthScenario*> wearers[] = {{"A", &scenarios.a}, {"B", &scenarios.b}};
    const double offsets[] = {0.0, scenarios.b_start_s};
    SynthSummary first;
    std::uint32_t seed = o.seed;
    for (const auto& [name, scenario] : wearers) {
        SynthOptions own = o;
        own.out = o.out + "/" + name;
        own.seed = seed++;  // their own noise and blinks
        own.person_model.clear();
        const SynthSummary summary = write_scenario_recording(*scenario, own);
        if (std::string(name) == "A") first = summary;
    }
    fs::create_directories(o.out + "/truth");
    // The study of the two: each wearer's first pose given, their clocks met by the event.
    json participants = json::array();
    for (const auto& [name, scenario] : wearers) {
        participants.push_back({{"id", name},
                                {"recordings", {{{"id", "joint"}, {"folder", name}, {"initial_pose", first_line(o.out + "/" + name + "/truth/initial_pose.txt")}}}}});
    }
    const json study = {{"name", "two-wearers"},
                        {"map", "A/map.glb"},
                        {"options", {{"no-overlay", true}}},
                        {"participants", participants},
                        {"joint_recordings", {{{"id", "pair"}, {"sync_event", "sync"}, {"wearers", {{{"recording", "A/joint"}}, {{"recording", "B/joint"}}}}}}}};
    write_json_file(o.out + "/study.json", study);
    write_json_file(o.out + "/truth/joint.json",
                    {{"joint_recording", "pair"}, {"clock", "A's"}, {"offsets_s", {{"A", offsets[0]}, {"B", offsets[1]}}}, {"sync_event", "sync"}});
    for (const bool floor : {false, true}) {
        std::vector<WearerGaze> gaze;
        for (std::size_t w = 0; w < 2; ++w) gaze.push_back(truth_gaze(o.out + "/" + wearers[w].first + "/truth/gaze.csv", wearers[w].first, offsets[w], floor));
        const std::string folder = o.out + "/truth" + (floor ? "/floor" : "");
        fs::create_directories(folder);
        write_social_metrics(social_metrics(gaze, SocialSettings{}), "pair", folder);
    }
    return first;
}

}  // namespace a4d
