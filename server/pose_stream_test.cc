#include "server/pose_stream.h"

#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace qstrr::server {
namespace {

// A batch of `n` samples of entity "e" from valid time `first` (seconds), one a second.
v1::AppendPosesRequest Batch(uint64_t id, int first, int n) {
  v1::AppendPosesRequest r;
  r.set_batch_id(id);
  for (int i = 0; i < n; ++i) {
    v1::PoseSample* s = r.add_samples();
    s->set_entity_id("e");
    s->set_frame_id("map");
    s->mutable_valid_time()->set_seconds(first + i);
    s->mutable_pose()->mutable_orientation()->set_w(1);
  }
  return r;
}

// A fake knowledge base: refuses a call holding a sample at `refused_second` ("samples[K]"
// its index in the call), and every call of more than `refuse_above` samples (when not 0);
// records the calls' sizes; record times count up from 100.
struct FakeAppend {
  int refused_second = -1;
  size_t refuse_above = 0;
  std::vector<size_t> calls;
  absl::StatusOr<ontology::TimeNs> operator()(ontology::PoseBatch b) {
    calls.push_back(b.samples.size());
    if (refuse_above > 0 && b.samples.size() > refuse_above) {
      return absl::InvalidArgumentError("together not");
    }
    for (size_t i = 0; i < b.samples.size(); ++i) {
      if (b.samples[i].valid_time == int64_t{refused_second} * 1'000'000'000) {
        return absl::FailedPreconditionError(absl::StrCat("samples[", i, "]: no"));
      }
    }
    return static_cast<ontology::TimeNs>(100 + calls.size());
  }
};

struct Outcome {
  absl::Status status;
  std::vector<std::pair<size_t, ontology::TimeNs>> applied;
};

Outcome Apply(const std::vector<v1::AppendPosesRequest>& run, FakeAppend& fake) {
  std::vector<const v1::AppendPosesRequest*> pointers;
  for (const auto& r : run) pointers.push_back(&r);
  Outcome out;
  out.status = ApplyRun(
      pointers, [&](ontology::PoseBatch b) { return fake(std::move(b)); },
      [&](size_t i, ontology::TimeNs t) { out.applied.push_back({i, t}); });
  return out;
}

TEST(ApplyRunTest, MergesTheBatchesIntoOneCall) {
  FakeAppend fake;
  Outcome out = Apply({Batch(7, 0, 3), Batch(8, 3, 2), Batch(9, 5, 4)}, fake);
  ASSERT_TRUE(out.status.ok()) << out.status;
  EXPECT_EQ(fake.calls, (std::vector<size_t>{9}));
  EXPECT_EQ(out.applied, (std::vector<std::pair<size_t, ontology::TimeNs>>{
                             {0, 101}, {1, 101}, {2, 101}}));
}

TEST(ApplyRunTest, ARefusedBatchIsFoundOneAtATimeWithItsOwnMessage) {
  FakeAppend fake;
  fake.refused_second = 6;  // sample 1 of batch 9, sample 6 of the merged call
  Outcome out = Apply({Batch(7, 0, 3), Batch(8, 3, 2), Batch(9, 5, 4), Batch(10, 9, 1)}, fake);
  EXPECT_EQ(out.status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(out.status.message(), "batch 9: samples[1]: no");
  EXPECT_EQ(fake.calls, (std::vector<size_t>{10, 3, 2, 4}));  // batch 10 not tried
  EXPECT_EQ(out.applied,
            (std::vector<std::pair<size_t, ontology::TimeNs>>{{0, 102}, {1, 103}}));
}

TEST(ApplyRunTest, RefusedTogetherButEachAloneFine) {
  FakeAppend fake;
  fake.refuse_above = 4;
  Outcome out = Apply({Batch(1, 0, 3), Batch(2, 3, 2), Batch(3, 5, 4)}, fake);
  ASSERT_TRUE(out.status.ok()) << out.status;
  EXPECT_EQ(fake.calls, (std::vector<size_t>{9, 3, 2, 4}));
  EXPECT_EQ(out.applied.size(), 3u);
}

TEST(ApplyRunTest, ABatchThatDoesNotConvertEndsTheRun) {
  FakeAppend fake;
  std::vector<v1::AppendPosesRequest> run = {Batch(1, 0, 3), Batch(2, 3, 2), Batch(3, 5, 4),
                                             Batch(4, 9, 1)};
  run[2].mutable_samples(2)->clear_valid_time();
  Outcome out = Apply(run, fake);
  EXPECT_EQ(out.status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(out.status.message(), "batch 3: samples[2].valid_time is required");
  EXPECT_EQ(fake.calls, (std::vector<size_t>{5}));  // batches 1 and 2 together
  EXPECT_EQ(out.applied.size(), 2u);
}

TEST(ApplyRunTest, OneBatchGoesAsItIs) {
  FakeAppend fake;
  fake.refused_second = 1;
  Outcome out = Apply({Batch(5, 0, 3)}, fake);
  EXPECT_EQ(out.status.message(), "batch 5: samples[1]: no");
  EXPECT_EQ(fake.calls, (std::vector<size_t>{3}));
  EXPECT_TRUE(out.applied.empty());
}

// The fast conversion gives what the careful one gives, errors included.
TEST(ToPoseBatchTest, MessagesAsBefore) {
  v1::AppendPosesRequest r = Batch(1, 0, 3);
  auto ok = ToPoseBatch(r);
  ASSERT_TRUE(ok.ok()) << ok.status();
  ASSERT_EQ(ok->samples.size(), 3u);
  EXPECT_EQ(ok->samples[2].valid_time, 2'000'000'000);
  EXPECT_EQ(ok->samples[2].entity_id, "e");
  EXPECT_EQ(ok->samples[2].frame_id, "map");

  v1::AppendPosesRequest no_pose = r;
  no_pose.mutable_samples(1)->clear_pose();
  EXPECT_EQ(ToPoseBatch(no_pose).status().message(), "samples[1].pose is required");

  v1::AppendPosesRequest bad_nanos = r;
  bad_nanos.mutable_samples(2)->mutable_valid_time()->set_nanos(-1);
  EXPECT_EQ(ToPoseBatch(bad_nanos).status().message(),
            "samples[2].valid_time: nanos -1 is outside [0, 999999999]");

  v1::AppendPosesRequest long_id = r;
  long_id.mutable_samples(1)->set_entity_id(std::string(200, 'x'));
  long_id.mutable_samples(2)->clear_pose();  // the string limit comes first
  absl::Status s = ToPoseBatch(long_id).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.message(), "samples[1].entity_id: 200 bytes")) << s;

  v1::AppendPosesRequest too_many = Batch(1, 0, kMaxSamplesPerBatch + 1);
  EXPECT_EQ(ToPoseBatch(too_many).status().code(), absl::StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace qstrr::server
