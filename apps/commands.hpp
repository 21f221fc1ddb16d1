// The subcommands of a4d. Each registers its options on the CLI11 app and runs when chosen.
#pragma once

#include <atomic>

#include <CLI/CLI.hpp>

namespace a4d::app {

// Ctrl-C (SIGINT) and SIGTERM set the flag this returns from now on: a long command (process,
// study run) stops at its next check, writes what it has, and says where it stopped.
const std::atomic<bool>* stop_on_interrupt();

void add_info_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_tags_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_process_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_report_command(CLI::App& app);

}  // namespace a4d::app
