// A fixed team of threads that run one job together, again and again: the native NID kernel's
// two passes, some fifty times a frame. run(job) calls job(k) on member k = 0 … size − 1, the
// calling thread being member 0, and returns once every member is done, rethrowing the first
// failure. Waking a waiting thread costs microseconds; starting one for every job cost ~5 % of
// an evaluation at 320 × 180.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace a4d {

class WorkerTeam {
public:
    explicit WorkerTeam(std::size_t size);
    ~WorkerTeam();
    WorkerTeam(const WorkerTeam&) = delete;
    WorkerTeam& operator=(const WorkerTeam&) = delete;

    std::size_t size() const { return members_.size() + 1; }
    void run(const std::function<void(std::size_t member)>& job);

private:
    void serve(std::size_t member);

    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(std::size_t)>* job_ = nullptr;
    std::uint64_t generation_ = 0;  // one a job: a member runs each job once
    std::size_t running_ = 0;       // members still on the current job
    bool stopping_ = false;
    std::exception_ptr failure_;
    std::vector<std::jthread> members_;  // the helpers; the caller of run() is member 0
};

}  // namespace a4d
