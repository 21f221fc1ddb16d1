#include <algorithm>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/pipeline/study_aggregate.hpp"
#include "attention4d/pipeline/study_run.hpp"
#include "commands.hpp"

namespace a4d::app {

// `a4d study run|joint|aggregate|jobs STUDY.json`: a study's recordings through a4d process, its
// joint recordings' second pass, and the group outputs (docs/study.md).
void add_study_command(CLI::App& app) {
    struct Options {
        std::string study, out, only;
        bool force = false, aggregate = true, allow_failed = false, quiet = false, json = false, joint = false;
    };
    auto o = std::make_shared<Options>();
    auto* command = app.add_subcommand("study", "Many participants: every recording of a study file processed, and the group outputs");
    command->require_subcommand(1);

    auto* run = command->add_subcommand("run", "Process every recording (or --only one) into OUT/recordings/P/R, then aggregate");
    run->add_option("study", o->study, "the study file (docs/study.md)")->required();
    run->add_option("--out", o->out, "the study's output folder")->required();
    run->add_option("--only", o->only, "process only PARTICIPANT or PARTICIPANT/RECORDING (a cluster job's share); no aggregate");
    run->add_flag("--force", o->force, "process recordings again even when they finished with the same inputs and settings");
    run->add_flag("!--no-aggregate", o->aggregate, "skip the group outputs");
    run->add_flag("--allow-failed", o->allow_failed,
                  "exit 0 when a recording fails (its study_job.json says why): for workflow engines whose aggregate job should still run");
    run->add_flag("--quiet", o->quiet, "print nothing but errors");
    run->callback([o] {
        const Study study = read_study_file(o->study, true, o->only);  // a cluster job checks its own folder, not all
        StudyRunOptions options;
        options.out = o->out;
        options.only = o->only;
        options.force = o->force;
        options.aggregate = o->aggregate;
        options.quiet = o->quiet;
        options.stop = stop_on_interrupt();  // the recording being processed ends as interrupted (resumable), no other starts
        const StudyRunResult result = run_study(study, options);
        if (result.interrupted) {
            std::fprintf(stderr, "a4d: interrupted: a4d study run again continues (finished recordings are kept, the stopped one resumes)\n");
            throw CLI::RuntimeError(exit_interrupted);
        }
        if (result.failed > 0 && !o->allow_failed) throw CLI::RuntimeError(exit_recordings_failed);
    });

    auto* aggregate = command->add_subcommand("aggregate", "The group outputs from the recordings' outputs in OUT (the last step of run)");
    aggregate->add_option("study", o->study, "the study file")->required();
    aggregate->add_option("--out", o->out, "the study's output folder")->required();
    aggregate->add_flag("--allow-failed", o->allow_failed, "exit 0 when some recordings are not finished (they are left out and named)");
    aggregate->add_flag("--quiet", o->quiet, "print nothing but errors");
    aggregate->callback([o] {
        const StudyAggregate result = aggregate_study(read_study_file(o->study, false), o->out, o->quiet);
        if (!result.not_aggregated.empty() && !o->allow_failed) throw CLI::RuntimeError(exit_recordings_failed);
    });

    auto* joint = command->add_subcommand(
        "joint", "The joint recordings' second pass (each wearer's gaze with the others in the world, the social metrics) from OUT/recordings (a step of run)");
    joint->add_option("study", o->study, "the study file")->required();
    joint->add_option("--out", o->out, "the study's output folder")->required();
    joint->add_option("--only", o->only, "only this joint recording (its id)");
    joint->add_flag("--force", o->force, "do them again even when their wearers' runs are the same as last time");
    joint->add_flag("--allow-failed", o->allow_failed, "exit 0 when one fails (its joint_summary.json says why)");
    joint->add_flag("--quiet", o->quiet, "print nothing but errors");
    joint->callback([o] {
        const Study study = read_study_file(o->study, false);
        std::size_t failed = 0, done = 0;
        for (const JointRecording& j : study.joint_recordings) {
            if (!o->only.empty() && j.id != o->only) continue;
            ++done;
            const JointRunResult result = run_joint_recording(study, j, o->out, o->force, o->quiet, stop_on_interrupt());
            if (result.state == "interrupted") throw CLI::RuntimeError(exit_interrupted);
            failed += result.state == "failed";
        }
        if (done == 0) throw Error(o->study + ": no joint recording" + (o->only.empty() ? "" : " \"" + o->only + "\""));
        if (failed > 0 && !o->allow_failed) throw CLI::RuntimeError(exit_recordings_failed);
    });

    auto* jobs = command->add_subcommand("jobs", "Check the study file and list its recordings as jobs (PARTICIPANT/RECORDING), for Snakemake and sbatch");
    jobs->add_option("study", o->study, "the study file")->required();
    jobs->add_flag("--json", o->json, "a JSON array of {id, participant, recording, folder, threads, memory_mb, duration_s}");
    jobs->add_flag("--joint", o->joint, "the joint recordings instead: their ids ({id, wearers, threads, memory_mb} with --json)");
    jobs->callback([o] {
        const Study study = read_study_file(o->study);
        nlohmann::json list = nlohmann::json::array();
        if (o->joint) {
            for (const JointRecording& j : study.joint_recordings) {
                // A joint job replays each wearer's video in turn: as much as its largest wearer's job.
                nlohmann::json wearers = nlohmann::json::array();
                int threads = 1, memory = 0;
                for (const JointWearer& w : j.wearers) {
                    const StudyRecording& r = study.recordings[w.recording];
                    wearers.push_back(r.key());
                    threads = std::max(threads, r.resources.threads);
                    memory = std::max(memory, r.resources.memory_mb);
                }
                if (o->json) list.push_back({{"id", j.id}, {"wearers", wearers}, {"threads", threads}, {"memory_mb", memory}});
                else std::printf("%s\n", j.id.c_str());
            }
            if (o->json) std::printf("%s\n", list.dump(2).c_str());
            return;
        }
        for (const StudyRecording& r : study.recordings) {
            if (!o->json) {
                std::printf("%s\n", r.key().c_str());
                continue;
            }
            list.push_back({{"id", r.key()}, {"participant", r.participant}, {"recording", r.name}, {"folder", r.folder},
                            {"threads", r.resources.threads}, {"memory_mb", r.resources.memory_mb}, {"duration_s", r.duration_s}});
        }
        if (o->json) std::printf("%s\n", list.dump(2).c_str());
    });
}

}  // namespace a4d::app
