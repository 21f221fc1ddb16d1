#include "attention4d/gaze/aoi_metrics.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {

using Key = std::pair<std::uint32_t, std::string>;

bool on(const Target& target, const Key& key) {
    return target.hit && target.object_id == key.first && (key.second == "*" || target.aoi == key.second);
}

}  // namespace

std::vector<Target> fixation_targets(const IvtResult& fixations, std::span<const Target> sample_targets) {
    if (sample_targets.size() != fixations.fixation_of_sample.size()) {
        throw Error("fixation targets: " + std::to_string(sample_targets.size()) + " sample targets for " +
                    std::to_string(fixations.fixation_of_sample.size()) + " samples");
    }
    std::vector<Target> out;
    for (const Fixation& f : fixations.fixations) {
        std::map<Key, std::pair<std::size_t, std::size_t>> votes;  // → (count, first sample)
        std::size_t misses = 0;
        for (std::size_t k = f.first; k <= f.last; ++k) {
            const Target& t = sample_targets[k];
            if (!t.hit) {
                ++misses;
                continue;
            }
            auto [it, inserted] = votes.try_emplace(Key{t.object_id, t.aoi}, 0, k);
            ++it->second.first;
        }
        Target best;
        std::size_t best_count = 0, best_first = 0;
        for (const auto& [key, vote] : votes) {
            if (vote.first > best_count || (vote.first == best_count && vote.second < best_first)) {
                best = {true, key.first, key.second};
                best_count = vote.first;
                best_first = vote.second;
            }
        }
        out.push_back(best_count > misses ? best : Target{});
    }
    return out;
}

std::vector<AoiMetrics> aoi_metrics(const IvtResult& fixations, std::span<const Target> targets, std::span<const Target> samples,
                                    std::span<const double> durations, double start, double duration) {
    if (targets.size() != fixations.fixations.size() || samples.size() != durations.size()) {
        throw Error("AOI metrics: one target per fixation and one duration per sample are needed");
    }
    if (!(duration > 0)) throw Error("AOI metrics: the interval's duration must be positive");
    // Every object (as a whole) and every (object, label) that a sample or a fixation hit.
    std::map<Key, AoiMetrics> rows;
    auto touch = [&](const Target& t) {
        if (!t.hit) return;
        for (const Key& key : {Key{t.object_id, "*"}, Key{t.object_id, t.aoi}}) {
            if (key.second.empty()) continue;
            auto [it, inserted] = rows.try_emplace(key);
            if (inserted) {
                it->second.object_id = key.first;
                it->second.aoi = key.second;
            }
        }
    };
    for (const Target& t : samples) touch(t);
    for (const Target& t : targets) touch(t);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto& [key, m] : rows) {
        m.time_to_first_fixation_s = m.first_fixation_duration_s = m.average_fixation_duration_s = nan;
        bool in_visit = false;
        double visit_start = 0, visit_end = 0;
        for (std::size_t i = 0; i < fixations.fixations.size(); ++i) {
            const Fixation& f = fixations.fixations[i];
            if (!on(targets[i], key)) {
                // A fixation elsewhere ends the visit (fixations on nothing count as elsewhere).
                if (in_visit) m.total_visit_duration_s += visit_end - visit_start;
                in_visit = false;
                continue;
            }
            if (m.fixation_count == 0) {
                m.time_to_first_fixation_s = f.start - start;
                m.first_fixation_duration_s = f.duration;
            }
            ++m.fixation_count;
            m.total_fixation_duration_s += f.duration;
            if (!in_visit) {
                ++m.visits;
                visit_start = f.start;
                in_visit = true;
            }
            visit_end = f.start + f.duration;
        }
        if (in_visit) m.total_visit_duration_s += visit_end - visit_start;
        m.revisits = m.visits > 0 ? m.visits - 1 : 0;
        if (m.fixation_count > 0) m.average_fixation_duration_s = m.total_fixation_duration_s / double(m.fixation_count);
        double seen = 0;
        for (std::size_t k = 0; k < samples.size(); ++k)
            if (on(samples[k], key)) seen += durations[k];
        m.percent_time_seen = 100.0 * seen / duration;
    }
    std::vector<AoiMetrics> out;
    for (auto& [key, m] : rows) out.push_back(std::move(m));
    return out;
}

}  // namespace a4d
