# Integration and end-to-end tests: a real qstrrd on loopback ports with real SQLite files,
# driven by the qstrr command-line client and the Python client (pytest, Debian's python3).

# A test of the knowledge base on a real SQLite file with the default ontology.
function(qstrr_add_kb_test name source)
  qstrr_add_test(NAME ${name} SOURCES ${source} LIBS ${ARGN} LABELS integration)
  target_compile_definitions(${name} PRIVATE QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
endfunction()

qstrr_add_kb_test(integration_knowledge_base_test knowledge_base_test.cc
                  qstrr_reasoner qstrr_storage)
qstrr_add_kb_test(integration_floor_coverage_test floor_coverage_test.cc qstrr_cctv qstrr_storage)
qstrr_add_kb_test(integration_occlusion_test occlusion_test.cc qstrr_reasoner qstrr_storage)
qstrr_add_kb_test(integration_monitor_checkpoint_test monitor_checkpoint_test.cc
                  qstrr_reasoner qstrr_storage)
qstrr_add_kb_test(integration_knowledge_base_fault_test knowledge_base_fault_test.cc
                  qstrr_reasoner qstrr_storage_testing)

if(QSTRR_BUILD_CLIENTS)
  add_test(NAME e2e_pytest
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/e2e)
  set_tests_properties(e2e_pytest PROPERTIES
    LABELS "integration"
    TIMEOUT 900
    ENVIRONMENT "QSTRR_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/geometry_tests.cmake OPTIONAL)
