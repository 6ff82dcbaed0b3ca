# server/: one handler per RPC area, proto <-> domain conversion, status mapping, qstrrd.

# The default ontology, built into qstrrd (re-generated when the file changes).
file(READ ${QSTRR_DEFAULT_ONTOLOGY} QSTRR_DEFAULT_ONTOLOGY_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${QSTRR_DEFAULT_ONTOLOGY})
configure_file(default_ontology.cc.in ${CMAKE_CURRENT_BINARY_DIR}/default_ontology.cc @ONLY)

# Conversion between the proto messages and the domain types: also the command-line client's
# (qstrr import reads the stored building it revises), so a library of its own that needs
# nothing of qstrrd.
add_library(qstrr_convert STATIC convert.cc)
target_include_directories(qstrr_convert PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_convert PUBLIC qstrr_proto qstrr_ontology PRIVATE absl::strings)

add_library(qstrr_server STATIC
  call_priority.cc
  entity_service.cc
  event_service.cc
  ingest_service.cc
  ontology_service.cc
  pose_service.cc
  pose_stream.cc
  reasoning_service.cc
  relation_service.cc
  server.cc
  request_limits.cc
  request_limits.h
  status.cc
  watch_stream.cc
  work_queue.cc
  ${CMAKE_CURRENT_BINARY_DIR}/default_ontology.cc)
target_include_directories(qstrr_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_server
  PUBLIC qstrr_convert qstrr_proto qstrr_reasoner qstrr_cctv qstrr_ingest qstrr_storage qstrr_ontology absl::time
  PRIVATE gRPC::grpc++_reflection absl::strings OpenSSL::Crypto)

add_executable(qstrrd main.cc)
target_link_libraries(qstrrd PRIVATE qstrr_server absl::flags absl::flags_parse absl::flags_usage
                                     absl::flags_usage_internal absl::flags_config absl::strings)


qstrr_add_test(NAME server_request_limits_test SOURCES request_limits_test.cc LIBS qstrr_server)
qstrr_add_test(NAME server_pose_stream_test SOURCES pose_stream_test.cc LIBS qstrr_server)
qstrr_add_test(NAME server_status_test SOURCES status_test.cc LIBS qstrr_server)
qstrr_add_test(NAME server_work_queue_test SOURCES work_queue_test.cc LIBS qstrr_server)
