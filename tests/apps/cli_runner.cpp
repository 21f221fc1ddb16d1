#include "cli_runner.hpp"

#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>

namespace a4d::test {

int run_a4d(const std::string& arguments, std::string& output, const std::string& environment) {
    const std::string command = "A4D_VALIDATION=1 " + environment + " '" A4D_CLI "' " + arguments + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return -1;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    return WEXITSTATUS(pclose(pipe));
}

int run_a4d_killed_when(const std::string& arguments, const std::string& file, int lines, const std::string& log) {
    const std::string command = "A4D_VALIDATION=1 '" A4D_CLI "' " + arguments + " > '" + log + "' 2>&1 & child=$!; " +
                                "while [ \"$(cat '" + file + "' 2>/dev/null | wc -l)\" -lt " + std::to_string(lines) +
                                " ] && kill -0 $child 2>/dev/null; do sleep 0.02; done; kill -KILL $child; wait $child";
    return std::system(command.c_str());
}

}  // namespace a4d::test
