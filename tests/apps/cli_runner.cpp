#include "cli_runner.hpp"

#include <cstdio>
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

}  // namespace a4d::test
