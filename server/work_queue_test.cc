#include "server/work_queue.h"

#include <atomic>
#include <functional>
#include <thread>
#include <vector>

#include "absl/synchronization/notification.h"
#include "gtest/gtest.h"

namespace qstrr::server {
namespace {

TEST(WorkQueueTest, RunsEveryTaskInTheOrderScheduledOnOneThread) {
  std::vector<int> order;
  {
    WorkQueue work(1);
    for (int i = 0; i < 100; ++i) work.Schedule([&order, i] { order.push_back(i); });
  }  // destruction runs what is queued
  ASSERT_EQ(order.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
}

TEST(WorkQueueTest, TasksScheduledByTasksRunBeforeDestructionReturns) {
  std::atomic<int> ran = 0;
  std::function<void(int)> step;  // outlives the queue
  absl::Notification started;
  {
    WorkQueue work(2);
    // A chain: each task schedules the next, also while the queue is being destroyed.
    step = [&](int left) {
      ++ran;
      if (left == 0) return;
      work.Schedule([&step, left] { step(left - 1); });
    };
    work.Schedule([&] {
      started.Notify();
      step(1000);
    });
    started.WaitForNotification();
  }
  EXPECT_EQ(ran, 1001);
}

TEST(WorkQueueTest, ThreadsShareTheTasks) {
  WorkQueue work(2);
  // Two tasks that each wait for the other: they can only both finish on two threads.
  absl::Notification a, b, done_a, done_b;
  work.Schedule([&] {
    a.Notify();
    b.WaitForNotification();
    done_a.Notify();
  });
  work.Schedule([&] {
    b.Notify();
    a.WaitForNotification();
    done_b.Notify();
  });
  EXPECT_TRUE(done_a.WaitForNotificationWithTimeout(absl::Seconds(30)));
  EXPECT_TRUE(done_b.WaitForNotificationWithTimeout(absl::Seconds(30)));
}

}  // namespace
}  // namespace qstrr::server
