# pomcpe_add_domain_plugin(NAME SOURCES...): a domain plugin NAME.so built
# from SOURCES against pomcpe::model (include/pomcpe/plugin.h says what it
# must define), optimised (-O2) when the caller chose no build type. Only the entry point is exported: a plugin's own symbols
# stay its own, so two plugins never bind to each other's.
function(pomcpe_add_domain_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "pomcpe_add_domain_plugin(${name}) needs at least one source file")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE pomcpe::model)
  target_compile_features(${name} PRIVATE cxx_std_20)
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  # A build without a build type has no optimisation at all, and a model's
  # Step runs millions of times a second: optimise unless the caller chose
  # (CMAKE_BUILD_TYPE, or a multi-config generator's configuration).
  target_compile_options(${name} PRIVATE "$<$<STREQUAL:$<CONFIG>,>:-O2>")
  target_compile_definitions(${name} PRIVATE "$<$<STREQUAL:$<CONFIG>,>:NDEBUG>")
endfunction()
