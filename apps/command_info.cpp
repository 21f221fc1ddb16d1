#include <cstdio>
#include <memory>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/device_report.hpp"
#include "commands.hpp"

namespace a4d::app {

void add_info_command(CLI::App& app) {
    auto* command = app.add_subcommand("info", "Show the Vulkan device attention4d runs on and its capabilities");
    auto json = std::make_shared<bool>(false);
    auto device = std::make_shared<std::string>();
    command->add_flag("--json", *json, "Print one JSON object");
    command->add_option("--device", *device, "Device index or name substring (default: A4D_DEVICE, else the best)");
    command->callback([json, device] {
        ContextOptions options;
        options.device_selector = *device;
        auto context = Context::create(options);
        const DeviceReport report = make_device_report(*context);
        std::printf("%s\n", (*json ? to_json(report) : to_text(report)).c_str());
    });
}

}  // namespace a4d::app
