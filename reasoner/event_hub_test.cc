#include "reasoner/event_hub.h"

#include <atomic>
#include <thread>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::reasoner {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

ontology::Event Ev(int64_t seq, std::string type, std::string subject, std::string object) {
  ontology::Event e;
  e.seq = seq;
  e.type = std::move(type);
  e.subject = std::move(subject);
  e.object = std::move(object);
  e.valid_time = seq * 1000;
  return e;
}

std::vector<int64_t> Seqs(const EventHub::Subscription::Batch& b) {
  std::vector<int64_t> out;
  for (const auto& e : b.events) out.push_back(e->seq);
  return out;
}

TEST(EventHubTest, DeliversWhatMatchesAndSaysHowFarItWatched) {
  EventHub hub(10);
  auto car = hub.Subscribe({"", "car"}, 10);
  auto enter = hub.Subscribe({"onEnter", ""}, 10);
  auto all = hub.Subscribe({}, 10);
  ASSERT_TRUE(car && enter && all);
  hub.Publish({Ev(11, "onEnter", "car", "hall"), Ev(12, "onLeave", "bag", "car"),
               Ev(13, "onLeave", "bag", "hall")});
  auto b = car->Next(absl::ZeroDuration());
  ASSERT_TRUE(b.ok());
  EXPECT_THAT(Seqs(*b), ElementsAre(11, 12));
  EXPECT_EQ(b->watched_to, 13);  // 13 was considered too
  b = enter->Next(absl::ZeroDuration());
  EXPECT_THAT(Seqs(*b), ElementsAre(11));
  EXPECT_EQ(b->watched_to, 13);
  b = all->Next(absl::ZeroDuration(), /*max_events=*/2);
  EXPECT_THAT(Seqs(*b), ElementsAre(11, 12));
  EXPECT_EQ(b->watched_to, 12);  // 13 is still to come
  b = all->Next(absl::ZeroDuration());
  EXPECT_THAT(Seqs(*b), ElementsAre(13));
  EXPECT_EQ(hub.Latest(), 13);
}

TEST(EventHubTest, PollArmsACallbackThatAMatchingEventCallsOnce) {
  EventHub hub(0);
  auto s = hub.Subscribe({"", "car"}, 0);
  int called = 0;
  auto b = s->Poll(10, [&] { ++called; });
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b->events.empty());
  hub.Publish({Ev(1, "onEnter", "bag", "hall")});  // not the car's: not woken
  EXPECT_EQ(called, 0);
  hub.Publish({Ev(2, "onEnter", "car", "hall"), Ev(3, "onLeave", "car", "hall")});
  EXPECT_EQ(called, 1);  // once, however many came
  b = s->Poll(10, [&] { ++called; });
  ASSERT_TRUE(b.ok());
  EXPECT_THAT(Seqs(*b), ElementsAre(2, 3));
  EXPECT_EQ(b->watched_to, 3);
  // Something pending: not armed, so the next event calls nothing.
  hub.Publish({Ev(4, "onEnter", "car", "bay")});
  EXPECT_EQ(called, 1);
}

TEST(EventHubTest, ADisarmedCallbackIsNotCalled) {
  EventHub hub(0);
  auto s = hub.Subscribe({}, 0);
  int called = 0;
  ASSERT_TRUE(s->Poll(10, [&] { ++called; }).ok());
  EXPECT_TRUE(s->Disarm());
  EXPECT_FALSE(s->Disarm());  // nothing armed any more
  hub.Publish({Ev(1, "onEnter", "car", "hall")});
  EXPECT_EQ(called, 0);
  // Once called, there is nothing to take back.
  auto b = s->Poll(10, [&] { ++called; });
  EXPECT_THAT(Seqs(*b), ElementsAre(1));
  ASSERT_TRUE(s->Poll(10, [&] { ++called; }).ok());
  hub.Publish({Ev(2, "onEnter", "car", "hall")});
  EXPECT_EQ(called, 1);
  EXPECT_FALSE(s->Disarm());
}

TEST(EventHubTest, AnOverflowCallsTheArmedCallbackAndPollSaysWhereToResume) {
  EventHub hub(0, {.window = 100, .backlog = 2});
  auto s = hub.Subscribe({}, 0);
  int called = 0;
  ASSERT_TRUE(s->Poll(10, [&] { ++called; }).ok());
  hub.Publish({Ev(1, "onEnter", "car", "hall")});
  EXPECT_EQ(called, 1);
  hub.Publish({Ev(2, "onEnter", "car", "hall"), Ev(3, "onEnter", "car", "hall")});
  auto b = s->Poll(10, [&] { ++called; });
  EXPECT_EQ(b.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(b.status().message(), HasSubstr("after_seq = 0"));
}

TEST(EventHubTest, NothingNewTimesOutWithTheHubsNewest) {
  EventHub hub(5);
  auto s = hub.Subscribe({"", "car"}, 5);
  hub.Publish({Ev(6, "onEnter", "bag", "hall")});
  auto b = s->Next(absl::Milliseconds(20));
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b->events.empty());
  EXPECT_EQ(b->watched_to, 6);
}

TEST(EventHubTest, SubscribingInsideTheWindowTakesOverItsEvents) {
  EventHub hub(0, {.window = 3, .backlog = 10});
  hub.Publish({Ev(1, "a", "x", "y"), Ev(2, "a", "x", "y"), Ev(3, "b", "x", "y"),
               Ev(4, "a", "x", "y"), Ev(5, "a", "z", "y")});
  // 1 and 2 left the window: a watcher after 0 or 1 catches up from the store.
  EXPECT_EQ(hub.Subscribe({}, 0), nullptr);
  EXPECT_EQ(hub.Subscribe({}, 1), nullptr);
  auto s = hub.Subscribe({"a", "x"}, 2);
  ASSERT_NE(s, nullptr);
  EXPECT_THAT(Seqs(*s->Next(absl::ZeroDuration())), ElementsAre(4));
  // Ahead of the hub (the store had more when the watcher read it): nothing repeated.
  auto ahead = hub.Subscribe({}, 7);
  hub.Publish({Ev(6, "a", "x", "y"), Ev(7, "a", "x", "y"), Ev(8, "a", "x", "y")});
  EXPECT_THAT(Seqs(*ahead->Next(absl::ZeroDuration())), ElementsAre(8));
}

TEST(EventHubTest, PublishingTwiceDeliversOnce) {
  EventHub hub(0);
  auto s = hub.Subscribe({}, 0);
  hub.Publish({Ev(1, "a", "x", "y"), Ev(2, "a", "x", "y")});
  hub.Publish({Ev(2, "a", "x", "y"), Ev(3, "a", "x", "y")});
  EXPECT_THAT(Seqs(*s->Next(absl::ZeroDuration())), ElementsAre(1, 2, 3));
}

TEST(EventHubTest, ASlowWatcherIsEndedPastItsBacklogAndTheOthersGoOn) {
  EventHub hub(0, {.window = 100, .backlog = 8});
  auto slow = hub.Subscribe({}, 0);
  auto fast = hub.Subscribe({}, 0);
  hub.Publish({Ev(1, "a", "x", "y"), Ev(2, "a", "x", "y")});
  EXPECT_THAT(Seqs(*slow->Next(absl::ZeroDuration(), 1)), ElementsAre(1));
  EXPECT_THAT(Seqs(*fast->Next(absl::ZeroDuration())), ElementsAre(1, 2));
  std::vector<ontology::Event> more;
  for (int64_t seq = 3; seq <= 10; ++seq) more.push_back(Ev(seq, "a", "x", "y"));
  hub.Publish(more);  // slow would hold 2..10: past its backlog
  auto b = slow->Next(absl::ZeroDuration());
  EXPECT_EQ(b.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(b.status().message(), HasSubstr("resume with after_seq = 1"));
  EXPECT_THAT(Seqs(*fast->Next(absl::ZeroDuration())), ElementsAre(3, 4, 5, 6, 7, 8, 9, 10));
  // More than a backlog in the window: a new watcher reads from the store first.
  EXPECT_EQ(hub.Subscribe({}, 1), nullptr);
  EXPECT_NE(hub.Subscribe({"", "x"}, 3), nullptr);
}

TEST(EventHubTest, EveryWatcherGetsEveryEventOnceWhilePublishing) {
  EventHub hub(0, {.window = 1000, .backlog = 100000});
  constexpr int kWatchers = 16;
  constexpr int64_t kEvents = 20000;
  std::vector<std::unique_ptr<EventHub::Subscription>> subs;
  for (int i = 0; i < kWatchers; ++i) {
    subs.push_back(hub.Subscribe({"", absl::StrCat("robot-", i % 4)}, 0));
  }
  std::vector<std::vector<int64_t>> seen(kWatchers);
  std::vector<std::thread> threads;
  for (int i = 0; i < kWatchers; ++i) {
    threads.emplace_back([&, i] {
      int64_t watched = 0;
      while (watched < kEvents) {
        auto b = subs[i]->Next(absl::Milliseconds(100));
        ASSERT_TRUE(b.ok()) << b.status();
        for (const auto& e : b->events) seen[i].push_back(e->seq);
        watched = b->watched_to;
      }
    });
  }
  for (int64_t seq = 1; seq <= kEvents; seq += 10) {
    std::vector<ontology::Event> batch;
    for (int64_t k = seq; k < seq + 10; ++k) {
      batch.push_back(Ev(k, "onEnter", absl::StrCat("robot-", k % 8), "hall"));
    }
    hub.Publish(std::move(batch));
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < kWatchers; ++i) {
    ASSERT_EQ(seen[i].size(), static_cast<std::size_t>(kEvents / 8)) << "watcher " << i;
    for (std::size_t k = 0; k < seen[i].size(); ++k) {
      EXPECT_EQ(seen[i][k] % 8, i % 4);
      if (k > 0) {
        EXPECT_LT(seen[i][k - 1], seen[i][k]);
      }
    }
  }
}

}  // namespace
}  // namespace qstrr::reasoner
