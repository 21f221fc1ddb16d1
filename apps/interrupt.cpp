#include <atomic>
#include <csignal>

#include "commands.hpp"

namespace a4d::app {

namespace {

std::atomic<bool> interrupted{false};

void on_interrupt(int) { interrupted.store(true); }

}  // namespace

const std::atomic<bool>* stop_on_interrupt() {
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    return &interrupted;
}

}  // namespace a4d::app
