#include "attention4d/pipeline/joint_clocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "attention4d/core/error.hpp"
#include "attention4d/core/table_reader.hpp"

namespace a4d {

WearerTrajectory read_wearer_trajectory(const std::string& tracking_csv) {
    TableReader table(tracking_csv, "tracking table");
    const std::size_t time = table.column("time_s"), status = table.column("status"), tx = table.column("tx");
    if (table.column("qw") != tx + 6) throw Error(tracking_csv + ": tx … qw are not side by side");
    WearerTrajectory out;
    std::vector<double> times;
    std::vector<std::string> fields;
    while (table.next(fields)) {
        const double t = table.number(fields[time]);
        times.push_back(t);
        if (fields[status] != "tracked") continue;
        double v[7];
        for (int k = 0; k < 7; ++k) v[k] = table.number(fields[tx + static_cast<std::size_t>(k)]);
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
        pose.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
        out.tracked.push_back({t, pose});
    }
    if (times.size() < 2) throw Error(tracking_csv + ": fewer than two frames");
    std::vector<double> steps;
    for (std::size_t i = 1; i < times.size(); ++i) steps.push_back(times[i] - times[i - 1]);
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    out.frame_period_s = steps[steps.size() / 2];
    out.first_frame_s = times.front();
    out.last_frame_s = times.back();
    return out;
}

namespace {

// The event's rows in a run's events.csv: their times (video clock), in the file's order.
std::vector<double> event_times(const std::string& folder, const std::string& event) {
    const std::string path = folder + "/events.csv";
    if (!std::filesystem::exists(path)) return {};
    TableReader table(path, "events table");
    const std::size_t time = table.column("time_s"), name = table.column("name");
    std::vector<double> times;
    std::vector<std::string> fields;
    while (table.next(fields))
        if (fields[name] == event) times.push_back(table.number(fields[time]));
    return times;
}

}  // namespace

std::vector<WearerClock> joint_clocks(const JointRecording& joint, const std::vector<std::string>& folders,
                                      const std::vector<WearerTrajectory>& trajectories) {
    std::vector<WearerClock> clocks(joint.wearers.size());
    std::vector<double> events(joint.wearers.size(), 0);
    for (std::size_t w = 0; w < joint.wearers.size(); ++w) {
        if (joint.sync_event.empty()) continue;
        const std::vector<double> times = event_times(folders[w], joint.sync_event);
        if (times.empty()) {
            throw Error(joint.id + ": wearer \"" + joint.wearers[w].name + "\": " + folders[w] + "/events.csv has no event named \"" +
                        joint.sync_event + "\" (the joint recording's sync_event)");
        }
        clocks[w].event_time_s = events[w] = times.front();
        clocks[w].event_count = times.size();
    }
    const double first_offset = joint.wearers[0].offset_s.value_or(0.0);
    clocks[0].offset_s = first_offset;
    clocks[0].source = "first";
    for (std::size_t w = 1; w < joint.wearers.size(); ++w) {
        const JointWearer& wearer = joint.wearers[w];
        if (joint.sync_event.empty()) {
            clocks[w].offset_s = *wearer.offset_s;
            clocks[w].source = "offset_s";
            continue;
        }
        // The event is one instant: on the joint clock the same for every wearer.
        const double from_event = events[0] + first_offset - events[w];
        clocks[w].offset_s = from_event;
        clocks[w].source = "event";
        if (!wearer.offset_s) continue;
        const double frame = std::max(trajectories[0].frame_period_s, trajectories[w].frame_period_s);
        if (std::abs(*wearer.offset_s - from_event) > frame) {
            char message[400];
            std::snprintf(message, sizeof message,
                          ": wearer \"%s\": offset_s %.4f s and the event \"%s\" (which gives %.4f s) disagree by %.4f s, more than a frame (%.4f s)",
                          wearer.name.c_str(), *wearer.offset_s, joint.sync_event.c_str(), from_event, std::abs(*wearer.offset_s - from_event), frame);
            throw Error(joint.id + message);
        }
        clocks[w].source = "event and offset_s";
    }
    return clocks;
}

}  // namespace a4d
