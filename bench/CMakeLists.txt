# Benchmarks (Google Benchmark), run by hand: build/bin/<name>. Each reports the baseline it is
# compared with, measured in the same run.
add_executable(pose_ingest_bench pose_ingest_bench.cc)
target_link_libraries(pose_ingest_bench PRIVATE qstrr_server SQLite::SQLite3 benchmark::benchmark)

add_executable(relate_bench relate_bench.cc)
target_link_libraries(relate_bench PRIVATE qstrr_geometry benchmark::benchmark)

add_executable(closure_bench closure_bench.cc)
target_link_libraries(closure_bench PRIVATE qstrr_reasoner qstrr_geometry benchmark::benchmark)

add_executable(monitor_bench monitor_bench.cc)
target_link_libraries(monitor_bench PRIVATE qstrr_reasoner qstrr_geometry benchmark::benchmark)
target_compile_definitions(monitor_bench PRIVATE QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")  # reasoner/test_ontology.h

add_executable(ingest_bench ingest_bench.cc)
target_link_libraries(ingest_bench PRIVATE qstrr_server qstrr_ingest qstrr_geometry ZLIB::ZLIB
                      benchmark::benchmark)

add_executable(restart_bench restart_bench.cc)
target_link_libraries(restart_bench PRIVATE qstrr_server benchmark::benchmark)

add_executable(building_scale_bench building_scale_bench.cc)
target_link_libraries(building_scale_bench PRIVATE qstrr_server benchmark::benchmark)

add_executable(watch_bench watch_bench.cc)
target_link_libraries(watch_bench PRIVATE qstrr_server benchmark::benchmark)

add_executable(correction_latency_bench correction_latency_bench.cc)
target_link_libraries(correction_latency_bench PRIVATE qstrr_server benchmark::benchmark)

# A soak (a time series over a simulated hour, not one figure): a plain program.
add_executable(soak_bench soak_bench.cc)
target_link_libraries(soak_bench PRIVATE qstrr_server)

add_executable(ifc_import_bench ifc_import_bench.cc)
target_link_libraries(ifc_import_bench PRIVATE qstrr_server qstrr_cli qstrr_bim_import
                                               benchmark::benchmark)

add_executable(visibility_bench visibility_bench.cc)
target_link_libraries(visibility_bench PRIVATE qstrr_geometry benchmark::benchmark)

add_executable(floor_coverage_bench floor_coverage_bench.cc)
target_link_libraries(floor_coverage_bench PRIVATE qstrr_server benchmark::benchmark)
