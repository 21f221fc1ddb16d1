// Peak resident memory of a stretch of this process — one `a4d bench process` case, run in-process
// after others — from Linux's high-water mark (VmHWM), reset before the stretch through
// /proc/self/clear_refs (Linux ≥ 4.0), with the heap's free pages handed back first so that
// what earlier cases freed does not count.
#pragma once

#include <optional>
#include <string>

namespace a4d {

// Starts a stretch; false when the mark cannot be reset here (then there is no stretch's peak).
bool reset_peak_memory();

// The stretch's peak resident memory in MB (10^6 bytes); none when the status file has no VmHWM.
// Another process's: its /proc/PID/status.
std::optional<double> peak_memory_mb(const std::string& status_file = "/proc/self/status");

}  // namespace a4d
