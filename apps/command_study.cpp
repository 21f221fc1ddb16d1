#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/study_aggregate.hpp"
#include "attention4d/pipeline/study_run.hpp"
#include "commands.hpp"

namespace a4d::app {

// `a4d study run|aggregate|jobs STUDY.json`: a study's recordings through a4d process, and the
// group outputs (docs/study.md).
void add_study_command(CLI::App& app) {
    struct Options {
        std::string study, out, only;
        bool force = false, aggregate = true, allow_failed = false, quiet = false, json = false;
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

    auto* jobs = command->add_subcommand("jobs", "Check the study file and list its recordings as jobs (PARTICIPANT/RECORDING), for Snakemake and sbatch");
    jobs->add_option("study", o->study, "the study file")->required();
    jobs->add_flag("--json", o->json, "a JSON array of {id, participant, recording, folder, threads, memory_mb, duration_s}");
    jobs->callback([o] {
        const Study study = read_study_file(o->study);
        nlohmann::json list = nlohmann::json::array();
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
