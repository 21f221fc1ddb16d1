#include "attention4d/core/worker_team.hpp"

namespace a4d {

WorkerTeam::WorkerTeam(std::size_t size) {
    for (std::size_t member = 1; member < size; ++member) members_.emplace_back([this, member] { serve(member); });
}

WorkerTeam::~WorkerTeam() {
    {
        const std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    members_.clear();  // joins
}

void WorkerTeam::serve(std::size_t member) {
    std::uint64_t done = 0;
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stopping_ || generation_ != done; });
        if (stopping_) return;
        done = generation_;
        const std::function<void(std::size_t)>& job = *job_;
        lock.unlock();
        std::exception_ptr failure;
        try {
            job(member);
        } catch (...) {
            failure = std::current_exception();
        }
        lock.lock();
        if (failure && !failure_) failure_ = failure;
        if (--running_ == 0) done_.notify_one();
    }
}

void WorkerTeam::run(const std::function<void(std::size_t)>& job) {
    {
        const std::lock_guard lock(mutex_);
        job_ = &job;
        failure_ = nullptr;
        running_ = members_.size();
        ++generation_;
    }
    wake_.notify_all();
    std::exception_ptr failure;
    try {
        job(0);
    } catch (...) {
        failure = std::current_exception();
    }
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return running_ == 0; });  // the job must outlive every member's call
    job_ = nullptr;
    if (!failure) failure = failure_;
    if (failure) std::rethrow_exception(failure);
}

}  // namespace a4d
