# reasoner/: the engine that applies requests to the semantic model (and, with their issues, the
# RCC-8 algebra, the temporal monitor and coverage).
add_library(qstrr_reasoner STATIC knowledge_base.cc shape_solid.cc)
target_include_directories(qstrr_reasoner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_reasoner
  PUBLIC qstrr_ontology qstrr_geometry absl::synchronization
  PRIVATE absl::strings absl::str_format absl::flat_hash_map)
