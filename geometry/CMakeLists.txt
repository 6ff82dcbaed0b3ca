# geometry/: shapes, mesh I/O and validation, poses and motion, RCC-8 from geometry, semantic-net
# relations, mass properties, the spatial index. The only module that includes CGAL.
#
# Two targets so that most of the module compiles in seconds: qstrr_geometry_core has no CGAL;
# qstrr_geometry adds the few CGAL translation units (each 25-80 s and up to 2.5 GB to compile).
add_library(qstrr_geometry_core STATIC mesh.cc motion.cc pose.cc rcc8.cc triangle_distance.cc)
target_include_directories(qstrr_geometry_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_geometry_core
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings
  PRIVATE absl::str_format)

# Parts kept in their own lists while they are written side by side.
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_io.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/spatial.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/wkt.cmake OPTIONAL)

find_package(CGAL REQUIRED)
add_library(qstrr_geometry STATIC
  mesh_cgal.cc
  mesh_repair.cc
  mesh_union.cc
  pinched_prism.cc
  plan_regions.cc
  plane_detection.cc
  quickhull.cc
  relate.cc
  relate_convex.cc
  relate_corefine.cc
  relate_exact.cc
  relate_footprint.cc
  relate_tolerance.cc
  section.cc
  shapes.cc
  solid.cc
  visibility.cc)
target_include_directories(qstrr_geometry PUBLIC ${PROJECT_SOURCE_DIR})
# GCC 12 warns inside CGAL's self-intersection code (a false positive in its headers).
set_source_files_properties(mesh_cgal.cc mesh_union.cc plan_regions.cc relate_corefine.cc visibility.cc
                            PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
target_link_libraries(qstrr_geometry
  PUBLIC qstrr_geometry_core
  PRIVATE CGAL::CGAL absl::flat_hash_map absl::str_format)

qstrr_add_test(NAME geometry_pose_test SOURCES pose_test.cc motion_test.cc LIBS qstrr_geometry_core)
qstrr_add_test(NAME geometry_shapes_test SOURCES shapes_test.cc quickhull_test.cc LIBS qstrr_geometry)
qstrr_add_test(NAME geometry_mesh_repair_test SOURCES mesh_repair_test.cc LIBS qstrr_geometry)
qstrr_add_test(NAME geometry_relate_test SOURCES relate_test.cc LIBS qstrr_geometry)
qstrr_add_test(NAME geometry_visibility_test SOURCES visibility_test.cc LIBS qstrr_geometry)
qstrr_add_test(NAME geometry_section_test SOURCES section_test.cc plan_regions_test.cc
               LIBS qstrr_geometry)
