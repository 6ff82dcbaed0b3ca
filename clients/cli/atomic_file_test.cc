#include "clients/cli/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace qstrr::cli {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("atomic_file_test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  size_t Entries() { return std::distance(fs::directory_iterator(dir_), fs::directory_iterator()); }

  fs::path dir_;
};

TEST_F(AtomicFileTest, CommitReplacesTheTargetWhole) {
  const fs::path target = dir_ / "out.glb";
  std::ofstream(target) << "old";
  auto file = AtomicFile::Create(target.string());
  ASSERT_TRUE(file.ok()) << file.status();
  EXPECT_EQ(Read(target), "old");  // untouched until the commit
  EXPECT_EQ(Entries(), 2u);        // the target and the temporary file beside it
  ASSERT_TRUE(file->Commit("new contents").ok());
  EXPECT_EQ(Read(target), "new contents");
  EXPECT_EQ(Entries(), 1u);
}

TEST_F(AtomicFileTest, AFileNotCommittedLeavesNothing) {
  {
    auto file = AtomicFile::Create((dir_ / "out.glb").string());
    ASSERT_TRUE(file.ok());
  }
  EXPECT_EQ(Entries(), 0u);
}

TEST_F(AtomicFileTest, AnUnwritableTargetIsNamed) {
  const std::string missing = (dir_ / "no-such-folder" / "out.glb").string();
  auto file = AtomicFile::Create(missing);
  ASSERT_FALSE(file.ok());
  EXPECT_THAT(file.status().message(), testing::HasSubstr("cannot write " + missing + ": "));
  auto folder = AtomicFile::Create(dir_.string());
  ASSERT_FALSE(folder.ok());
  EXPECT_THAT(folder.status().message(), testing::HasSubstr("it is a folder"));
}

}  // namespace
}  // namespace qstrr::cli
