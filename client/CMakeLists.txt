# What C++ clients share (include/pomcpe/client/: the connection and a
# session's calls): the CLI, pomcpe-load, the tests, and a remote agent,
# to which cmake --install gives it as pomcpe::client with the generated
# stubs as pomcpe::proto (find_package(pomcpe 3 CONFIG COMPONENTS client)).
add_library(pomcpe_client connection.cc session.cc)
target_include_directories(pomcpe_client PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(pomcpe_client PUBLIC pomcpe_proto gRPC::grpc++ absl::statusor absl::time
  absl::strings)
set_target_properties(pomcpe_client PROPERTIES EXPORT_NAME client)
set_target_properties(pomcpe_proto PROPERTIES EXPORT_NAME proto)
install(TARGETS pomcpe_client pomcpe_proto EXPORT pomcpe-client ARCHIVE DESTINATION lib)
install(EXPORT pomcpe-client NAMESPACE pomcpe:: DESTINATION lib/cmake/pomcpe
  FILE pomcpe-client-targets.cmake)
install(FILES ${PROJECT_SOURCE_DIR}/include/pomcpe/client/connection.h
  ${PROJECT_SOURCE_DIR}/include/pomcpe/client/session.h DESTINATION include/pomcpe/client)
install(DIRECTORY ${PROTO_GEN_DIR}/pomcpe/v1 DESTINATION include/pomcpe
  FILES_MATCHING PATTERN "*.pb.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/agents/cpp
  DESTINATION share/pomcpe/examples/agents)

add_library(pomcpe_remote_planner remote_planner.cc)
target_link_libraries(pomcpe_remote_planner PUBLIC pomcpe_client pomcpe_experiment)

add_executable(pomcpe cli_main.cc)
target_link_libraries(pomcpe PRIVATE pomcpe_client pomcpe_remote_planner pomcpe_view pomcpe_run_flags pomcpe_planner_config grpc_health_proto
  gRPC::grpc++ absl::flags absl::flags_parse absl::flags_usage)

# Python stubs, generated at build time with Debian's protoc and gRPC Python
# plugin into build/python (nothing from outside Debian). grpc-proto's
# health/reflection protos are remapped to grpc_health / grpc_reflection, the
# module names upstream's packages use, so they do not shadow grpcio's `grpc`.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(PY_OUT ${CMAKE_BINARY_DIR}/python)
set(PY_PROTO_OUTPUTS
  ${PY_OUT}/pomcpe/v1/planner_service_pb2.py ${PY_OUT}/pomcpe/v1/planner_service_pb2_grpc.py
  ${PY_OUT}/pomcpe/v1/summary_pb2.py
  ${PY_OUT}/grpc_health/v1/health_pb2.py ${PY_OUT}/grpc_health/v1/health_pb2_grpc.py
  ${PY_OUT}/grpc_reflection/v1alpha/reflection_pb2.py
  ${PY_OUT}/grpc_reflection/v1alpha/reflection_pb2_grpc.py)
add_custom_command(
  OUTPUT ${PY_PROTO_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PY_OUT}
  COMMAND protobuf::protoc -I ${PROJECT_SOURCE_DIR}/proto
          -Igrpc_health/v1=${GRPC_PROTO_DIR}/grpc/health/v1
          -Igrpc_reflection/v1alpha=${GRPC_PROTO_DIR}/grpc/reflection/v1alpha
          --python_out=${PY_OUT} --pyi_out=${PY_OUT} --grpc_out=${PY_OUT}
          --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN}
          pomcpe/v1/planner_service.proto pomcpe/v1/summary.proto
          grpc_health/v1/health.proto grpc_reflection/v1alpha/reflection.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/pomcpe/v1/planner_service.proto
          ${PROJECT_SOURCE_DIR}/proto/pomcpe/v1/summary.proto
  COMMENT "protoc (python) pomcpe/v1"
  VERBATIM)
# The package `pomcpe` is assembled in build/python: the client
# (client/python/pomcpe/) beside the stubs generated into pomcpe/v1/, so that
# build/python on sys.path, or the installed copy, is the whole package.
set(PY_PACKAGE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/python/pomcpe/__init__.py
  ${CMAKE_CURRENT_SOURCE_DIR}/python/pomcpe/client.py)
set(PY_PACKAGE_OUTPUTS ${PY_OUT}/pomcpe/__init__.py ${PY_OUT}/pomcpe/client.py
  ${PY_OUT}/pomcpe/v1/__init__.py ${PY_OUT}/pyproject.toml)
add_custom_command(
  OUTPUT ${PY_PACKAGE_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PY_OUT}/pomcpe
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PY_PACKAGE_SOURCES} ${PY_OUT}/pomcpe/
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PY_OUT}/pomcpe/v1
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/python/pomcpe/v1/__init__.py
          ${PY_OUT}/pomcpe/v1/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/python/pyproject.toml
          ${PY_OUT}/pyproject.toml
  DEPENDS ${PY_PACKAGE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/python/pomcpe/v1/__init__.py
          ${CMAKE_CURRENT_SOURCE_DIR}/python/pyproject.toml
  COMMENT "python package pomcpe"
  VERBATIM)
add_custom_target(pomcpe_python ALL DEPENDS ${PY_PROTO_OUTPUTS} ${PY_PACKAGE_OUTPUTS})
# The wheel, on request (PEP 517's build_wheel hook of setuptools, called
# directly: no pip, nothing downloaded).
add_custom_target(pomcpe_python_wheel
  COMMAND /usr/bin/python3 -c
          "from setuptools import build_meta; print(build_meta.build_wheel('dist'))"
  WORKING_DIRECTORY ${PY_OUT}
  DEPENDS pomcpe_python
  COMMENT "python wheel pomcpe"
  VERBATIM)
# Installed where Debian's /usr/bin/python3 looks under a prefix: on its
# path as it is for the prefix /usr/local; under another prefix, PYTHONPATH
# names PREFIX/lib/python3.X/dist-packages.
execute_process(
  COMMAND /usr/bin/python3 -c "import sys; print('lib/python%d.%d/dist-packages' % sys.version_info[:2])"
  OUTPUT_VARIABLE POMCPE_PYTHON_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
install(DIRECTORY ${PY_OUT}/pomcpe DESTINATION ${POMCPE_PYTHON_DIR}
  FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi")
install(PROGRAMS python/examples/agent.py python/examples/light_dark_agent.py
  DESTINATION share/pomcpe/examples/python)
