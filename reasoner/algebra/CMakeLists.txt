# reasoner/algebra/: the RCC-8 algebra (converses, composition, path consistency, the Horn
# fragment), constraint networks, and the axioms of the other relations. Pure: no knowledge base,
# no geometry beyond the Rcc8 enumeration.
add_library(qstrr_algebra STATIC rcc8_algebra.cc network_closure.cc rcc8_horn.cc
  constraint_network.cc axioms.cc)
target_include_directories(qstrr_algebra PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_algebra
  PUBLIC qstrr_ontology qstrr_geometry_core absl::status absl::statusor
  PRIVATE Boost::headers absl::strings absl::flat_hash_map absl::flat_hash_set)

qstrr_add_test(NAME reasoner_constraint_network_test SOURCES constraint_network_test.cc
  LIBS qstrr_algebra)
# Tests that read the default ontology file (reasoner/test_ontology.h).
foreach(name rcc8_algebra axioms)
  # The composition table is checked against geometry (relate) too.
  qstrr_add_test(NAME reasoner_${name}_test SOURCES ${name}_test.cc LIBS qstrr_algebra qstrr_geometry)
  if(QSTRR_BUILD_TESTS)
    target_compile_definitions(reasoner_${name}_test
      PRIVATE QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
  endif()
endforeach()
