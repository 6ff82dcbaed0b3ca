// SqliteStore on a failing disk (a FaultEnv): a write whose disk call fails returns
// RESOURCE_EXHAUSTED or UNAVAILABLE naming the file, is not visible, and can be retried; what
// was acknowledged before stays; and the store reopens with the real Env and passes SQLite's
// integrity checks. Each fault is swept over every call of its kind one write makes.
#include <sqlite3.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/fault_env.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {
namespace {

using ontology::BoxShape;
using ontology::Entity;
using ontology::kTimeMax;
using ::testing::AnyOf;
using ::testing::HasSubstr;

Entity MakeEntity(const std::string& id) {
  Entity e;
  e.id = id;
  e.concept_name = "Chair";
  e.label = "chair " + id;
  e.shape = BoxShape{{0, 0, 0}, {1, 1, 1}};
  return e;
}

// One kind of write, repeated: write k, and a check that exactly writes 0 .. n-1 are there.
struct Scenario {
  std::string name;
  std::function<void(SqliteStore&)> setup;
  std::function<absl::Status(SqliteStore&, int k)> write;
  std::function<void(SqliteStore&, const std::string& path, int n)> expect_written;
};

Scenario CreateEntities() {
  return {"CreateEntity", [](SqliteStore&) {},
          [](SqliteStore& store, int k) {
            return store.CreateEntity(MakeEntity(absl::StrCat("e-", k)), 100).status();
          },
          [](SqliteStore& store, const std::string&, int n) {
            ontology::EntityQuery q;
            q.limit = 1000;
            auto page = store.ListEntities(q);
            ASSERT_TRUE(page.ok()) << page.status();
            ASSERT_EQ(page->entities.size(), static_cast<std::size_t>(n));
            for (int k = 0; k < n; ++k) {
              auto v = store.GetEntity(absl::StrCat("e-", k), kTimeMax, {});
              ASSERT_TRUE(v.ok()) << v.status();
              EXPECT_EQ(v->entity, MakeEntity(absl::StrCat("e-", k)));
            }
          }};
}

Scenario AppendPoses() {
  constexpr int kPerBatch = 3;
  return {"AppendPoses",
          [](SqliteStore& store) { ASSERT_TRUE(store.CreateEntity(MakeEntity("m"), 0).ok()); },
          [](SqliteStore& store, int k) {
            ontology::PoseBatch batch;
            for (int i = 0; i < kPerBatch; ++i) {
              ontology::PoseSample s;
              s.entity_id = "m";
              s.valid_time = 1000 * (k + 1) + i;
              s.frame_id = "map";
              s.pose.position = {double(k), double(i), 0};
              batch.samples.push_back(s);
            }
            return store.AppendPoses(batch).status();
          },
          [](SqliteStore& store, const std::string&, int n) {
            ontology::PoseQuery q;
            q.entity_id = "m";
            q.limit = 10000;
            auto page = store.ListPoses(q);
            ASSERT_TRUE(page.ok()) << page.status();
            ASSERT_EQ(page->samples.size(), static_cast<std::size_t>(kPerBatch * n));
            if (n > 0) {
              EXPECT_EQ(page->samples.back().valid_time, 1000 * n + kPerBatch - 1);
            }
          }};
}

// A map of one chunk per write: its points go to the points file, its rows to SQLite.
constexpr int kMapPoints = 500;
std::string MapPoints(int k) {
  std::string xyz(12 * kMapPoints, '\0');
  for (int i = 0; i < 3 * kMapPoints; ++i) {
    const float v = static_cast<float>(k * 10000 + i);
    std::memcpy(xyz.data() + 4 * i, &v, 4);
  }
  return xyz;
}

Scenario UploadMaps() {
  auto session = std::make_shared<std::string>();
  return {"UploadMap",
          [session](SqliteStore& store) {
            auto registered = store.RegisterWorker("worker", "robot", "map");
            ASSERT_TRUE(registered.ok()) << registered.status();
            *session = registered->id;
          },
          [session](SqliteStore& store, int k) -> absl::Status {
            ontology::MapChunkRecord c;
            c.session_id = *session;
            c.seq = k + 1;
            c.upload_id = absl::StrCat("u-", k);
            c.index = 0;
            ontology::MapHeader h;
            h.frame_id = "map";
            h.point_count = kMapPoints;
            h.chunk_count = 1;
            c.xyz = MapPoints(k);
            c.points = kMapPoints;
            c.crc32 = static_cast<uint32_t>(
                crc32(0, reinterpret_cast<const Bytef*>(c.xyz.data()), c.xyz.size()));
            h.crc32 = c.crc32;
            c.header = h;
            c.points_so_far = kMapPoints;
            c.crc_so_far = c.crc32;
            c.commit_map_id = absl::StrCat("map-", k);
            return store.AppendMapChunk(c).status();
          },
          [](SqliteStore& store, const std::string& path, int n) {
            ontology::MapQuery q;
            q.limit = 1000;
            auto maps = store.ListMaps(q);
            ASSERT_TRUE(maps.ok()) << maps.status();
            ASSERT_EQ(maps->maps.size(), static_cast<std::size_t>(n));
            for (int k = 0; k < n; ++k) {
              int chunks = 0;
              absl::Status read = store.ReadMapChunks(absl::StrCat("map-", k),
                                                      [&](const ontology::MapChunkRecord& c) {
                                                        ++chunks;
                                                        EXPECT_EQ(c.xyz, MapPoints(k));
                                                        return absl::OkStatus();
                                                      });
              ASSERT_TRUE(read.ok()) << read;
              EXPECT_EQ(chunks, 1);
            }
            // The points of a failed write are cut off: the file holds the committed ones.
            EXPECT_EQ(std::filesystem::file_size(path + "-points"), 12u * kMapPoints * n);
          }};
}

// Two OPI reports per write: their points are appended unsynced and synced on another thread
// while the rows are written.
constexpr int kOpiPoints = 100;
Scenario ReportOpis() {
  auto session = std::make_shared<std::string>();
  return {"ReportOpis",
          [session](SqliteStore& store) {
            auto registered = store.RegisterWorker("worker", "robot", "map");
            ASSERT_TRUE(registered.ok()) << registered.status();
            *session = registered->id;
          },
          [session](SqliteStore& store, int k) -> absl::Status {
            std::vector<ontology::OpiRecord> reports(2);
            for (int j = 0; j < 2; ++j) {
              ontology::OpiRecord& r = reports[j];
              r.session_id = *session;
              r.seq = 2 * k + j + 1;
              r.entity = MakeEntity(absl::StrCat("opi-", k, "-", j));
              r.label = "chair";
              r.confidence = 0.9f;
              r.observed = 1000 + k;
              r.xyz = MapPoints(k).substr(0, 12 * kOpiPoints);
              r.content_crc = static_cast<uint32_t>(r.seq);
            }
            return store.AppendOpiReports(reports).status();
          },
          [](SqliteStore& store, const std::string& path, int n) {
            ontology::EntityQuery q;
            q.limit = 1000;
            auto page = store.ListEntities(q);
            ASSERT_TRUE(page.ok()) << page.status();
            ASSERT_EQ(page->entities.size(), static_cast<std::size_t>(2 * n));
            for (int k = 0; k < n; ++k) {
              for (int j = 0; j < 2; ++j) {
                auto seen = store.ListObservations(absl::StrCat("opi-", k, "-", j));
                ASSERT_TRUE(seen.ok()) << seen.status();
                ASSERT_EQ(seen->size(), 1u);
                EXPECT_EQ((*seen)[0].points, kOpiPoints);
              }
            }
            EXPECT_EQ(std::filesystem::file_size(path + "-points"), 2u * 12 * kOpiPoints * n);
          }};
}

struct FaultCase {
  std::string name;
  Fault fault;  // skip is swept
};

std::vector<FaultCase> FaultCases() {
  return {
      {"EIO on write", Fault::On(FileOp::kWrite, EIO)},
      {"ENOSPC on write", Fault::On(FileOp::kWrite, ENOSPC)},
      {"short write, then ENOSPC", Fault::On(FileOp::kWrite, ENOSPC).Short(Fault::kHalf)},
      {"short write, then EIO", Fault::On(FileOp::kWrite, EIO).Short(7)},
      {"EIO on fsync", Fault::On(FileOp::kSync, EIO)},
      {"ENOSPC on fsync", Fault::On(FileOp::kSync, ENOSPC)},
  };
}

class SqliteStoreFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("qstrr_store_fault_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  // A new, empty folder for one run; returns the database's path in it.
  std::string NewDatabase(const std::string& name) {
    const auto dir = root_ / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return (dir / "kb.db").string();
  }
  static std::unique_ptr<SqliteStore> Open(const std::string& path, Env* env) {
    auto store = SqliteStore::Open(path, {.env = env});
    EXPECT_TRUE(store.ok()) << store.status();
    return store.ok() ? *std::move(store) : nullptr;
  }
  // SQLite's own checks of the closed database, opened without the store.
  static void ExpectIntact(const std::string& path) {
    auto db = Connection::Open(path, SQLITE_OPEN_READWRITE);
    ASSERT_TRUE(db.ok()) << db.status();
    auto check = (*db)->Prepare("PRAGMA integrity_check");
    ASSERT_TRUE(check.ok());
    auto row = (*check)->Step();
    ASSERT_TRUE(row.ok() && *row) << row.status();
    EXPECT_EQ((*check)->Text(0), "ok");
    auto keys = (*db)->Prepare("PRAGMA foreign_key_check");
    ASSERT_TRUE(keys.ok());
    auto bad = (*keys)->Step();
    ASSERT_TRUE(bad.ok());
    EXPECT_FALSE(*bad) << "a row refers to a missing one";
  }

  // Runs `scenario` with `fault` armed at each matching call of one write in turn (skip = 0,
  // 1, ...) until a write makes fewer calls than that.
  void Sweep(const Scenario& scenario, const FaultCase& fault_case) {
    SCOPED_TRACE(scenario.name + ", " + fault_case.name);
    const std::string path = NewDatabase("sweep");
    FaultEnv env(Env::Default());
    auto store = Open(path, &env);
    ASSERT_NE(store, nullptr);
    scenario.setup(*store);
    int written = 0;
    int failures = 0;
    for (int skip = 0;; ++skip) {
      ASSERT_LT(skip, 200) << "the sweep does not end";
      Fault fault = fault_case.fault;
      fault.skip = skip;
      env.Inject(fault);
      const int64_t fired = env.fired();
      absl::Status s = scenario.write(*store, written);
      const bool hit = env.fired() > fired;
      env.Clear();
      if (!s.ok()) {
        ++failures;
        EXPECT_TRUE(hit) << s;
        if (fault.error == ENOSPC) {
          EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted) << s;
          EXPECT_THAT(s.message(), HasSubstr("No space left on device"));
        } else {
          EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
          EXPECT_THAT(s.message(), HasSubstr("Input/output error"));
        }
        EXPECT_THAT(s.message(), HasSubstr(std::filesystem::path(path).parent_path().string()))
            << "the message names the file";
        // Not visible, and nothing acknowledged before is lost.
        scenario.expect_written(*store, path, written);
        // The disk works again: the same write succeeds.
        absl::Status again = scenario.write(*store, written);
        ASSERT_TRUE(again.ok()) << again;
      }
      ++written;
      if (!hit) break;
    }
    EXPECT_GT(failures, 0) << "no write failed";
    scenario.expect_written(*store, path, written);
    store.reset();
    ExpectIntact(path);
    store = Open(path, Env::Default());
    ASSERT_NE(store, nullptr);
    scenario.expect_written(*store, path, written);
  }

  std::filesystem::path root_;
};

TEST_F(SqliteStoreFaultTest, CreateEntityFailsWholeAndIsRetried) {
  for (const FaultCase& f : FaultCases()) Sweep(CreateEntities(), f);
}

TEST_F(SqliteStoreFaultTest, PoseBatchFailsWholeAndIsRetried) {
  for (const FaultCase& f : FaultCases()) Sweep(AppendPoses(), f);
}

// Faults on the points file and on the database's WAL alike.
TEST_F(SqliteStoreFaultTest, MapUploadFailsWholeAndIsRetried) {
  for (const FaultCase& f : FaultCases()) Sweep(UploadMaps(), f);
}

TEST_F(SqliteStoreFaultTest, OpiReportsFailWholeAndAreRetried) {
  for (const FaultCase& f : FaultCases()) Sweep(ReportOpis(), f);
}

// Many writers, so that groups commit together: a fault in a group's commit fails every write
// of it, and exactly the acknowledged ones are there, in this process and after reopening.
TEST_F(SqliteStoreFaultTest, AFailedGroupCommitAcknowledgesNoneOfItsWrites) {
  const std::string path = NewDatabase("groups");
  FaultEnv env(Env::Default());
  auto store = Open(path, &env);
  ASSERT_NE(store, nullptr);
  for (int skip : {3, 11, 12, 30, 47}) env.Inject(Fault::On(FileOp::kWrite).Skip(skip));
  for (int skip : {5, 19}) env.Inject(Fault::On(FileOp::kSync).Skip(skip));
  absl::Mutex mutex;
  std::vector<std::string> acknowledged;
  int failed = 0;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 25; ++i) {
        const std::string id = absl::StrCat("t", t, "-", i);
        absl::Status s = store->CreateEntity(MakeEntity(id), 100).status();
        absl::MutexLock lock(&mutex);
        if (s.ok()) {
          acknowledged.push_back(id);
        } else {
          EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
          ++failed;
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_GT(failed, 0);
  std::sort(acknowledged.begin(), acknowledged.end());
  auto listed = [&] {
    ontology::EntityQuery q;
    q.limit = 1000;
    auto page = store->ListEntities(q);
    EXPECT_TRUE(page.ok()) << page.status();
    std::vector<std::string> ids;
    for (const auto& v : page->entities) ids.push_back(v.entity.id);
    return ids;
  };
  EXPECT_EQ(listed(), acknowledged);
  store.reset();
  ExpectIntact(path);
  store = Open(path, Env::Default());
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(listed(), acknowledged);
}

// The disk fills up (the FaultEnv's space limit): writes to the database and to the points
// file fail with RESOURCE_EXHAUSTED; once space is freed the same store goes on.
TEST_F(SqliteStoreFaultTest, AFullDiskRefusesWritesUntilSpaceIsFreed) {
  const std::string path = NewDatabase("full");
  FaultEnv env(Env::Default());
  auto store = Open(path, &env);
  ASSERT_NE(store, nullptr);
  Scenario entities = CreateEntities();
  Scenario maps = UploadMaps();
  maps.setup(*store);
  env.LimitSpace(256 << 10);
  int entities_written = 0;
  int maps_written = 0;
  absl::Status full;
  while (true) {
    ASSERT_LT(maps_written, 1000);
    full = maps.write(*store, maps_written);
    if (!full.ok()) break;
    ++maps_written;
  }
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted) << full;
  EXPECT_THAT(full.message(), HasSubstr("No space left on device"));
  while (true) {
    ASSERT_LT(entities_written, 10000);
    full = entities.write(*store, entities_written);
    if (!full.ok()) break;
    ++entities_written;
  }
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted) << full;
  EXPECT_THAT(full.message(), AnyOf(HasSubstr("kb.db-wal"), HasSubstr("kb.db'")));
  entities.expect_written(*store, path, entities_written);
  maps.expect_written(*store, path, maps_written);
  env.Clear();  // space freed
  ASSERT_TRUE(entities.write(*store, entities_written++).ok());
  ASSERT_TRUE(maps.write(*store, maps_written++).ok());
  store.reset();
  ExpectIntact(path);
  store = Open(path, Env::Default());
  ASSERT_NE(store, nullptr);
  entities.expect_written(*store, path, entities_written);
  maps.expect_written(*store, path, maps_written);
}

// Creating a database fails at a write or sync (of the migrations, of the points file's
// folder entry): at the first, the last and some between; opening it again on a working disk
// finishes what was left.
TEST_F(SqliteStoreFaultTest, ANewDatabaseOpensAfterAFaultInItsCreation) {
  for (FileOp op : {FileOp::kWrite, FileOp::kSync, FileOp::kSyncDir}) {
    int64_t calls = 0;
    {
      FaultEnv counting(Env::Default());
      auto store = Open(NewDatabase("count"), &counting);
      ASSERT_NE(store, nullptr);
      calls = counting.Calls(op);  // of the opening alone, not of the closing
    }
    ASSERT_GT(calls, 0);
    std::set<int64_t> skips = {0, 1, calls / 4, calls / 2, 3 * calls / 4, calls - 2, calls - 1};
    for (int64_t skip : skips) {
      if (skip < 0 || skip >= calls) continue;
      SCOPED_TRACE(absl::StrCat("op ", static_cast<int>(op), ", call ", skip, " of ", calls));
      const std::string path = NewDatabase("create");
      FaultEnv env(Env::Default());
      env.Inject(Fault::On(op).Skip(static_cast<int>(skip)));
      {
        auto store = SqliteStore::Open(path, {.env = &env});
        ASSERT_EQ(env.fired(), 1);
        // It may open: SQLite does without some writes (the lock file's pid too).
        if (!store.ok()) {
          EXPECT_EQ(store.status().code(), absl::StatusCode::kUnavailable) << store.status();
          EXPECT_THAT(store.status().message(), HasSubstr("Input/output error"));
        }
      }
      auto reopened = Open(path, Env::Default());
      ASSERT_NE(reopened, nullptr);
      Scenario entities = CreateEntities();
      ASSERT_TRUE(entities.write(*reopened, 0).ok());
      reopened.reset();
      ExpectIntact(path);
    }
  }
}

// A crash in the middle of writing points leaves bytes no row refers to at the end of the
// points file: the store opens, reads what rows refer to, and writes after them.
TEST_F(SqliteStoreFaultTest, PointsPastWhatRowsReferToAreIgnoredOnOpen) {
  const std::string path = NewDatabase("tail");
  Scenario maps = UploadMaps();
  auto store = Open(path, Env::Default());
  ASSERT_NE(store, nullptr);
  maps.setup(*store);
  ASSERT_TRUE(maps.write(*store, 0).ok());
  store.reset();
  {
    auto points = Env::Default()->OpenFile(path + "-points", OpenMode::kReadWrite);
    ASSERT_TRUE(points.ok());
    ASSERT_TRUE((*points)->WriteAt(12 * kMapPoints, std::string(1000, '\x7f')).ok());
  }
  store = Open(path, Env::Default());
  ASSERT_NE(store, nullptr);
  ASSERT_TRUE(maps.write(*store, 1).ok());
  ontology::MapQuery q;
  auto listed = store->ListMaps(q);
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(listed->maps.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    absl::Status read =
        store->ReadMapChunks(absl::StrCat("map-", k), [&](const ontology::MapChunkRecord& c) {
          EXPECT_EQ(c.xyz, MapPoints(k));
          return absl::OkStatus();
        });
    EXPECT_TRUE(read.ok()) << read;
  }
}

}  // namespace
}  // namespace qstrr::storage
