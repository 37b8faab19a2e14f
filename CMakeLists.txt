cmake_minimum_required(VERSION 3.25)
# The SDK's version: find_package(pomcpe 3 CONFIG) takes any 3.x (the
# installed pomcpe-config-version.cmake says so); the plugin ABI has its own
# number (include/pomcpe/plugin.h).
project(pomcpe VERSION 3.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# RelWithDebInfo's default -O2 keeps asserts off (NDEBUG); the planner's hot
# loop is what the experiments measure, so keep optimisation on.
add_compile_options(-Wall -Wextra)
# The lock annotations (port/mutex.h: every guarded field ABSL_GUARDED_BY)
# are checked wherever the compiler can check them: a Clang build fails on a
# field touched without its lock. The fuzz build (scripts/fuzz, in CI) is
# one; tests/thread_safety proves the check is on.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-Wthread-safety -Werror=thread-safety)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# compile_commands.json: tests/thread_safety/check.py runs Clang's lock
# analysis with the build's own flags.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Fuzzing build (scripts/fuzz): clang, every library instrumented for coverage
# and ASan/UBSan, and only what the fuzz targets need (no tests).
option(POMCPE_FUZZ "build the libFuzzer targets only (needs clang)" OFF)
# The planner's root-parallel search uses std::thread.
find_package(Threads REQUIRED)
if(POMCPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "POMCPE_FUZZ needs clang: CXX=clang++ cmake -DPOMCPE_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  find_package(absl CONFIG REQUIRED)
  add_library(pomcpe_model INTERFACE)
  target_include_directories(pomcpe_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pomcpe_model INTERFACE absl::status absl::statusor absl::strings)
  add_subdirectory(domains)
  add_subdirectory(planner)
  # The service target fuzzes the server as built: its generated code, its
  # stores and handlers are instrumented too.
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  include(cmake/proto_library.cmake)
  proto_library(pomcpe_proto GRPC IMPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/proto
    PROTOS pomcpe/v1/summary.proto pomcpe/v1/planner_service.proto
    pomcpe/v1/session_record.proto)
  add_subdirectory(store)
  add_subdirectory(view)
  add_subdirectory(server)
  enable_testing()
  add_subdirectory(tests/fuzz)
  add_subdirectory(tests/thread_safety)
  return()
endif()

# Everything comes from Debian 12 packages (see scripts/setup). Protobuf has no
# CMake config on Debian, so this is CMake's FindProtobuf module.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)

include(cmake/proto_library.cmake)

# All generated code lives in this one library, so it is compiled once.
proto_library(pomcpe_proto GRPC IMPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/proto
  PROTOS pomcpe/v1/summary.proto pomcpe/v1/planner_service.proto
  pomcpe/v1/session_record.proto)
# .proto files from Debian's grpc-proto package (health, reflection), for clients.
set(GRPC_PROTO_DIR /usr/share/grpc-proto CACHE PATH "where grpc-proto installed its .proto files")
proto_library(grpc_health_proto GRPC IMPORT_DIR ${GRPC_PROTO_DIR}
  PROTOS grpc/health/v1/health.proto)

# The SDK (include/pomcpe/): the generative-model interface the planner, the
# domains and domain plugins share, and the plugin ABI. The source root is on
# the in-tree include path too, for the project's own directories; an
# installed SDK has include/ alone (cmake/pomcpe-config.cmake).
add_library(pomcpe_model INTERFACE)
target_include_directories(pomcpe_model INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pomcpe_model INTERFACE absl::status absl::statusor absl::strings)
add_library(pomcpe::model ALIAS pomcpe_model)
include(cmake/pomcpe_plugin.cmake)

add_subdirectory(port)
add_subdirectory(domains)
add_subdirectory(planner)
add_subdirectory(view)
add_subdirectory(experiment)
add_subdirectory(bench)
add_subdirectory(store)
add_subdirectory(server)
add_subdirectory(client)

# The example plugins, built in the tree as they are out of it (their
# CMakeLists use find_package(pomcpe) only when pomcpe::model is missing).
add_subdirectory(examples/plugins/tag)
add_subdirectory(examples/plugins/laser_tag)
add_subdirectory(examples/plugins/light_dark)
add_subdirectory(examples/plugins/sub_hunt)

# `cmake --install build --prefix P`: the binaries, the SDK headers and the
# CMake package (find_package(pomcpe CONFIG) -> pomcpe::model,
# pomcpe_add_domain_plugin).
install(TARGETS pomcpe pomcpe-server pomcpe-experiment pomcpe-load pomcpe-bench
  RUNTIME DESTINATION bin)
install(FILES include/pomcpe/model.h include/pomcpe/random.h include/pomcpe/plugin.h
  DESTINATION include/pomcpe)
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pomcpe-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES cmake/pomcpe-config.cmake cmake/pomcpe_plugin.cmake
  ${CMAKE_BINARY_DIR}/pomcpe-config-version.cmake
  DESTINATION lib/cmake/pomcpe)
# What a newcomer is pointed at, beside the SDK: the example plugins' sources
# (each a CMake project that builds against this prefix) and the classic
# .pomdp models with their sources and reference values.
install(DIRECTORY examples/plugins/tag examples/plugins/laser_tag examples/plugins/light_dark
  examples/plugins/sub_hunt
  DESTINATION share/pomcpe/examples/plugins)
install(DIRECTORY models/ DESTINATION share/pomcpe/models)

enable_testing()
add_subdirectory(tests)
