# Hostile clients (tests/hostile/README.md): real pomcpe-server processes
# met through the generated stubs, one executable per class of attack.
# TIMED tests measure a share of the cores or a wall-clock deadline: they run
# alone (RUN_SERIAL), since another test on the same two cores changes what
# they measure.
function(pomcpe_hostile_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "TIMED" "" "")
  set(serial FALSE)
  if(ARG_TIMED)
    set(serial TRUE)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE pomcpe_proto gRPC::grpc++ absl::strings
    GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE POMCPE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${name} pomcpe-server)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS hostile RUN_SERIAL ${serial})
endfunction()

pomcpe_hostile_test(hostile_memory_test memory_test.cc)
pomcpe_hostile_test(hostile_starvation_test TIMED starvation_test.cc)
pomcpe_hostile_test(hostile_deadline_test TIMED deadline_test.cc)
pomcpe_hostile_test(hostile_errors_test errors_test.cc)
pomcpe_hostile_test(hostile_crash_test crash_test.cc)
pomcpe_hostile_test(hostile_admission_test admission_test.cc)
