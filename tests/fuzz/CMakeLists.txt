# libFuzzer targets, built only with -DPOMCPE_FUZZ=ON and clang (scripts/fuzz).
# Each gets a CTest test that runs a bounded number of inputs from its seeds
# (for the parser: every .pomdp file of the project), so a crash found once
# stays found when its input is added to corpus/<target>/.
set(POMCPE_FUZZ_RUNS 100000 CACHE STRING "inputs each fuzz test runs under CTest")

# pomcpe_fuzzer(NAME TEST_NAME DICT LIBRARY [SEED_DIR...])
function(pomcpe_fuzzer name test dict library)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE ${library})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME ${test}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}_fuzzer>
      ${POMCPE_FUZZ_RUNS} ${dict} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${test} PROPERTIES TIMEOUT 900)
endfunction()

pomcpe_fuzzer(pomdp_parser Fuzz.PomdpParserSurvivesBoundedRuns
  ${CMAKE_CURRENT_SOURCE_DIR}/pomdp.dict pomcpe_pomdp_file
  ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/tests/data/pomdp)
pomcpe_fuzzer(domain_params Fuzz.DomainParamsSurviveBoundedRuns
  ${CMAKE_CURRENT_SOURCE_DIR}/domain_params.dict pomcpe_domains)
pomcpe_fuzzer(session Fuzz.SessionKeepsItsInvariantsOverBoundedRuns - pomcpe_planner)
target_link_libraries(session_fuzzer PRIVATE pomcpe_domains)
pomcpe_fuzzer(service Fuzz.ServiceSurvivesBoundedRuns - pomcpe_service)
