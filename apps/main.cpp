// a4d: the attention4d command line.
#include <cstdio>
#include <exception>

#include "attention4d/core/error.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
    CLI::App app{"attention4d: map the gaze of eye-tracking glasses onto a changing 3D world", "a4d"};
    app.require_subcommand(1);
    a4d::app::add_info_command(app);
    a4d::app::add_render_command(app);
    a4d::app::add_bench_command(app);
    a4d::app::add_demo_command(app);
    a4d::app::add_tags_command(app);
    a4d::app::add_inspect_command(app);
    a4d::app::add_process_command(app);
    a4d::app::add_synth_command(app);
    a4d::app::add_eval_command(app);
    a4d::app::add_study_command(app);
    a4d::app::add_report_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "a4d: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
