// SqliteStore's secrets: the table store_secrets (schema.cc, migration 6 -> 7).
#include "absl/strings/str_cat.h"
#include "storage/sqlite_connection.h"
#include "storage/sqlite_store.h"

namespace qstrr::storage {

absl::StatusOr<std::string> SqliteStore::PageTokenKey() {
  std::string key;
  absl::Status s = Read([&](Connection& db) -> absl::Status {
    auto stmt = db.Prepare("SELECT value FROM store_secrets WHERE name = 'page_token_key'");
    if (!stmt.ok()) return stmt.status();
    auto row = (*stmt)->Step();
    if (!row.ok()) return row.status();
    if (*row) key = std::string((*stmt)->Blob(0));
    return absl::OkStatus();
  });
  if (!s.ok()) return s;
  if (key.size() != 32) {
    return absl::DataLossError(absl::StrCat("the store's page token key has ", key.size(),
                                            " bytes, not 32 (table store_secrets)"));
  }
  return key;
}

}  // namespace qstrr::storage
