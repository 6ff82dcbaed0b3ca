# qstrr: the command-line client (docs/cli.md). It talks to qstrrd only through the generated API,
# except for `qstrr relate` and `qstrr shape check` (geometry_commands.cc), which link the geometry
# library: the issue requires the RCC-8 relation of two mesh files to be scriptable without a
# server, so the client computes it (and mesh validation and mass properties) itself.

# Client stubs of grpc.health.v1 for `qstrr health`: libgrpc++ ships the service side only.
find_path(QSTRR_GRPC_PROTO_DIR grpc/health/v1/health.proto
          PATHS /usr/share/grpc-proto REQUIRED
          DOC "Directory holding grpc/health/v1/health.proto (Debian: grpc-proto)")
find_program(GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
set(health_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(health_base ${health_out}/grpc/health/v1/health)
file(MAKE_DIRECTORY ${health_out})
add_custom_command(
  OUTPUT ${health_base}.pb.cc ${health_base}.pb.h ${health_base}.grpc.pb.cc ${health_base}.grpc.pb.h
  COMMAND protobuf::protoc -I${QSTRR_GRPC_PROTO_DIR}
          --cpp_out=${health_out} --grpc_out=${health_out}
          --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN}
          ${QSTRR_GRPC_PROTO_DIR}/grpc/health/v1/health.proto
  DEPENDS ${QSTRR_GRPC_PROTO_DIR}/grpc/health/v1/health.proto
  COMMENT "protoc (C++) grpc/health/v1/health.proto")
add_library(qstrr_cli_health_proto STATIC ${health_base}.pb.cc ${health_base}.grpc.pb.cc)
target_include_directories(qstrr_cli_health_proto PUBLIC ${health_out})
target_link_libraries(qstrr_cli_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_compile_options(qstrr_cli_health_proto PRIVATE -w)

# Everything but main(), so that the parsers have unit tests.
add_library(qstrr_cli STATIC
  command.cc
  command.h
  command_line.cc
  command_line.h
  atomic_file.cc
  atomic_file.h
  entity_commands.cc
  entity_jsonl.cc
  entity_jsonl.h
  event_commands.cc
  export_command.cc
  export_scene.cc
  export_scene.h
  coverage_chart.cc
  floor_plan.cc
  coverage_command.cc
  scenario.cc
  scenario_command.cc
  geometry_commands.cc
  gltf_writer.cc
  gltf_writer.h
  json_object.cc
  json_object.h
  health_command.cc
  help.cc
  help.h
  import_command.cc
  map_commands.cc
  obj_writer.cc
  obj_writer.h
  ontology_commands.cc
  output.cc
  output.h
  point_cloud_io.cc
  point_cloud_io.h
  pose_commands.cc
  pose_csv.cc
  pose_csv.h
  reason_commands.cc
  reasoning_commands.cc
  relation_commands.cc
  shape_flags.cc
  shape_flags.h
  values.cc
  values.h)
target_include_directories(qstrr_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qstrr_cli
  PUBLIC qstrr_proto gRPC::grpc++ protobuf::libprotobuf absl::status absl::statusor
         absl::strings absl::time
  PRIVATE qstrr_cli_health_proto qstrr_convert qstrr_geometry qstrr_reasoner qstrr_bim_import absl::str_format
          Threads::Threads
          ZLIB::ZLIB)

add_executable(qstrr main.cc)
target_link_libraries(qstrr PRIVATE qstrr_cli absl::strings)

qstrr_add_test(NAME qstrr_cli_test
  SOURCES atomic_file_test.cc command_line_test.cc entity_jsonl_test.cc gltf_writer_test.cc
          obj_writer_test.cc output_test.cc point_cloud_io_test.cc shape_flags_test.cc
          values_test.cc
  LIBS qstrr_cli qstrr_geometry)
