# clients/: the qstrr command-line client and the Python client (DESIGN.md). Clients use only the
# generated API, qstrr_proto.
add_subdirectory(cli)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
