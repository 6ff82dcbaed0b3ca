# ingest/: mapping-worker sessions, map and OPI ingestion, change detection, semantic map
# building (DESIGN.md).
add_library(qstrr_ingest STATIC change_detection.cc map_ingest.cc segment.cc)
target_include_directories(qstrr_ingest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_ingest
  PUBLIC qstrr_ontology qstrr_reasoner qstrr_geometry absl::status absl::statusor
         absl::synchronization absl::flat_hash_map
  PRIVATE ZLIB::ZLIB absl::strings absl::str_format)

qstrr_add_test(NAME ingest_map_ingest_test
               SOURCES map_ingest_test.cc change_detection_test.cc segment_test.cc
               LIBS qstrr_ingest qstrr_storage ZLIB::ZLIB)
