# Integration tests of geometry/: RCC-8 conformance of Relate on prisms (the csv sample of
# tests/data, random grid polygons, rigid motions).
qstrr_add_test(NAME rcc8_conformance_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rcc8_conformance_test.cc
  LIBS qstrr_geometry
  LABELS integration)
# The data lives in the repository (CI runs on a clean clone; see tests/data/README.md).
target_compile_definitions(rcc8_conformance_test PRIVATE
  QSTRR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
