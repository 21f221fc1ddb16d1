#include "attention4d/engine/validation_log.hpp"

#include <cstdio>

namespace a4d {

void ValidationLog::record(Severity severity, const std::string& message) {
    (severity == Severity::error ? errors_ : warnings_).fetch_add(1);
    if (severity == Severity::error && echo_.load()) {
        std::fprintf(stderr, "[vulkan validation] %s\n", message.c_str());
    }
    std::lock_guard lock(mutex_);
    if (messages_.size() < kMaxKeptMessages) {
        messages_.push_back((severity == Severity::error ? "error: " : "warning: ") + message);
    }
}

std::vector<std::string> ValidationLog::messages() const {
    std::lock_guard lock(mutex_);
    return messages_;
}

}  // namespace a4d
