# Polygons from Well-Known Text: part of qstrr_geometry_core (no CGAL).
target_sources(qstrr_geometry_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/wkt.cc)

qstrr_add_test(NAME geometry_wkt_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/wkt_test.cc
  LIBS qstrr_geometry_core)
