# Hostile clients (tests/hostile/README.md): real pomcpe-server processes
# met through the generated stubs, one executable per class of attack.
function(pomcpe_hostile_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pomcpe_proto gRPC::grpc++ absl::strings
    GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE POMCPE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${name} pomcpe-server)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS hostile)
endfunction()

pomcpe_hostile_test(hostile_memory_test memory_test.cc)
pomcpe_hostile_test(hostile_starvation_test starvation_test.cc)
pomcpe_hostile_test(hostile_deadline_test deadline_test.cc)
pomcpe_hostile_test(hostile_errors_test errors_test.cc)
pomcpe_hostile_test(hostile_crash_test crash_test.cc)
