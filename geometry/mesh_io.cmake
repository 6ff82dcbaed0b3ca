# Mesh files (OFF, OBJ, PLY) and mass properties: part of qstrr_geometry_core (no CGAL).
target_sources(qstrr_geometry_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_faces.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_ply.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_text.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/mass_properties.cc)

qstrr_add_test(NAME geometry_mesh_io_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_test.cc
  LIBS qstrr_geometry_core)
qstrr_add_test(NAME geometry_mass_properties_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mass_properties_test.cc
  LIBS qstrr_geometry_core)
