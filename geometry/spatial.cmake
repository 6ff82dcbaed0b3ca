# The spatial index (broad phase) and the semantic-net relations from geometry: part of
# qstrr_geometry_core (no CGAL). Boost.Geometry and the hash map stay behind the headers, hence
# PRIVATE.
target_sources(qstrr_geometry_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/spatial_index.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/semantic_relations.cc)
target_link_libraries(qstrr_geometry_core PRIVATE Boost::headers absl::flat_hash_map)

qstrr_add_test(NAME geometry_spatial_index_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/spatial_index_test.cc
  LIBS qstrr_geometry_core)
qstrr_add_test(NAME geometry_semantic_relations_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/semantic_relations_test.cc
  LIBS qstrr_geometry_core)

# build/bin/broad_phase_bench: Update + Candidates for one moved entity among 10,000, beside a
# brute-force scan in the same run.
if(QSTRR_BUILD_BENCH)
  # The top CMakeLists finds benchmark after add_subdirectory(geometry), and imported targets are
  # visible only in directories added after their find_package: look it up here too.
  find_package(benchmark REQUIRED)
  add_executable(broad_phase_bench ${PROJECT_SOURCE_DIR}/bench/broad_phase_bench.cc)
  target_link_libraries(broad_phase_bench PRIVATE qstrr_geometry_core benchmark::benchmark_main)
endif()
