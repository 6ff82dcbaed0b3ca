# Integration tests of geometry/: RCC-8 conformance of Relate on prisms (the csv sample of
# tests/data, random grid polygons, rigid motions).
qstrr_add_test(NAME rcc8_conformance_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rcc8_conformance_test.cc
  LIBS qstrr_geometry
  LABELS integration)
# The data lives in the repository (CI runs on a clean clone; see tests/data/README.md).
target_compile_definitions(rcc8_conformance_test PRIVATE
  QSTRR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The two csv pairs with hundreds of points take minutes on the general path: a second ctest
# entry runs them (label slow), the first everything else.
if(QSTRR_BUILD_TESTS)
  set_tests_properties(rcc8_conformance_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-CsvSlow/*")
  add_test(NAME rcc8_conformance_slow_test
           COMMAND rcc8_conformance_test --gtest_filter=CsvSlow/*)
  set_tests_properties(rcc8_conformance_slow_test PROPERTIES LABELS "slow" TIMEOUT 900)
endif()
