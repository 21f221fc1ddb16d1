// The end-to-end tests drive the a4d executable as a user does, with the Khronos validation
// layer on (A4D_VALIDATION=1: each run prints its message counts).
#pragma once

#include <string>

namespace a4d::test {

// Runs `a4d ARGUMENTS` through the shell, with `environment` ("NAME=value …") added to its
// environment; returns its exit status, stdout and stderr in `output`.
int run_a4d(const std::string& arguments, std::string& output, const std::string& environment = "");

}  // namespace a4d::test
