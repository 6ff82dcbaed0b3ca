# bim/: reading IFC (IFC++) into entities, shapes and relations; runs outside qstrrd (DESIGN.md).
#
# Debian's libifcplusplus-dev ships no CMake or pkg-config file: headers in /usr/include/ifcpp and
# /usr/include/carve, libraries in /usr/lib/ifcplusplus. IFC++ and Carve stay in the .cc files;
# ifc_geometry.cc (IFC++'s GeometryConverter, header-only) is the one slow translation unit.
find_path(IFCPP_INCLUDE_DIR ifcpp/model/BuildingModel.h REQUIRED)
find_library(IFCPP_LIBRARY IfcPlusPlus PATH_SUFFIXES ifcplusplus REQUIRED)
find_library(CARVE_LIBRARY carve PATH_SUFFIXES ifcplusplus REQUIRED)

add_library(qstrr_bim STATIC ifc_geometry.cc is_closed_manifold.cc read_ifc.cc step_text.cc)
target_include_directories(qstrr_bim PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(qstrr_bim SYSTEM PRIVATE ${IFCPP_INCLUDE_DIR})
# IFC++'s headers: deprecated std::wstring_convert, and warnings of their own under -Wall -Wextra.
target_compile_options(qstrr_bim PRIVATE -Wno-deprecated-declarations)
target_link_libraries(qstrr_bim
  PUBLIC qstrr_geometry_core absl::status absl::statusor
  PRIVATE ${IFCPP_LIBRARY} ${CARVE_LIBRARY} Boost::headers absl::strings absl::flat_hash_map)

# The house of the Karlsruhe Institute of Technology (ArchiCAD 14, IFC2X3), from Debian's
# assimp-testmodels (scripts/install-deps installs it).
find_file(QSTRR_FZK_HAUS AC14-FZK-Haus.ifc PATHS /usr/share/assimp/models/IFC NO_DEFAULT_PATH)

qstrr_add_test(NAME bim_read_ifc_test
               SOURCES read_ifc_test.cc step_text_test.cc
               LIBS qstrr_bim qstrr_geometry_core absl::strings)
if(TARGET bim_read_ifc_test)
  target_compile_definitions(bim_read_ifc_test PRIVATE
    QSTRR_FZK_HAUS="${QSTRR_FZK_HAUS}")
endif()

# IfcModel -> the entities and relations of a building (geometry's mesh checks: CGAL).
add_library(qstrr_bim_import STATIC import_plan.cc revision.cc)
target_include_directories(qstrr_bim_import PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_bim_import
  PUBLIC qstrr_bim qstrr_ontology absl::status absl::statusor
  PRIVATE qstrr_geometry absl::strings absl::flat_hash_map)

qstrr_add_test(NAME bim_import_plan_test SOURCES import_plan_test.cc revision_test.cc
               LIBS qstrr_bim_import qstrr_geometry absl::strings)
if(TARGET bim_import_plan_test)
  target_compile_definitions(bim_import_plan_test PRIVATE QSTRR_FZK_HAUS="${QSTRR_FZK_HAUS}")
endif()

add_executable(ifc_dump ifc_dump.cc)
target_link_libraries(ifc_dump PRIVATE qstrr_bim)
if(QSTRR_BUILD_TESTS)
  add_test(NAME bim_ifc_dump COMMAND ifc_dump ${QSTRR_FZK_HAUS})
  set_tests_properties(bim_ifc_dump PROPERTIES LABELS unit TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "IfcSpace +7 +closed +7.*92 space boundaries")
endif()
