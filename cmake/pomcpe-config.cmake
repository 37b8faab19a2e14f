# find_package(pomcpe 3 CONFIG [COMPONENTS client]): the pomcpe SDK as
# `cmake --install` laid it out under a prefix. Gives the imported target
# pomcpe::model (the headers pomcpe/model.h, pomcpe/random.h,
# pomcpe/plugin.h and the Abseil libraries they use), the function
# pomcpe_add_domain_plugin(NAME SOURCES...), and with the component client
# the target pomcpe::client.
include(CMakeFindDependencyMacro)
find_dependency(absl CONFIG)
get_filename_component(_pomcpe_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
if(NOT TARGET pomcpe::model)
  add_library(pomcpe::model INTERFACE IMPORTED)
  set_target_properties(pomcpe::model PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_pomcpe_prefix}/include"
    INTERFACE_LINK_LIBRARIES "absl::status;absl::statusor;absl::strings"
    INTERFACE_COMPILE_FEATURES cxx_std_20)
endif()
set(pomcpe_BINARY_DIR "${_pomcpe_prefix}/bin")
include("${CMAKE_CURRENT_LIST_DIR}/pomcpe_plugin.cmake")
unset(_pomcpe_prefix)
# COMPONENTS client: pomcpe::client, the C++ client library of a remote
# agent (pomcpe/client/connection.h, pomcpe/client/session.h) and the
# generated stubs it speaks (pomcpe::proto), on Debian's gRPC and protobuf.
if("client" IN_LIST pomcpe_FIND_COMPONENTS)
  find_dependency(Protobuf)
  find_dependency(gRPC CONFIG)
  include("${CMAKE_CURRENT_LIST_DIR}/pomcpe-client-targets.cmake")
  set(pomcpe_client_FOUND TRUE)
endif()
