# clients/python: the Python client. At build time this generates the Python modules of the API
# (proto/qstrr/v1/*.proto) and of the standard gRPC health and reflection services, and copies the
# wrapper package next to them, so that PYTHONPATH=${CMAKE_BINARY_DIR}/python gives the complete
# `qstrr` package:
#
#   qstrr/            the wrapper (clients/python/qstrr/*.py)
#   qstrr/v1/         messages and stubs of package qstrr.v1 (entity_pb2, entity_pb2_grpc, ...)
#   qstrr/_std/       grpc.health.v1 and grpc.reflection.v1alpha (python3-grpcio ships neither)
#
# The standard protos are generated from copies under qstrr/_std/ rather than from their own
# grpc/... paths: modules named grpc.health... would shadow the real `grpc` package. Their proto
# packages (and so their service names on the wire) are unchanged.

find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(QSTRR_GRPC_PROTO_DIR /usr/share/grpc-proto CACHE PATH
    "Where the grpc-proto package keeps grpc/health/v1/health.proto and friends")

set(py_out ${CMAKE_BINARY_DIR}/python)
set(std_src ${CMAKE_CURRENT_BINARY_DIR}/std_protos)
set(outputs)

# Our API: qstrr/v1/<name>.proto -> qstrr/v1/<name>_pb2.py and <name>_pb2_grpc.py.
set(api_protos)
foreach(name ${QSTRR_PROTOS})
  list(APPEND api_protos ${QSTRR_PROTO_DIR}/qstrr/v1/${name}.proto)
  list(APPEND outputs ${py_out}/qstrr/v1/${name}_pb2.py ${py_out}/qstrr/v1/${name}_pb2_grpc.py)
endforeach()
add_custom_command(
  OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${py_out}
  COMMAND protobuf::protoc -I${QSTRR_PROTO_DIR}
          --python_out=${py_out} --grpc_out=${py_out}
          --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN} ${api_protos}
  DEPENDS ${api_protos}
  COMMENT "protoc (Python) qstrr/v1/*.proto")

# The standard services, renamed into qstrr/_std/.
set(std_outputs)
foreach(pair "health/v1/health.proto=health" "reflection/v1alpha/reflection.proto=reflection_v1alpha")
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 src)
  list(GET pair 1 base)
  set(rel grpc/${src})
  set(src ${QSTRR_GRPC_PROTO_DIR}/${rel})
  set(copy ${std_src}/qstrr/_std/${base}.proto)
  add_custom_command(
    OUTPUT ${py_out}/qstrr/_std/${base}_pb2.py ${py_out}/qstrr/_std/${base}_pb2_grpc.py
    COMMAND ${CMAKE_COMMAND} -E make_directory ${std_src}/qstrr/_std ${py_out}
    COMMAND ${CMAKE_COMMAND} -E copy ${src} ${copy}
    COMMAND protobuf::protoc -I${std_src}
            --python_out=${py_out} --grpc_out=${py_out}
            --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN} ${copy}
    DEPENDS ${src}
    COMMENT "protoc (Python) ${rel} as qstrr/_std/${base}.proto")
  list(APPEND std_outputs ${py_out}/qstrr/_std/${base}_pb2.py
       ${py_out}/qstrr/_std/${base}_pb2_grpc.py)
endforeach()

# The wrapper's sources, copied as they are; __init__.py files for the generated subpackages.
file(GLOB wrapper_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/qstrr/*.py)
set(wrapper_outputs)
foreach(src ${wrapper_srcs})
  get_filename_component(fname ${src} NAME)
  add_custom_command(
    OUTPUT ${py_out}/qstrr/${fname}
    COMMAND ${CMAKE_COMMAND} -E copy ${src} ${py_out}/qstrr/${fname}
    DEPENDS ${src}
    COMMENT "Python client: qstrr/${fname}")
  list(APPEND wrapper_outputs ${py_out}/qstrr/${fname})
endforeach()
set(init_src ${CMAKE_CURRENT_SOURCE_DIR}/generated_init.py)
foreach(pkg v1 _std)
  add_custom_command(
    OUTPUT ${py_out}/qstrr/${pkg}/__init__.py
    COMMAND ${CMAKE_COMMAND} -E make_directory ${py_out}/qstrr/${pkg}
    COMMAND ${CMAKE_COMMAND} -E copy ${init_src} ${py_out}/qstrr/${pkg}/__init__.py
    DEPENDS ${init_src}
    COMMENT "Python client: qstrr/${pkg}/__init__.py")
  list(APPEND wrapper_outputs ${py_out}/qstrr/${pkg}/__init__.py)
endforeach()

add_custom_target(qstrr_python ALL
  DEPENDS ${outputs} ${std_outputs} ${wrapper_outputs}
  SOURCES ${wrapper_srcs})
