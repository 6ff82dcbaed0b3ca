# reasoner/: the engine that applies requests to the semantic model (and, with their issues, the
# RCC-8 algebra, the temporal monitor and coverage).
add_library(qstrr_reasoner STATIC axioms.cc constraint_network.cc knowledge_base.cc
  knowledge_base_history.cc knowledge_base_load.cc knowledge_base_monitor.cc knowledge_base_motion.cc rcc8_algebra.cc
  coverage.cc event_hub.cc events.cc monitor.cc monitor_checkpoint.cc transitions.cc
  scene.cc spatial_reasoner.cc
  network_closure.cc rcc8_horn.cc shape_solid.cc)
target_include_directories(qstrr_reasoner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_reasoner
  PUBLIC qstrr_ontology qstrr_geometry absl::synchronization
  PRIVATE Boost::headers absl::strings absl::str_format absl::flat_hash_map)

qstrr_add_test(NAME reasoner_event_hub_test SOURCES event_hub_test.cc LIBS qstrr_reasoner)
qstrr_add_test(NAME reasoner_constraint_network_test SOURCES constraint_network_test.cc
  LIBS qstrr_reasoner)
# Tests that read the default ontology file (reasoner/test_ontology.h).
foreach(name rcc8_algebra axioms transitions monitor)
  qstrr_add_test(NAME reasoner_${name}_test SOURCES ${name}_test.cc LIBS qstrr_reasoner)
  if(QSTRR_BUILD_TESTS)
    target_compile_definitions(reasoner_${name}_test
      PRIVATE QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
  endif()
endforeach()
