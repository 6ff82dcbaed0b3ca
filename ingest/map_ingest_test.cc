#include "ingest/map_ingest.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/sqlite_store.h"

namespace qstrr::ingest {
namespace {

using ::testing::HasSubstr;

std::string Floats(const std::vector<float>& v) {
  std::string out(v.size() * 4, '\0');
  std::memcpy(out.data(), v.data(), out.size());
  return out;
}

class MapIngestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("qstrr_ingest_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    auto store = storage::SqliteStore::Open((dir_ / "kb.db").string());
    ASSERT_TRUE(store.ok()) << store.status();
    store_ = *std::move(store);
    ingest_ = std::make_unique<MapIngest>(store_.get(), nullptr, MapIngestOptions{1000});
    auto session = ingest_->RegisterWorker("mapper-1", "robot-1", "map");
    ASSERT_TRUE(session.ok()) << session.status();
    session_ = session->id;
  }
  void TearDown() override {
    ingest_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  // Chunk `index` of upload "u" with points i = first .. first + n - 1 at (i, 2i, 3i).
  ontology::MapChunkRecord Chunk(int64_t seq, int index, int first, int n) {
    ontology::MapChunkRecord c;
    c.session_id = session_;
    c.seq = seq;
    c.upload_id = "u";
    c.index = index;
    std::vector<float> xyz;
    for (int i = first; i < first + n; ++i) {
      xyz.insert(xyz.end(), {float(i), float(2 * i), float(3 * i)});
    }
    c.xyz = Floats(xyz);
    return c;
  }
  static ontology::MapHeader Header(int64_t points, int chunks, uint32_t crc) {
    ontology::MapHeader h;
    h.frame_id = "map";
    h.acquisition_time = 1'000'000'000;
    h.point_count = points;
    h.chunk_count = chunks;
    h.crc32 = crc;
    return h;
  }
  static uint32_t Crc(const ontology::MapChunkRecord& c) {
    return ChunkCrc32(c.xyz, c.normals, c.intensity, c.labels);
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<MapIngest> ingest_;
  std::string session_;
};

TEST_F(MapIngestTest, AnUploadCommitsWithItsLastChunkAndRetriesApplyOnce) {
  auto c0 = Chunk(1, 0, 0, 10), c1 = Chunk(2, 1, 10, 5);
  std::string all = c0.xyz + c1.xyz;
  c0.header = Header(15, 2, ChunkCrc32(all, "", "", ""));
  auto a0 = ingest_->AppendChunk(c0, Crc(c0));
  ASSERT_TRUE(a0.ok()) << a0.status();
  EXPECT_EQ(a0->points_received, 10);
  EXPECT_TRUE(a0->map_id.empty());
  // Not committed yet: the upload says where to go on.
  auto status = ingest_->GetUpload(session_, "u");
  ASSERT_TRUE(status.ok());
  EXPECT_EQ(status->chunks_received, 1);
  EXPECT_TRUE(store_->ListMaps({})->maps.empty());
  // A retry of chunk 0 is acknowledged again, not stored twice.
  auto again = ingest_->AppendChunk(c0, Crc(c0));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_TRUE(again->duplicate);
  EXPECT_EQ(again->points_received, 10);
  auto a1 = ingest_->AppendChunk(c1, Crc(c1));
  ASSERT_TRUE(a1.ok()) << a1.status();
  EXPECT_FALSE(a1->map_id.empty());
  EXPECT_EQ(store_->GetSession(session_)->last_seq, 2);
  auto map = store_->GetMap(a1->map_id, {});
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map->header.point_count, 15);
  std::string read;
  ASSERT_TRUE(store_->ReadMapChunks(a1->map_id, [&](const ontology::MapChunkRecord& c) {
                      read += c.xyz;
                      return absl::OkStatus();
                    }).ok());
  EXPECT_EQ(read, all);
  // The last chunk retried: the same map.
  EXPECT_EQ(ingest_->AppendChunk(c1, Crc(c1))->map_id, a1->map_id);
}

TEST_F(MapIngestTest, SessionsResumeAndSequencesHaveNoGaps) {
  auto same = ingest_->RegisterWorker("mapper-1", "robot-1", "map");
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->id, session_);
  EXPECT_NE(ingest_->RegisterWorker("mapper-1", "robot-2", "map")->id, session_);
  auto c = Chunk(3, 0, 0, 2);
  c.header = Header(2, 1, Crc(c));
  auto gap = ingest_->AppendChunk(c, Crc(c));
  EXPECT_EQ(gap.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(gap.status().message(), HasSubstr("expected 1"));
  c.session_id = "session-nope";
  EXPECT_EQ(ingest_->AppendChunk(c, Crc(c)).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(ingest_->RegisterWorker("", "robot-1", "map").status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(MapIngestTest, BadChunksAreRefusedAndChangeNothing) {
  auto check = [&](ontology::MapChunkRecord c, uint32_t crc, absl::StatusCode code,
                   const std::string& words) {
    auto r = ingest_->AppendChunk(c, crc);
    EXPECT_EQ(r.status().code(), code) << r.status();
    EXPECT_THAT(r.status().message(), HasSubstr(words));
    EXPECT_EQ(store_->GetSession(session_)->last_seq, 0);
  };
  auto c = Chunk(1, 0, 0, 4);
  c.header = Header(4, 1, Crc(c));
  {
    auto nan = c;
    std::vector<float> xyz = {0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 1};
    nan.xyz = Floats(xyz);
    nan.header = Header(2, 1, Crc(nan));
    check(nan, Crc(nan), absl::StatusCode::kInvalidArgument, "point 1 (1 of the map): xyz y");
    auto inf = nan;
    xyz[4] = std::numeric_limits<float>::infinity();
    inf.xyz = Floats(xyz);
    check(inf, Crc(inf), absl::StatusCode::kInvalidArgument, "not a finite number");
  }
  {
    auto empty = c;
    empty.header->point_count = 0;
    check(empty, Crc(c), absl::StatusCode::kInvalidArgument, "at least one point");
    auto big = c;
    big.header->point_count = 1001;
    check(big, Crc(c), absl::StatusCode::kResourceExhausted, "limit of 1000");
  }
  {
    auto odd = c;
    odd.xyz.pop_back();
    check(odd, Crc(odd), absl::StatusCode::kInvalidArgument, "12 (three float32) a point");
    auto normals = c;
    normals.header->has_normals = true;
    normals.normals = Floats({0, 0, 1});
    check(normals, Crc(normals), absl::StatusCode::kInvalidArgument,
          "normals holds 12 bytes; 4 points need 48");
    auto labels = c;
    labels.labels = "abcd";
    check(labels, Crc(labels), absl::StatusCode::kInvalidArgument, "need none");
  }
  check(c, Crc(c) ^ 1, absl::StatusCode::kInvalidArgument, "checksum");
  auto whole = c;
  whole.header->crc32 ^= 1;
  check(whole, Crc(c), absl::StatusCode::kInvalidArgument, "upload's checksum");
  auto short_ = c;
  short_.header->point_count = 5;
  check(short_, Crc(c), absl::StatusCode::kInvalidArgument, "the header says 5");
  // Out of order: chunk 2 after chunk 0.
  auto first = Chunk(1, 0, 0, 2);
  first.header = Header(6, 3, 0);
  ASSERT_TRUE(ingest_->AppendChunk(first, Crc(first)).ok());
  auto third = Chunk(2, 2, 4, 2);
  auto r = ingest_->AppendChunk(third, Crc(third));
  EXPECT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(r.status().message(), HasSubstr("expected chunk 1"));
}

}  // namespace
}  // namespace qstrr::ingest
