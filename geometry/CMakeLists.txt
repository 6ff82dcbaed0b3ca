# geometry/: shapes, poses and motion, RCC-8 from geometry, the spatial index. The only module
# that includes CGAL (in a few .cc files; none yet).
add_library(qstrr_geometry STATIC pose.cc)
target_include_directories(qstrr_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_geometry PUBLIC Eigen3::Eigen)

qstrr_add_test(NAME geometry_pose_test SOURCES pose_test.cc LIBS qstrr_geometry)
