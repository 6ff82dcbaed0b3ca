# storage/: implementations of ontology::Store. SQLite, the embedded default, is the only one.
add_library(qstrr_storage STATIC
  codec.cc
  env.cc
  schema.cc
  sqlite_connection.cc
  sqlite_entities.cc
  sqlite_events.cc
  sqlite_ingest.cc
  sqlite_poses.cc
  sqlite_relations.cc
  sqlite_secrets.cc
  sqlite_store.cc
  sqlite_vfs.cc)
target_include_directories(qstrr_storage PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_storage
  PUBLIC qstrr_ontology absl::synchronization
  PRIVATE SQLite::SQLite3 ZLIB::ZLIB absl::strings absl::flat_hash_map)

# The fault-injecting Env, for tests of what uses the store.
add_library(qstrr_storage_testing STATIC fault_env.cc)
target_link_libraries(qstrr_storage_testing PUBLIC qstrr_storage PRIVATE absl::strings)

qstrr_add_test(NAME storage_sqlite_store_test SOURCES sqlite_store_test.cc
               LIBS qstrr_storage SQLite::SQLite3)
qstrr_add_test(NAME storage_codec_test SOURCES codec_test.cc LIBS qstrr_storage)
qstrr_add_test(NAME storage_fault_env_test SOURCES fault_env_test.cc LIBS qstrr_storage_testing)
qstrr_add_test(NAME storage_sqlite_store_fault_test SOURCES sqlite_store_fault_test.cc
               LIBS qstrr_storage_testing SQLite::SQLite3 ZLIB::ZLIB)
