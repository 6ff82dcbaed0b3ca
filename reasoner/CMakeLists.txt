# reasoner/: the engine that applies requests to the semantic model (the knowledge base, the
# temporal monitor and event derivation, scenes and spatial queries), with two modules of its
# own: algebra/ (the RCC-8 algebra, constraint networks, axioms) below it, and cctv/ (the CCTV
# evaluation) above it, using its public interface.
add_subdirectory(algebra)

add_library(qstrr_reasoner STATIC knowledge_base.cc
  knowledge_base_history.cc knowledge_base_load.cc knowledge_base_monitor.cc knowledge_base_motion.cc
  knowledge_base_occlusion.cc occlusion.cc
  event_hub.cc events.cc monitor.cc monitor_checkpoint.cc transitions.cc
  scene.cc spatial_reasoner.cc shape_solid.cc)
target_include_directories(qstrr_reasoner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_reasoner
  PUBLIC qstrr_algebra qstrr_ontology qstrr_geometry absl::synchronization
  PRIVATE Boost::headers absl::strings absl::str_format absl::flat_hash_map)

qstrr_add_test(NAME reasoner_event_hub_test SOURCES event_hub_test.cc LIBS qstrr_reasoner)
# Tests that read the default ontology file (reasoner/test_ontology.h).
foreach(name transitions monitor)
  qstrr_add_test(NAME reasoner_${name}_test SOURCES ${name}_test.cc LIBS qstrr_reasoner)
  if(QSTRR_BUILD_TESTS)
    target_compile_definitions(reasoner_${name}_test
      PRIVATE QSTRR_DEFAULT_ONTOLOGY="${QSTRR_DEFAULT_ONTOLOGY}")
  endif()
endforeach()

add_subdirectory(cctv)
