# Integration and end-to-end tests: a real qstrrd on loopback ports with real SQLite files,
# driven by the qstrr command-line client and the Python client (pytest, Debian's python3).

qstrr_add_test(NAME integration_knowledge_base_test SOURCES knowledge_base_test.cc
               LIBS qstrr_reasoner qstrr_storage LABELS integration)
target_compile_definitions(integration_knowledge_base_test PRIVATE
  QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
qstrr_add_test(NAME integration_floor_coverage_test SOURCES floor_coverage_test.cc
               LIBS qstrr_cctv qstrr_storage LABELS integration)
target_compile_definitions(integration_floor_coverage_test PRIVATE
  QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
qstrr_add_test(NAME integration_occlusion_test SOURCES occlusion_test.cc
               LIBS qstrr_reasoner qstrr_storage LABELS integration)
target_compile_definitions(integration_occlusion_test PRIVATE
  QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
qstrr_add_test(NAME integration_monitor_checkpoint_test SOURCES monitor_checkpoint_test.cc
               LIBS qstrr_reasoner qstrr_storage LABELS integration)
target_compile_definitions(integration_monitor_checkpoint_test PRIVATE
  QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
qstrr_add_test(NAME integration_knowledge_base_fault_test SOURCES knowledge_base_fault_test.cc
               LIBS qstrr_reasoner qstrr_storage_testing LABELS integration)
target_compile_definitions(integration_knowledge_base_fault_test PRIVATE
  QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")

if(QSTRR_BUILD_CLIENTS)
  add_test(NAME e2e_pytest
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
  set_tests_properties(e2e_pytest PROPERTIES
    LABELS "integration"
    TIMEOUT 900
    ENVIRONMENT "QSTRR_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/geometry_tests.cmake OPTIONAL)
