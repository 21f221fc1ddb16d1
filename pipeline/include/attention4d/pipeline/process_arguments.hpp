// The options of `a4d process` under their command-line names, defined once: the command line
// registers them on its subcommand, and other front ends (the Python module's process(**options))
// parse the same names into the same ProcessOptions. docs/cli.md lists them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "attention4d/pipeline/process.hpp"

namespace CLI {
class App;
}

namespace a4d {

// What the options hold while they are parsed: ProcessOptions, and the ones given as text.
struct ProcessArguments {
    ProcessOptions options;
    std::string initial_pose;          // "tx ty tz qx qy qz qw"
    std::string gravity = "0 -9.81 0";  // "x y z"
    std::string config;                // a JSON file of more options
};

// Registers every option of `a4d process` on `command`, bound to `arguments`.
void add_process_options(CLI::App& command, ProcessArguments& arguments);

// After parsing: the --config file's options (the command line wins), the required ones checked,
// the pose and gravity read. Throws a4d::Error naming the option or file.
ProcessOptions finish_process_options(CLI::App& command, ProcessArguments& arguments);

// `--name value` arguments (no program name) parsed as `a4d process` parses them. Throws
// a4d::Error naming the option that is unknown or malformed.
ProcessOptions parse_process_arguments(const std::vector<std::string>& arguments);

// Options as a JSON object of their long names without the dashes ({"recording": "…",
// "tracking-width": 320, "no-imu": true}), as a --config file holds them, parsed as `a4d process`
// parses them. Throws a4d::Error starting with `where` (a file, and where in it).
ProcessOptions parse_process_options(const nlohmann::json& options, const std::string& where);

}  // namespace a4d
