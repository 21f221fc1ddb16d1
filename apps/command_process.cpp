#include <cstdio>
#include <memory>

#include "attention4d/pipeline/process_arguments.hpp"
#include "commands.hpp"

namespace a4d::app {

void add_process_command(CLI::App& app) {
    auto arguments = std::make_shared<ProcessArguments>();
    auto* command = app.add_subcommand("process", "The main job: a recording and a map in; gaze hits, trajectory, fixations, AOI metrics and attention out");
    add_process_options(*command, *arguments);
    command->callback([command, arguments] {
        ProcessOptions o = finish_process_options(*command, *arguments);
        o.stop = stop_on_interrupt();  // the pipeline stops reading, writes what it has, and summary.json says so
        ProcessSummary summary;
        try {
            summary = run_process(o);
        } catch (const AccountingError& e) {
            std::fprintf(stderr, "a4d: error: %s\n", e.what());
            throw CLI::RuntimeError(exit_accounting);
        }
        if (summary.interrupted) {
            std::fprintf(stderr, "a4d: interrupted: the outputs hold what was processed (summary.json says where it stopped)\n");
            throw CLI::RuntimeError(exit_interrupted);
        }
    });
}

}  // namespace a4d::app
