// a4d report: report.html again from an output folder of a4d process or a4d study.
#include <cstdio>

#include "attention4d/pipeline/report.hpp"
#include "commands.hpp"

namespace a4d::app {

void add_report_command(CLI::App& app) {
    auto* command = app.add_subcommand("report", "write report.html from an output folder of a4d process or a4d study (docs/report.md)");
    auto out = std::make_shared<std::string>();
    command->add_option("out", *out, "the folder (summary.json: a run's; study_summary.json: a study's)")->required()->check(CLI::ExistingDirectory);
    command->callback([out] { std::printf("%s\n", write_report(*out).c_str()); });
}

}  // namespace a4d::app
