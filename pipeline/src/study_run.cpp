#include "attention4d/pipeline/study_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/pipeline/run_record.hpp"
#include "attention4d/pipeline/study_aggregate.hpp"
#include "attention4d/pipeline/study_job_record.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

using Clock = std::chrono::steady_clock;

std::string duration_text(double seconds) {
    const long s = std::lround(std::max(seconds, 0.0));
    char text[48];
    if (s >= 3600) {
        std::snprintf(text, sizeof text, "%ld h %ld min", s / 3600, (s / 60) % 60);
    } else if (s >= 60) {
        std::snprintf(text, sizeof text, "%ld min %ld s", s / 60, s % 60);
    } else {
        std::snprintf(text, sizeof text, "%ld s", s);
    }
    return text;
}

// The state summary.json holds; "" when there is none or it cannot be read.
std::string summary_state(const std::string& folder) {
    try {
        if (!fs::exists(folder + "/summary.json")) return {};
        return read_json_file(folder + "/summary.json", "summary").value("state", "");
    } catch (const Error&) {
        return {};
    }
}

// The whole study's progress in seconds of video, for the ETA: a recording's frames are most of
// its cost, so they count for 90 % of it.
class StudyProgress {
public:
    StudyProgress(double total_s, bool quiet) : total_s_(total_s), quiet_(quiet) {}

    void start_recording(const std::string& label, double duration_s) {
        label_ = label;
        current_s_ = duration_s;
        last_print_ = Clock::now();
    }
    void update(const std::string& stage, std::uint64_t done, std::uint64_t total) {
        if (total == 0) return;
        const double share = std::min(1.0, double(done) / double(total));
        fraction_ = stage == "frames" ? 0.9 * share : stage == "gaze" ? 0.9 + 0.1 * share : fraction_;
        if (quiet_ || Clock::now() - last_print_ < std::chrono::seconds(10)) return;
        last_print_ = Clock::now();
        std::printf("%s: %s %llu/%llu; %s\n", label_.c_str(), stage.c_str(), static_cast<unsigned long long>(done),
                    static_cast<unsigned long long>(total), eta_text().c_str());
        std::fflush(stdout);
    }
    // A recording not done again is no part of this run's work.
    void skip_recording(double duration_s) { total_s_ -= duration_s; }
    void end_recording() {
        done_s_ += current_s_;
        current_s_ = 0;
        fraction_ = 0;
    }
    // "study 52 % done, about 1 min 5 s left"
    std::string eta_text() const {
        const double done = done_s_ + fraction_ * current_s_;
        const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
        if (total_s_ <= 0 || done <= 0 || wall <= 0) return "study 0 % done";
        char text[96];
        std::snprintf(text, sizeof text, "study %.0f %% done, about %s left", 100 * done / total_s_,
                      duration_text((total_s_ - done) * wall / done).c_str());
        return text;
    }

private:
    Clock::time_point start_ = Clock::now(), last_print_ = Clock::now();
    double total_s_, done_s_ = 0, current_s_ = 0, fraction_ = 0;
    bool quiet_;
    std::string label_;
};

StudyJobResult run_recording(const StudyRecording& recording, const StudyRunOptions& options, const std::string& label,
                             StudyProgress& progress) {
    StudyJobResult result{&recording, "", "", false};
    const std::string folder = recording_out_folder(options.out, recording);
    ProcessOptions process = recording_process_options(recording, folder);
    process.quiet = true;
    process.stop = options.stop;
    process.on_progress = [&](const std::string& stage, std::uint64_t done, std::uint64_t total) { progress.update(stage, done, total); };
    const nlohmann::json settings = run_settings(process);
    const nlohmann::json inputs = recording_inputs(recording);

    nlohmann::json record;
    try {
        record = read_job_record(folder);
    } catch (const Error& e) {
        if (!options.quiet) std::printf("%s: %s: done again\n", label.c_str(), e.what());
    }
    const std::string before = summary_state(folder);
    if (!options.force && record.is_object() && record["state"] == "finished" && before == "finished" && record["settings"] == settings &&
        record["inputs"] == inputs) {
        if (!options.quiet) std::printf("%s: finished before with the same inputs and settings: not redone\n", label.c_str());
        result.state = "unchanged";
        progress.skip_recording(recording.duration_s > 0 ? recording.duration_s : 1.0);
        return result;
    }
    // A run that stopped part-way continues from its tracking.csv when its frame settings hold.
    if (!options.force && fs::exists(folder + "/tracking.csv") && (before == "running" || before == "interrupted" || before == "failed")) {
        try {
            check_resumable(folder, settings);
            process.resume = true;
        } catch (const Error& e) {
            if (!options.quiet) std::printf("%s: not resumed (%s): done again\n", label.c_str(), e.what());
        }
    }
    result.resumed = process.resume;
    fs::remove(folder + "/study_job.json");  // a kill from here on leaves no record saying finished
    if (!options.quiet) {
        std::printf("%s: processing %.1f s of video%s; %s\n", label.c_str(), recording.duration_s,
                    process.resume ? " (resuming the run that stopped part-way)" : "", progress.eta_text().c_str());
        std::fflush(stdout);
    }
    progress.start_recording(label, recording.duration_s > 0 ? recording.duration_s : 1.0);
    const auto start = Clock::now();
    try {
        const ProcessSummary summary = run_process(process);
        result.state = summary.interrupted ? "interrupted" : "finished";
    } catch (const std::exception& e) {
        result.state = "failed";
        result.error = e.what();
    }
    progress.end_recording();
    write_job_record(folder, job_record(recording, result.state, result.error, settings, inputs));
    if (!options.quiet) {
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        if (result.state == "failed") {
            std::printf("%s: failed after %.1f s: %s\n", label.c_str(), wall, result.error.c_str());
        } else {
            std::printf("%s: %s in %.1f s; %s\n", label.c_str(), result.state.c_str(), wall, progress.eta_text().c_str());
        }
        std::fflush(stdout);
    }
    return result;
}

}  // namespace

StudyRunResult run_study(const Study& study, const StudyRunOptions& options) {
    if (options.out.empty()) throw Error("a4d study: --out is required");
    const std::vector<const StudyRecording*> selected = select_recordings(study, options.only);
    fs::create_directories(options.out);
    double total_s = 0;
    for (const StudyRecording* recording : selected) total_s += recording->duration_s > 0 ? recording->duration_s : 1.0;
    if (!options.quiet) {
        std::printf("study %s: %zu recording%s, %.1f s of video → %s\n", study.name.c_str(), selected.size(), selected.size() == 1 ? "" : "s",
                    total_s, options.out.c_str());
    }
    if (!options.quiet) {
        for (const StudyRecording* recording : selected)
            if (!recording->problem.empty()) std::printf("  %s will fail: %s\n", recording->key().c_str(), recording->problem.c_str());
    }
    StudyProgress progress(total_s, options.quiet);
    StudyRunResult result;
    for (std::size_t i = 0; i < selected.size(); ++i) {
        const std::string label = "[" + std::to_string(i + 1) + "/" + std::to_string(selected.size()) + "] " + selected[i]->key();
        if (result.interrupted) {
            result.jobs.push_back({selected[i], "not_run", "", false});
            continue;
        }
        result.jobs.push_back(run_recording(*selected[i], options, label, progress));
        if (result.jobs.back().state == "failed") ++result.failed;
        if (result.jobs.back().state == "interrupted" || (options.stop && options.stop->load())) result.interrupted = true;
    }
    if (options.only.empty() && !result.interrupted) {
        for (const JointRecording& joint : study.joint_recordings) {
            result.joint.push_back(run_joint_recording(study, joint, options.out, options.force, options.quiet, options.stop));
            if (result.joint.back().state == "failed") ++result.failed;
            if (result.joint.back().state == "interrupted") {
                result.interrupted = true;
                break;
            }
        }
    }
    if (options.aggregate && options.only.empty() && !result.interrupted) {
        aggregate_study(study, options.out, options.quiet);
        result.aggregated = true;
    }
    if (!options.quiet) {
        std::size_t finished = 0, unchanged = 0;
        for (const StudyJobResult& job : result.jobs) finished += job.state == "finished", unchanged += job.state == "unchanged";
        std::printf("study %s: %zu processed, %zu unchanged, %zu failed%s\n", study.name.c_str(), finished, unchanged, result.failed,
                    result.interrupted ? ", interrupted" : "");
        for (const StudyJobResult& job : result.jobs)
            if (job.state == "failed") std::printf("  %s failed: %s\n", job.recording->key().c_str(), job.error.c_str());
        for (const JointRunResult& joint : result.joint)
            if (joint.state == "failed") std::printf("  joint recording %s failed: %s\n", joint.id.c_str(), joint.error.c_str());
    }
    return result;
}

}  // namespace a4d
