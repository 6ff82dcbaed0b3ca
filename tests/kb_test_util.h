// What the knowledge-base integration tests share: a fresh folder per test, and a knowledge base
// on a SQLite file there with the default ontology (QSTRR_DEFAULT_ONTOLOGY, set by the target).
#ifndef QSTRR_TESTS_KB_TEST_UTIL_H_
#define QSTRR_TESTS_KB_TEST_UTIL_H_

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "gtest/gtest.h"
#include "ontology/ontology_format.h"
#include "reasoner/knowledge_base.h"
#include "storage/sqlite_store.h"

namespace qstrr::testing_util {

// An empty folder under the temporary directory named after `prefix`, the process and the test
// running.
inline std::filesystem::path FreshTestDir(const std::string& prefix) {
  auto dir = std::filesystem::temp_directory_path() /
             (prefix + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Opens (again) the knowledge base on `dir`/kb.db: *kb and *store are replaced, the old ones
// closed first. Fails the test when it cannot.
inline void OpenTestKb(const std::filesystem::path& dir, reasoner::KnowledgeBaseOptions options,
                       std::unique_ptr<storage::SqliteStore>* store,
                       std::unique_ptr<reasoner::KnowledgeBase>* kb) {
  kb->reset();
  store->reset();
  auto opened = storage::SqliteStore::Open((dir / "kb.db").string());
  ASSERT_TRUE(opened.ok()) << opened.status();
  *store = *std::move(opened);
  auto defs = ontology::ReadOntologyFile(QSTRR_DEFAULT_ONTOLOGY);
  ASSERT_TRUE(defs.ok()) << defs.status();
  auto made = reasoner::KnowledgeBase::Open(*std::move(defs), store->get(), std::move(options));
  ASSERT_TRUE(made.ok()) << made.status();
  *kb = *std::move(made);
}

// Creates the entity `id` of `concept_name` with `shape`, valid from `from`. Fails the test
// when refused.
inline void CreateTestEntity(reasoner::KnowledgeBase* kb, const std::string& id,
                             const std::string& concept_name, ontology::Shape shape,
                             ontology::TimeNs from) {
  ontology::Entity e;
  e.id = id;
  e.concept_name = concept_name;
  e.shape = std::move(shape);
  auto v = kb->CreateEntity(std::move(e), from);
  ASSERT_TRUE(v.ok()) << v.status();
}

}  // namespace qstrr::testing_util

#endif  // QSTRR_TESTS_KB_TEST_UTIL_H_
