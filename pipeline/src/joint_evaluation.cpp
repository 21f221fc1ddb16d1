#include "attention4d/pipeline/joint_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/core/table_reader.hpp"
#include "attention4d/pipeline/social_metrics.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

struct SampleTarget {
    double time = 0;
    bool hit = false;
    std::string object, aoi;
};

std::vector<SampleTarget> targets(const std::string& path, const char* status, const char* object, const char* aoi) {
    TableReader table(path, "gaze table");
    const std::size_t t = table.column("time_s"), s = table.column(status), o = table.column(object), a = table.column(aoi);
    std::vector<SampleTarget> out;
    std::vector<std::string> f;
    while (table.next(f)) out.push_back({table.number(f[t]), f[s] == "hit", f[o], f[a]});
    return out;
}

bool same_pair(const SocialEpisode& a, const SocialEpisode& b) {
    return (a.first == b.first && a.second == b.second) || (a.first == b.second && a.second == b.first);
}
bool same_target(const SocialEpisode& a, const SocialEpisode& b) {
    return a.kind == b.kind && same_pair(a, b) && a.object == b.object && a.aoi == b.aoi;
}
double overlap(const SocialEpisode& a, const SocialEpisode& b) { return std::min(a.end_s, b.end_s) - std::max(a.start_s, b.start_s); }

EpisodeScore score(const std::string& kind, const std::vector<SocialEpisode>& truth, const std::vector<SocialEpisode>& found) {
    EpisodeScore s;
    s.kind = kind;
    std::vector<double> onsets;
    for (const SocialEpisode& t : truth) {
        if (t.kind != kind) continue;
        ++s.truth;
        const SocialEpisode* best = nullptr;
        for (const SocialEpisode& f : found)
            if (same_target(t, f) && overlap(t, f) > 0 && (!best || overlap(t, f) > overlap(t, *best))) best = &f;
        if (best) {
            ++s.matched;
            onsets.push_back(std::abs(best->start_s - t.start_s));
        }
    }
    for (const SocialEpisode& f : found) {
        if (f.kind != kind) continue;
        ++s.found;
        s.true_positives += std::any_of(truth.begin(), truth.end(), [&](const SocialEpisode& t) { return same_target(t, f) && overlap(t, f) > 0; });
    }
    s.precision = s.found ? double(s.true_positives) / double(s.found) : (s.truth ? 0.0 : 1.0);
    s.recall = s.truth ? double(s.matched) / double(s.truth) : 1.0;
    for (const double e : onsets) {
        s.onset_error_mean_s += e / double(onsets.size());
        s.onset_error_max_s = std::max(s.onset_error_max_s, e);
    }
    return s;
}

}  // namespace

JointEvaluation evaluate_joint_recording(const std::string& joint_folder, const std::string& truth_folder) {
    const std::string root = fs::exists(truth_folder + "/truth/joint.json") ? truth_folder : fs::path(truth_folder).parent_path().string();
    const nlohmann::json truth = read_json_file(root + "/truth/joint.json", "joint recording truth");
    const nlohmann::json summary = read_json_file(joint_folder + "/joint_summary.json", "joint recording summary");
    if (summary.value("state", "") != "finished") throw Error(joint_folder + "/joint_summary.json: the joint recording is not finished");
    JointEvaluation e;
    std::vector<std::string> names;
    for (const nlohmann::json& w : summary.at("wearers")) names.push_back(w.at("name").get<std::string>());
    for (const nlohmann::json& w : summary.at("wearers")) {
        const std::string name = w.at("name").get<std::string>();
        if (!truth.at("offsets_s").contains(name)) throw Error(root + "/truth/joint.json: no wearer \"" + name + "\"");
        ClockScore c{name, w.at("offset_s").get<double>(), truth["offsets_s"][name].get<double>(), 0, w.at("frame_period_s").get<double>()};
        c.error_s = c.offset_s - c.truth_s;
        e.clocks.push_back(c);
        // The samples on the other wearer: ours against the floor's, row for row.
        const std::vector<SampleTarget> ours = targets(joint_folder + "/" + name + "/gaze_hits.csv", "status", "object", "aoi");
        const std::vector<SampleTarget> floor = targets(root + "/" + name + "/truth/gaze.csv", "floor_status", "floor_object", "floor_aoi");
        if (ours.size() != floor.size()) {
            throw Error(joint_folder + "/" + name + "/gaze_hits.csv: " + std::to_string(ours.size()) + " rows, but the truth has " +
                        std::to_string(floor.size()) + " samples");
        }
        for (const std::string& other : names) {
            if (other == name) continue;
            WearerHitScore h;
            h.wearer = name;
            h.other = other;
            for (std::size_t i = 0; i < ours.size(); ++i) {
                if (std::abs(ours[i].time - floor[i].time) > 1e-6) throw Error(joint_folder + "/" + name + "/gaze_hits.csv: row " + std::to_string(i + 1) + " is not the truth's sample");
                const bool floor_on = floor[i].hit && floor[i].object == other, ours_on = ours[i].hit && ours[i].object == other;
                h.floor_on_other += floor_on;
                h.ours_on_other += ours_on;
                h.agreed += floor_on && ours_on && ours[i].aoi == floor[i].aoi;
            }
            h.agreement = h.floor_on_other ? double(h.agreed) / double(h.floor_on_other) : 1.0;
            e.hits.push_back(h);
        }
    }
    const std::vector<SocialEpisode> true_episodes = read_social_episodes(root + "/truth/social_episodes.csv");
    const std::vector<SocialEpisode> floor_episodes = read_social_episodes(root + "/truth/floor/social_episodes.csv");
    const std::vector<SocialEpisode> found = read_social_episodes(joint_folder + "/social_episodes.csv");
    for (const char* kind : {"mutual_gaze", "joint_attention"}) {
        e.ours.push_back(score(kind, true_episodes, found));
        e.floor.push_back(score(kind, true_episodes, floor_episodes));
        e.ours_to_floor.push_back(score(kind, floor_episodes, found));
    }
    return e;
}

nlohmann::json to_json(const JointEvaluation& e) {
    nlohmann::json out = {{"hits", nlohmann::json::array()}, {"clocks", nlohmann::json::array()}, {"episodes", nlohmann::json::array()}};
    for (const WearerHitScore& h : e.hits) {
        out["hits"].push_back({{"wearer", h.wearer}, {"other", h.other}, {"floor_on_other", h.floor_on_other}, {"agreed", h.agreed},
                               {"ours_on_other", h.ours_on_other}, {"agreement", h.agreement}});
    }
    for (const ClockScore& c : e.clocks) {
        out["clocks"].push_back({{"wearer", c.wearer}, {"offset_s", c.offset_s}, {"truth_s", c.truth_s}, {"error_s", c.error_s}, {"frame_period_s", c.frame_period_s}});
    }
    for (std::size_t k = 0; k < e.ours.size(); ++k) {
        for (const auto& [who, s] : {std::pair<const char*, const EpisodeScore*>{"ours", &e.ours[k]}, {"floor", &e.floor[k]},
                                     {"ours_to_floor", &e.ours_to_floor[k]}}) {
            out["episodes"].push_back({{"of", who}, {"kind", s->kind}, {"truth", s->truth}, {"found", s->found}, {"matched", s->matched},
                                       {"precision", s->precision}, {"recall", s->recall}, {"onset_error_mean_s", s->onset_error_mean_s},
                                       {"onset_error_max_s", s->onset_error_max_s}});
        }
    }
    return out;
}

std::string joint_evaluation_table(const JointEvaluation& e) {
    std::string text;
    char line[400];
    for (const ClockScore& c : e.clocks) {
        std::snprintf(line, sizeof line, "clock of %s: offset %.4f s, truth %.4f s, error %+.4f s (a frame: %.4f s)\n", c.wearer.c_str(), c.offset_s,
                      c.truth_s, c.error_s, c.frame_period_s);
        text += line;
    }
    for (const WearerHitScore& h : e.hits) {
        std::snprintf(line, sizeof line, "%s on %s: %zu of the floor's %zu samples mapped there with the same AOI (%.4f); %zu samples of ours on %s\n",
                      h.wearer.c_str(), h.other.c_str(), h.agreed, h.floor_on_other, h.agreement, h.ours_on_other, h.other.c_str());
        text += line;
    }
    for (std::size_t k = 0; k < e.ours.size(); ++k) {
        for (const auto& [who, s] : {std::pair<const char*, const EpisodeScore*>{"ours", &e.ours[k]}, {"floor", &e.floor[k]},
                                     {"ours to the floor", &e.ours_to_floor[k]}}) {
            std::snprintf(line, sizeof line, "%-15s %-17s: %zu true, %zu found, precision %.3f, recall %.3f, onset error mean %.0f ms, max %.0f ms\n",
                          s->kind.c_str(), who, s->truth, s->found, s->precision, s->recall, 1e3 * s->onset_error_mean_s, 1e3 * s->onset_error_max_s);
            text += line;
        }
    }
    return text;
}

}  // namespace a4d
