# The commit the binaries were built from, refreshed at every build.
set(BUILD_COMMIT_CC ${CMAKE_BINARY_DIR}/generated/build_commit.cc)
add_custom_target(pomcpe_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${BUILD_COMMIT_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${BUILD_COMMIT_CC}
  COMMENT "" VERBATIM)
add_library(pomcpe_provenance provenance.cc ${BUILD_COMMIT_CC})
add_dependencies(pomcpe_provenance pomcpe_build_commit)
target_include_directories(pomcpe_provenance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pomcpe_provenance PUBLIC absl::time)
