# reasoner/cctv/: the CCTV evaluation (coverage of a moving subject by range spaces, blind
# spots), a module beside the engine that reads the knowledge base through its public interface.
add_library(qstrr_cctv STATIC coverage.cc dori.cc evaluation.cc floor_coverage.cc placement.cc)
target_include_directories(qstrr_cctv PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_cctv
  PUBLIC qstrr_reasoner qstrr_geometry
  PRIVATE absl::strings)

qstrr_add_test(NAME reasoner_cctv_coverage_test SOURCES coverage_test.cc dori_test.cc
  LIBS qstrr_cctv)
