// The end-to-end tests drive the a4d executable as a user does, with the Khronos validation
// layer on (A4D_VALIDATION=1: each run prints its message counts).
#pragma once

#include <string>

namespace a4d::test {

// Runs `a4d ARGUMENTS` through the shell, with `environment` ("NAME=value …") added to its
// environment; returns its exit status, stdout and stderr in `output`.
int run_a4d(const std::string& arguments, std::string& output, const std::string& environment = "");

// Starts `a4d ARGUMENTS` (validation on, its output into `log`) and kills it outright (SIGKILL)
// once `file` has `lines` lines or more — no handler runs — or lets it end if it ends first.
// Returns std::system()'s status: exit code 128 + SIGKILL when it was killed.
int run_a4d_killed_when(const std::string& arguments, const std::string& file, int lines, const std::string& log);

}  // namespace a4d::test
