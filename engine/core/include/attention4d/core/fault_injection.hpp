// Test hooks that make the outside world fail on purpose, so that the failure paths are run as
// often as the happy one. Armed by the environment variable A4D_FAULT_INJECTION, a comma-separated
// list of:
//   allocation=N             the N-th device memory allocation returns VK_ERROR_OUT_OF_DEVICE_MEMORY
//   submit=N                 the N-th queue submission returns VK_ERROR_DEVICE_LOST
//   frame=N                  the N-th scene video frame (1-based) cannot be decoded
//   disk_full=FILE:BYTES     the output file named FILE (its name, no folder) takes only BYTES
//                            bytes: writes past them fail with ENOSPC, as on a full disk
//   report                   at exit, print how often each site was called (to stderr:
//                            "[fault injection] allocation=A submit=S frame=F"), so that a test
//                            can aim a fault at the middle of a run
// Unset (every normal run), each site costs a lock and an increment (sites are per allocation,
// per submission, per frame, per output file). A malformed value is
// an error at the first site that asks, naming the variable.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace a4d::fault_injection {

enum class Site { device_allocation, queue_submit, video_frame };

// Counts one call at `site`; true when it is the call A4D_FAULT_INJECTION names for it.
bool fail_now(Site site);

// The bytes the output file `file_name` may hold on this "disk", when disk_full names it.
std::optional<std::uint64_t> disk_space(const std::string& file_name);

// For tests in-process: replaces the plan with `plan` (A4D_FAULT_INJECTION's syntax; "" disarms)
// and starts every count again. Throws a4d::Error when it is malformed.
void arm(const std::string& plan);

// The text appended to an injected failure's message, so that nobody takes it for a real one.
inline constexpr const char* kInjectedNote = " (injected by A4D_FAULT_INJECTION)";

}  // namespace a4d::fault_injection
