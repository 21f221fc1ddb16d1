// Independent pieces of work (pictures to encode, rows to fill) spread over the cores: the
// calling thread and up to usable_cores() − 1 helpers take the next index until none is
// left. The first exception thrown by any piece is rethrown once every thread has stopped.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "attention4d/core/usable_cores.hpp"

namespace a4d {

template <typename Work>
void parallel_for(std::size_t count, Work&& work) {
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto run = [&] {
        for (std::size_t i; (i = next++) < count;) {
            try {
                work(i);
            } catch (...) {
                const std::lock_guard lock(failure_mutex);
                if (!failure) failure = std::current_exception();
                next = count;  // the rest is not worth doing
            }
        }
    };
    {
        const std::size_t cores = usable_cores();
        const std::size_t helpers = count == 0 ? 0 : std::min(count, cores) - 1;  // this thread is one
        std::vector<std::jthread> threads;
        for (std::size_t t = 0; t < helpers; ++t) threads.emplace_back(run);
        run();
    }
    if (failure) std::rethrow_exception(failure);
}

}  // namespace a4d
