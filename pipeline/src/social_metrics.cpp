#include "attention4d/pipeline/social_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_reader.hpp"
#include "attention4d/core/table_text.hpp"

namespace a4d {

namespace {

// The wearer's usual time between samples (the dwell a look's last sample adds).
double sample_interval(const WearerGaze& wearer) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < wearer.samples.size(); ++i) steps.push_back(wearer.samples[i].time - wearer.samples[i - 1].time);
    if (steps.empty()) return 0;
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    return std::max(0.0, steps[steps.size() / 2]);
}

double overlap_start(const GazeLook& a, const GazeLook& b) { return std::max(a.start_s, b.start_s); }
double overlap_end(const GazeLook& a, const GazeLook& b) { return std::min(a.end_s, b.end_s); }

}  // namespace

std::vector<GazeLook> gaze_looks(const WearerGaze& wearer, const SocialSettings& settings) {
    const double interval = sample_interval(wearer);
    // Per target, the runs of samples on it, bridged across short gaps.
    std::map<std::pair<std::string, std::string>, std::vector<GazeLook>> runs;
    std::map<std::pair<std::string, std::string>, double> last_seen;
    for (const WearerSample& s : wearer.samples) {
        if (!s.hit) continue;
        const std::pair<std::string, std::string> target{s.object, s.aoi};
        std::vector<GazeLook>& looks = runs[target];
        const auto seen = last_seen.find(target);
        if (looks.empty() || seen == last_seen.end() || s.time - seen->second > settings.merge_gap_s + 1e-9) {
            looks.push_back({s.time, s.time + interval, s.object, s.aoi});
        } else {
            looks.back().end_s = s.time + interval;
        }
        last_seen[target] = s.time;
    }
    std::vector<GazeLook> out;
    for (auto& [target, looks] : runs)
        for (const GazeLook& look : looks)
            if (look.end_s - look.start_s >= settings.min_duration_s - 1e-9) out.push_back(look);
    std::sort(out.begin(), out.end(), [](const GazeLook& a, const GazeLook& b) { return a.start_s < b.start_s; });
    return out;
}

SocialMetrics social_metrics(const std::vector<WearerGaze>& wearers, const SocialSettings& settings) {
    SocialMetrics out;
    out.joint_start_s = -1e300;
    out.joint_end_s = 1e300;
    std::vector<std::vector<GazeLook>> looks;
    std::vector<double> intervals;
    for (const WearerGaze& wearer : wearers) {
        looks.push_back(gaze_looks(wearer, settings));
        intervals.push_back(sample_interval(wearer));
        if (!wearer.samples.empty()) {
            out.joint_start_s = std::max(out.joint_start_s, wearer.samples.front().time);
            out.joint_end_s = std::min(out.joint_end_s, wearer.samples.back().time);
        }
    }
    if (out.joint_start_s > out.joint_end_s) out.joint_start_s = out.joint_end_s = 0;
    const auto on_face_of = [&](std::size_t looker, std::size_t other) {
        std::vector<GazeLook> face;
        for (const GazeLook& look : looks[looker])
            if (look.object == wearers[other].name && look.aoi == settings.face_aoi) face.push_back(look);
        return face;
    };
    for (std::size_t a = 0; a < wearers.size(); ++a) {
        for (std::size_t b = a + 1; b < wearers.size(); ++b) {
            const double within = std::max(intervals[a], intervals[b]);  // onsets this close: nobody led
            // Mutual gaze: overlaps of a's looks at b's face and b's at a's.
            for (const GazeLook& x : on_face_of(a, b)) {
                for (const GazeLook& y : on_face_of(b, a)) {
                    const double start = overlap_start(x, y), end = overlap_end(x, y);
                    if (end - start < settings.min_duration_s - 1e-9) continue;
                    SocialEpisode e{"mutual_gaze", wearers[a].name, wearers[b].name, "", "", "", start, end, std::abs(x.start_s - y.start_s)};
                    if (std::abs(x.start_s - y.start_s) >= within) e.leader = x.start_s < y.start_s ? wearers[a].name : wearers[b].name;
                    out.episodes.push_back(e);
                }
            }
            // Joint attention: the same target (neither of the pair; the map only where it has an
            // AOI there), onsets within the lag, overlapping.
            for (const GazeLook& x : looks[a]) {
                if (x.object == wearers[a].name || x.object == wearers[b].name || (x.object == "map" && x.aoi.empty())) continue;
                for (const GazeLook& y : looks[b]) {
                    if (y.object != x.object || y.aoi != x.aoi) continue;
                    const double lag = std::abs(x.start_s - y.start_s);
                    const double start = overlap_start(x, y), end = overlap_end(x, y);
                    if (lag > settings.lag_s + 1e-9 || end - start < settings.min_duration_s - 1e-9) continue;
                    SocialEpisode e{"joint_attention", wearers[a].name, wearers[b].name, "", x.object, x.aoi, start, end, lag};
                    if (lag >= within) e.leader = x.start_s < y.start_s ? wearers[a].name : wearers[b].name;
                    out.episodes.push_back(e);
                }
            }
        }
    }
    std::sort(out.episodes.begin(), out.episodes.end(), [](const SocialEpisode& x, const SocialEpisode& y) { return x.start_s < y.start_s; });
    for (std::size_t a = 0; a < wearers.size(); ++a) {
        for (std::size_t b = 0; b < wearers.size(); ++b) {
            if (a == b) continue;
            PairMetrics m;
            m.looker = wearers[a].name;
            m.looked_at = wearers[b].name;
            for (const GazeLook& look : on_face_of(a, b)) {
                ++m.face_looks;
                m.face_look_total_s += look.end_s - look.start_s;
                if (m.time_to_first_face_look_s < 0) m.time_to_first_face_look_s = std::max(0.0, look.start_s - out.joint_start_s);
            }
            if (m.face_looks > 0) m.face_look_mean_s = m.face_look_total_s / static_cast<double>(m.face_looks);
            for (const SocialEpisode& e : out.episodes) {
                const bool pair = (e.first == m.looker && e.second == m.looked_at) || (e.first == m.looked_at && e.second == m.looker);
                if (!pair) continue;
                if (e.kind == "mutual_gaze") {
                    ++m.mutual_gaze_episodes;
                    m.mutual_gaze_total_s += e.end_s - e.start_s;
                    m.mutual_gaze_initiated += e.leader == m.looker;
                } else {
                    ++m.joint_attention_episodes;
                    m.joint_attention_total_s += e.end_s - e.start_s;
                    m.joint_attention_led += e.leader == m.looker;
                }
            }
            out.pairs.push_back(m);
        }
    }
    return out;
}

namespace {

std::string ms(double seconds) { return ten_digit_decimal(seconds * 1000.0); }

void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(path + ": could not write");
}

}  // namespace

void write_social_metrics(const SocialMetrics& metrics, const std::string& joint_id, const std::string& folder) {
    std::string pairs =
        "joint_recording,looker,looked_at,face_looks,face_look_total_ms,face_look_mean_ms,time_to_first_face_look_ms,"
        "mutual_gaze_episodes,mutual_gaze_total_ms,mutual_gaze_initiated,joint_attention_episodes,joint_attention_total_ms,joint_attention_led\n";
    for (const PairMetrics& m : metrics.pairs) {
        pairs += csv_field(joint_id) + "," + csv_field(m.looker) + "," + csv_field(m.looked_at) + "," + std::to_string(m.face_looks) + "," +
                 ms(m.face_look_total_s) + "," + (m.face_looks ? ms(m.face_look_mean_s) : "") + "," +
                 (m.time_to_first_face_look_s >= 0 ? ms(m.time_to_first_face_look_s) : "") + "," + std::to_string(m.mutual_gaze_episodes) + "," +
                 ms(m.mutual_gaze_total_s) + "," + std::to_string(m.mutual_gaze_initiated) + "," + std::to_string(m.joint_attention_episodes) + "," +
                 ms(m.joint_attention_total_s) + "," + std::to_string(m.joint_attention_led) + "\n";
    }
    write_file(folder + "/social_metrics.csv", pairs);
    std::string episodes = "joint_recording,kind,first,second,leader,object,aoi,start_s,end_s,duration_ms,lag_ms\n";
    for (const SocialEpisode& e : metrics.episodes) {
        episodes += csv_field(joint_id) + "," + e.kind + "," + csv_field(e.first) + "," + csv_field(e.second) + "," + csv_field(e.leader) + "," +
                    csv_field(e.object) + "," + csv_field(e.aoi) + "," + ten_digit_decimal(e.start_s) + "," + ten_digit_decimal(e.end_s) + "," +
                    ms(e.end_s - e.start_s) + "," + ms(e.lag_s) + "\n";
    }
    write_file(folder + "/social_episodes.csv", episodes);
}

std::vector<SocialEpisode> read_social_episodes(const std::string& path) {
    TableReader table(path, "social episodes table");
    const std::size_t kind = table.column("kind"), first = table.column("first"), second = table.column("second"),
                      leader = table.column("leader"), object = table.column("object"), aoi = table.column("aoi"),
                      start = table.column("start_s"), end = table.column("end_s"), lag = table.column("lag_ms");
    std::vector<SocialEpisode> out;
    std::vector<std::string> f;
    while (table.next(f)) {
        out.push_back({f[kind], f[first], f[second], f[leader], f[object], f[aoi], table.number(f[start]), table.number(f[end]),
                       table.number(f[lag]) / 1000.0});
    }
    return out;
}

}  // namespace a4d
