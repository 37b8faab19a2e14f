# libFuzzer targets, built only with -DPOMCPE_FUZZ=ON and clang (scripts/fuzz).
# Each gets a CTest test that runs a bounded number of inputs from the seed
# corpus (every .pomdp file of the project), so a crash found once stays found.
set(POMCPE_FUZZ_RUNS 100000 CACHE STRING "inputs each fuzz test runs under CTest")

add_executable(pomdp_parser_fuzzer pomdp_parser_fuzzer.cc)
target_link_libraries(pomdp_parser_fuzzer PRIVATE pomcpe_pomdp_file)
target_link_options(pomdp_parser_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)

add_test(NAME Fuzz.PomdpParserSurvivesBoundedRuns
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
    ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:pomdp_parser_fuzzer>
    ${POMCPE_FUZZ_RUNS} ${CMAKE_CURRENT_SOURCE_DIR}/pomdp.dict
    ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/tests/data/pomdp
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/pomdp_parser)
set_tests_properties(Fuzz.PomdpParserSurvivesBoundedRuns PROPERTIES TIMEOUT 900)
