// The POSIX Env and the fault-injecting one: what each call does, and how faults fire.
#include "storage/fault_env.h"

#include <unistd.h>

#include <filesystem>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::storage {
namespace {

using ::testing::HasSubstr;

class EnvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("qstrr_env_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string ReadAll(File& file) {
    auto size = file.Size();
    EXPECT_TRUE(size.ok()) << size.status();
    std::string out(static_cast<std::size_t>(*size), '\0');
    auto n = file.ReadAt(0, out.size(), out.data());
    EXPECT_TRUE(n.ok()) << n.status();
    out.resize(*n);
    return out;
  }

  std::filesystem::path dir_;
};

TEST_F(EnvTest, PosixFileWritesReadsTruncatesAndSyncs) {
  Env* env = Env::Default();
  auto file = env->OpenFile(Path("f"), OpenMode::kCreate);
  ASSERT_TRUE(file.ok()) << file.status();
  ASSERT_TRUE((*file)->WriteAt(0, "hello world").ok());
  ASSERT_TRUE((*file)->WriteAt(6, "there").ok());
  ASSERT_TRUE((*file)->Sync(/*data_only=*/true).ok());
  ASSERT_TRUE((*file)->Sync(/*data_only=*/false).ok());
  EXPECT_EQ(ReadAll(**file), "hello there");
  char buffer[16];
  auto n = (*file)->ReadAt(6, sizeof(buffer), buffer);  // past the end: fewer bytes
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 5u);
  ASSERT_TRUE((*file)->Truncate(5).ok());
  EXPECT_EQ(ReadAll(**file), "hello");
  ASSERT_TRUE(env->SyncDir(dir_.string()).ok());
}

TEST_F(EnvTest, PosixEnvRenamesRemovesAndNamesWhatFailed) {
  Env* env = Env::Default();
  ASSERT_TRUE(env->OpenFile(Path("a"), OpenMode::kCreate).ok());
  ASSERT_TRUE(env->RenameFile(Path("a"), Path("b")).ok());
  EXPECT_FALSE(std::filesystem::exists(Path("a")));
  ASSERT_TRUE(env->RemoveFile(Path("b")).ok());
  auto missing = env->OpenFile(Path("b"), OpenMode::kReadWrite);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(missing.status().message(), HasSubstr("opening '" + Path("b") + "'"));
  EXPECT_THAT(missing.status().message(), HasSubstr("No such file"));
  EXPECT_EQ(env->SyncDir(Path("nowhere")).code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(EnvTest, LockFileIsExclusiveUntilClosed) {
  Env* env = Env::Default();
  auto lock = env->LockFile(Path("lock"));
  ASSERT_TRUE(lock.ok()) << lock.status();
  // flock locks belong to the open file description: a second open in this process conflicts.
  auto second = env->LockFile(Path("lock"));
  EXPECT_EQ(second.status().code(), absl::StatusCode::kAborted);
  lock->reset();
  EXPECT_TRUE(env->LockFile(Path("lock")).ok());
}

TEST(IoErrorTest, CodesSayWhatACallerCanDo) {
  EXPECT_EQ(IoError("writing", "/x", ENOSPC).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(IoError("writing", "/x", ENOSPC).message(), HasSubstr("the disk is full"));
  EXPECT_EQ(IoError("writing", "/x", EDQUOT).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(IoError("writing", "/x", EDQUOT).message(), HasSubstr("the quota is used up"));
  EXPECT_EQ(IoError("writing", "/x", EIO).code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(IoError("opening", "/x", EACCES).code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(IoError("syncing", "/x", EIO).message(), "syncing '/x': Input/output error");
  EXPECT_EQ(ErrnoOf(IoError("writing", "/x", ENOSPC)), ENOSPC);
  EXPECT_EQ(ErrnoOf(IoError("writing", "/x", EIO)), EIO);
}

TEST_F(EnvTest, FaultsFireOnTheChosenCallsOfTheChosenFiles) {
  FaultEnv env(Env::Default());
  env.Inject(Fault::On(FileOp::kWrite).Files("-points").Skip(1).Times(2));
  auto points = env.OpenFile(Path("db-points"), OpenMode::kCreate);
  auto other = env.OpenFile(Path("db"), OpenMode::kCreate);
  ASSERT_TRUE(points.ok() && other.ok());
  EXPECT_TRUE((*points)->WriteAt(0, "a").ok());  // skipped
  absl::Status failed = (*points)->WriteAt(1, "b");
  EXPECT_EQ(failed.code(), absl::StatusCode::kUnavailable);
  EXPECT_THAT(failed.message(), HasSubstr("injected fault"));
  EXPECT_THAT(failed.message(), HasSubstr(Path("db-points")));
  EXPECT_FALSE((*points)->WriteAt(1, "b").ok());
  EXPECT_TRUE((*other)->WriteAt(0, "x").ok());   // another file
  EXPECT_TRUE((*points)->WriteAt(1, "b").ok());  // the faults are spent
  EXPECT_EQ(ReadAll(**points), "ab");
  EXPECT_EQ(env.fired(), 2);
  EXPECT_EQ(env.Calls(FileOp::kWrite, "-points"), 4);
  EXPECT_EQ(env.Calls(FileOp::kWrite), 5);
}

TEST_F(EnvTest, AShortWriteLeavesAPrefixAndFails) {
  FaultEnv env(Env::Default());
  env.Inject(Fault::On(FileOp::kWrite, ENOSPC).Short(Fault::kHalf));
  auto file = env.OpenFile(Path("f"), OpenMode::kCreate);
  ASSERT_TRUE(file.ok());
  absl::Status s = (*file)->WriteAt(0, "abcdefgh");
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(ReadAll(**file), "abcd");
}

TEST_F(EnvTest, SyncRenameRemoveTruncateAndOpenFaults) {
  FaultEnv env(Env::Default());
  for (FileOp op : {FileOp::kSync, FileOp::kRename, FileOp::kRemove, FileOp::kTruncate,
                    FileOp::kSyncDir, FileOp::kRead}) {
    env.Inject(Fault::On(op));
  }
  auto file = env.OpenFile(Path("a"), OpenMode::kCreate);
  ASSERT_TRUE(file.ok());
  ASSERT_TRUE((*file)->WriteAt(0, "abc").ok());
  EXPECT_EQ((*file)->Sync(true).code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE((*file)->Sync(true).ok());
  EXPECT_FALSE((*file)->Truncate(1).ok());
  char c;
  EXPECT_FALSE((*file)->ReadAt(0, 1, &c).ok());
  EXPECT_FALSE(env.RenameFile(Path("a"), Path("b")).ok());
  EXPECT_TRUE(std::filesystem::exists(Path("a")));  // a failed rename renames nothing
  EXPECT_FALSE(env.RemoveFile(Path("a")).ok());
  EXPECT_FALSE(env.SyncDir(dir_.string()).ok());
  EXPECT_TRUE(env.RenameFile(Path("a"), Path("b")).ok());
  EXPECT_TRUE(env.RemoveFile(Path("b")).ok());
  env.Inject(Fault::On(FileOp::kOpen, EACCES));
  EXPECT_EQ(env.OpenFile(Path("c"), OpenMode::kCreate).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(env.fired(), 7);
}

TEST_F(EnvTest, SpaceRunsOutAfterTheLimit) {
  FaultEnv env(Env::Default());
  auto file = env.OpenFile(Path("f"), OpenMode::kCreate);
  ASSERT_TRUE(file.ok());
  env.LimitSpace(10);
  EXPECT_TRUE((*file)->WriteAt(0, "0123456").ok());
  absl::Status s = (*file)->WriteAt(7, "789abc");
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(s.message(), HasSubstr("No space left on device"));
  EXPECT_EQ(ReadAll(**file), "0123456789");  // what fitted
  EXPECT_FALSE((*file)->WriteAt(10, "d").ok());
  env.Clear();
  EXPECT_TRUE((*file)->WriteAt(10, "d").ok());
}

// A file opened elsewhere (as SQLite's are) gets the faults once adopted.
TEST_F(EnvTest, AdoptedFilesFailToo) {
  FaultEnv env(Env::Default());
  env.Inject(Fault::On(FileOp::kWrite).Files("-wal"));
  auto opened = Env::Default()->OpenFile(Path("db-wal"), OpenMode::kCreate);
  ASSERT_TRUE(opened.ok());
  std::unique_ptr<File> file = env.Adopt(*std::move(opened));
  EXPECT_FALSE(file->WriteAt(0, "x").ok());
  EXPECT_TRUE(file->WriteAt(0, "x").ok());
  EXPECT_EQ(env.Calls(FileOp::kWrite, "-wal"), 2);
}

}  // namespace
}  // namespace qstrr::storage
