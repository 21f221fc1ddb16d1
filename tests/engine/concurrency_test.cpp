// The small concurrency pieces the pipeline stands on: parallel_for (every index once, the first
// failure rethrown), the bounded queue between pipeline threads (order, capacity, close from
// either side) and the worker team the NID kernel runs its passes on (every member every job,
// failures rethrown, the team usable after one).
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "attention4d/core/bounded_queue.hpp"
#include "attention4d/core/parallel_for.hpp"
#include "attention4d/core/worker_team.hpp"

namespace a4d {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceAndRethrowsTheFirstFailure) {
    for (std::size_t count : {0, 1, 3, 1000}) {
        std::vector<std::atomic<int>> runs(count);
        parallel_for(count, [&](std::size_t i) { ++runs[i]; });
        for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << i << " of " << count;
    }
    EXPECT_THROW(parallel_for(100, [](std::size_t i) {
                     if (i == 37) throw std::runtime_error("piece 37");
                 }),
                 std::runtime_error);
}

TEST(BoundedQueue, KeepsOrderHoldsAtMostItsCapacityAndClosesFromEitherSide) {
    BoundedQueue<int> queue(3);
    std::atomic<int> pushed{0};
    std::jthread producer([&] {
        for (int i = 0; i < 100; ++i) {
            ASSERT_TRUE(queue.push(i));
            ++pushed;
        }
        queue.close();
    });
    // The producer runs ahead only as far as the capacity.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_LE(pushed.load(), 3);
    for (int expected = 0; expected < 100; ++expected) {
        const std::optional<int> item = queue.pop();
        ASSERT_TRUE(item.has_value());
        EXPECT_EQ(*item, expected);
    }
    EXPECT_FALSE(queue.pop().has_value());  // closed and empty
    producer.join();

    // Closed by the consumer: a producer blocked on a full queue returns, refused.
    BoundedQueue<int> full(1);
    ASSERT_TRUE(full.push(1));
    std::atomic<bool> refused{false};
    std::jthread blocked([&] { refused = !full.push(2); });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    full.close();
    blocked.join();
    EXPECT_TRUE(refused.load());
    EXPECT_EQ(full.pop(), 1);  // what was in it is still given
    EXPECT_FALSE(full.pop().has_value());
}

TEST(WorkerTeam, EveryMemberRunsEveryJobAndFailuresComeBack) {
    for (std::size_t size : {1, 2, 5}) {
        WorkerTeam team(size);
        EXPECT_EQ(team.size(), size);
        std::vector<long> sums(size, 0);
        for (int job = 1; job <= 200; ++job)
            team.run([&](std::size_t member) { sums[member] += job; });  // each member writes its own slot
        for (std::size_t member = 0; member < size; ++member) EXPECT_EQ(sums[member], 200 * 201 / 2) << "member " << member;
        // A failing member (a helper or the caller) fails the job; the team goes on working.
        for (std::size_t failing = 0; failing < size; ++failing) {
            EXPECT_THROW(team.run([&](std::size_t member) {
                             if (member == failing) throw std::runtime_error("member failed");
                         }),
                         std::runtime_error);
        }
        std::atomic<int> ran{0};
        team.run([&](std::size_t) { ++ran; });
        EXPECT_EQ(ran.load(), int(size));
    }
}

}  // namespace
}  // namespace a4d
