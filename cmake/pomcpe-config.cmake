# find_package(pomcpe CONFIG): the pomcpe SDK as `cmake --install` laid it
# out under a prefix. Gives the imported target pomcpe::model (the headers
# pomcpe/model.h, pomcpe/random.h, pomcpe/plugin.h and the Abseil libraries
# they use) and the function pomcpe_add_domain_plugin(NAME SOURCES...).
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
