// Collects what the Khronos validation layer says. A test hands one to the context and reads it
// after the context (and its device) are gone, because the layer reports leaked objects only
// while the device is being destroyed.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace a4d {

class ValidationLog {
public:
    enum class Severity { warning, error };

    void record(Severity severity, const std::string& message);

    std::uint32_t error_count() const { return errors_.load(); }
    std::uint32_t warning_count() const { return warnings_.load(); }
    // The first messages (up to a cap, so a flood cannot exhaust memory), errors and warnings.
    std::vector<std::string> messages() const;
    // When true (the default), errors are also printed to stderr as they arrive.
    void set_echo(bool echo) { echo_ = echo; }

private:
    static constexpr std::size_t kMaxKeptMessages = 64;
    std::atomic<std::uint32_t> errors_{0};
    std::atomic<std::uint32_t> warnings_{0};
    std::atomic<bool> echo_{true};
    mutable std::mutex mutex_;
    std::vector<std::string> messages_;
};

}  // namespace a4d
