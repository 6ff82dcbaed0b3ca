# ontology/: the model (concepts, relation types, axioms, event types, hierarchies), the instance
# base types, the ontology file format and the default ontology, and the store interface.
add_library(qstrr_ontology STATIC
  hierarchy.cc
  instance.h
  limits.cc
  limits.h
  ontology.cc
  ontology_format.cc
  store.h
  time.cc
  types.cc
  validate.cc)
target_include_directories(qstrr_ontology PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_ontology
  PUBLIC absl::status absl::statusor absl::strings absl::flat_hash_map absl::time
  PRIVATE Boost::headers absl::str_format)

# The default spatial-design ontology, loaded by qstrrd at start-up.
set(QSTRR_DEFAULT_ONTOLOGY ${CMAKE_CURRENT_SOURCE_DIR}/default.qont CACHE INTERNAL "")

qstrr_add_test(NAME ontology_hierarchy_test SOURCES hierarchy_test.cc LIBS qstrr_ontology)
qstrr_add_test(NAME ontology_test SOURCES ontology_test.cc LIBS qstrr_ontology)
qstrr_add_test(NAME ontology_format_test SOURCES ontology_format_test.cc LIBS qstrr_ontology)
qstrr_add_test(NAME ontology_limits_test SOURCES limits_test.cc LIBS qstrr_ontology)
qstrr_add_test(NAME ontology_validate_test SOURCES validate_test.cc LIBS qstrr_ontology)
qstrr_add_test(NAME ontology_time_test SOURCES time_test.cc LIBS qstrr_ontology)
if(TARGET ontology_format_test)
  # The test loads the default ontology from the source tree.
  target_compile_definitions(ontology_format_test
    PRIVATE QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
endif()
