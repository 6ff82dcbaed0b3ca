# The gRPC API (package qstrr.v1): C++ messages and stubs for server/, storage/ and clients/.
# clients/python generates the Python modules from the same files.

set(QSTRR_PROTOS common ontology shape entity pose relation reasoning event ingest CACHE INTERNAL "")
set(QSTRR_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
set(PROTO_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpp)
file(MAKE_DIRECTORY ${PROTO_CPP_DIR})
find_program(GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)

set(cpp_srcs)
foreach(name ${QSTRR_PROTOS})
  set(proto ${QSTRR_PROTO_DIR}/qstrr/v1/${name}.proto)
  set(base ${PROTO_CPP_DIR}/qstrr/v1/${name})
  add_custom_command(
    OUTPUT ${base}.pb.cc ${base}.pb.h ${base}.grpc.pb.cc ${base}.grpc.pb.h
    COMMAND protobuf::protoc -I${QSTRR_PROTO_DIR}
            --cpp_out=${PROTO_CPP_DIR} --grpc_out=${PROTO_CPP_DIR}
            --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN} ${proto}
    DEPENDS ${proto}
    COMMENT "protoc (C++) qstrr/v1/${name}.proto")
  list(APPEND cpp_srcs ${base}.pb.cc ${base}.grpc.pb.cc)
endforeach()

add_library(qstrr_proto STATIC ${cpp_srcs})
target_include_directories(qstrr_proto PUBLIC ${PROTO_CPP_DIR})
target_link_libraries(qstrr_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to warn about.
target_compile_options(qstrr_proto PRIVATE -w)
