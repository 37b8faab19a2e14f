include(GoogleTest)
add_subdirectory(thread_safety)

# One executable per area; each test's name says what it proves.
function(pomcpe_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pomcpe_experiment GTest::gtest_main GTest::gmock)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

pomcpe_test(entropy_test entropy_test.cc)
pomcpe_test(sample_stats_test sample_stats_test.cc)
pomcpe_test(domains_test long_hallway_test.cc tiger_test.cc rocksample_test.cc registry_test.cc)
target_compile_definitions(domains_test PRIVATE POMCPE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
pomcpe_test(planner_test planner_test.cc node_arena_test.cc root_parallel_test.cc value_scale_test.cc
  shared_tree_test.cc checkpoint_test.cc deep_search_test.cc selection_test.cc search_tree_test.cc)
pomcpe_test(belief_bound_test belief_bound_test.cc)
target_compile_definitions(belief_bound_test PRIVATE POMCPE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
pomcpe_test(statistical_test statistical_test.cc)
target_compile_definitions(statistical_test PRIVATE POMCPE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
pomcpe_test(experiment_test experiment_test.cc tree_format_test.cc)
target_link_libraries(experiment_test PRIVATE pomcpe_view)

add_executable(service_test service_test.cc)
target_link_libraries(service_test PRIVATE pomcpe_service pomcpe_experiment grpc_health_proto
  GTest::gtest_main GTest::gmock)
gtest_discover_tests(service_test DISCOVERY_TIMEOUT 60)

add_executable(service_parts_test service_parts_test.cc)
target_link_libraries(service_parts_test PRIVATE pomcpe_service GTest::gtest_main GTest::gmock)
gtest_discover_tests(service_parts_test DISCOVERY_TIMEOUT 60)

add_executable(cpu_slots_test cpu_slots_test.cc)
target_link_libraries(cpu_slots_test PRIVATE pomcpe_service GTest::gtest_main)
gtest_discover_tests(cpu_slots_test DISCOVERY_TIMEOUT 60)

add_executable(search_workers_test search_workers_test.cc)
target_link_libraries(search_workers_test PRIVATE pomcpe_service GTest::gtest_main)
gtest_discover_tests(search_workers_test DISCOVERY_TIMEOUT 60)

add_executable(service_access_test service_access_test.cc)
target_link_libraries(service_access_test PRIVATE pomcpe_service grpc_health_proto GTest::gtest_main
  GTest::gmock)
gtest_discover_tests(service_access_test DISCOVERY_TIMEOUT 60)

add_executable(service_faults_test service_faults_test.cc)
target_link_libraries(service_faults_test PRIVATE pomcpe_service GTest::gtest_main GTest::gmock)
gtest_discover_tests(service_faults_test DISCOVERY_TIMEOUT 60)

add_executable(service_models_test service_models_test.cc shared_models_test.cc)
target_link_libraries(service_models_test PRIVATE pomcpe_service GTest::gtest_main GTest::gmock)
target_compile_definitions(service_models_test PRIVATE POMCPE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(service_models_test DISCOVERY_TIMEOUT 60)

add_test(NAME CliAndServer.EndToEndThroughTheBinaries
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_server_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(CliAndServer.EndToEndThroughTheBinaries PROPERTIES TIMEOUT 300)

add_test(NAME PythonClient.TheWheelAloneHoldsThePackageAndPlaysAStep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_wheel_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(PythonClient.TheWheelAloneHoldsThePackageAndPlaysAStep PROPERTIES TIMEOUT 300)

add_test(NAME Results.TheTablesAndTheirPassRuleGiveWhatTheRowsSay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/results_test.py ${PROJECT_SOURCE_DIR})

add_test(NAME PythonClient.AgainstARealServer
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
          ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(PythonClient.AgainstARealServer PROPERTIES TIMEOUT 300)

add_test(NAME Metrics.CountersMoveByExactlyWhatWasDone
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/metrics_test.py
          ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(Metrics.CountersMoveByExactlyWhatWasDone PROPERTIES TIMEOUT 120)

add_executable(pomdp_file_test pomdp_models_test.cc pomdp_grammar_test.cc pomdp_errors_test.cc
  pomdp_model_test.cc pomdp_export_test.cc pomdp_limits_test.cc corridor_test.cc)
target_link_libraries(pomdp_file_test PRIVATE pomcpe_domains GTest::gtest_main GTest::gmock)
target_compile_definitions(pomdp_file_test PRIVATE POMCPE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  POMCPE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/pomdp"
)
gtest_discover_tests(pomdp_file_test DISCOVERY_TIMEOUT 60)

add_test(NAME Tls.PlaintextAndUntrustedClientsAreRefused
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tls_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(Tls.PlaintextAndUntrustedClientsAreRefused PROPERTIES TIMEOUT 300)

add_test(NAME Shutdown.SigtermWhileSixteenSessionsPlanExitsCleanly
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shutdown_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Shutdown.SigtermWhileSixteenSessionsPlanExitsCleanly PROPERTIES TIMEOUT 120)

# The soak client (scripts/soak); not a CTest test: it runs for a minute or more.
add_executable(pomcpe-soak soak_main.cc)
target_link_libraries(pomcpe-soak PRIVATE pomcpe_proto pomcpe_model gRPC::grpc++ absl::flags
  absl::flags_parse absl::strings absl::str_format)

add_executable(session_store_test session_store_test.cc)
target_link_libraries(session_store_test PRIVATE pomcpe_store GTest::gtest_main)
gtest_discover_tests(session_store_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Real pomcpe-server processes, SQLite files and a redis-server, each started
# and stopped by the test.
find_package(SQLite3 REQUIRED)
add_executable(durable_sessions_test durable_sessions_test.cc)
target_link_libraries(durable_sessions_test PRIVATE pomcpe_service pomcpe_client SQLite::SQLite3
  GTest::gtest_main)
target_compile_definitions(durable_sessions_test PRIVATE POMCPE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(durable_sessions_test pomcpe-server)
gtest_discover_tests(durable_sessions_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(vector_observations_test vector_observations_test.cc)
target_link_libraries(vector_observations_test PRIVATE pomcpe_client GTest::gtest_main GTest::gmock)
target_compile_definitions(vector_observations_test PRIVATE POMCPE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  LIGHT_DARK_PLUGIN="$<TARGET_FILE:light_dark>")
add_dependencies(vector_observations_test pomcpe-server light_dark)
gtest_discover_tests(vector_observations_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

add_executable(client_retry_test client_retry_test.cc)
target_link_libraries(client_retry_test PRIVATE pomcpe_client GTest::gtest_main)
gtest_discover_tests(client_retry_test DISCOVERY_TIMEOUT 60)

add_executable(failover_test failover_test.cc)
target_link_libraries(failover_test PRIVATE pomcpe_service GTest::gtest_main)
target_compile_definitions(failover_test PRIVATE POMCPE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  POMCPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(failover_test pomcpe-server pomcpe)
gtest_discover_tests(failover_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
add_subdirectory(hostile)

add_test(NAME Plots.EveryFigureIsDrawnFromResultsTheToolsWrote
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(Plots.EveryFigureIsDrawnFromResultsTheToolsWrote PROPERTIES TIMEOUT 300)

# Domain plugins: one library per refusal the loader must make, and a good
# one (tests/plugins/test_plugin.cc), plus the example Tag plugin.
set(TEST_PLUGIN_KINDS good wrong_abi taken_name throwing_factory bad_default bad_name empty
  no_entry)
set(kind_number 0)
foreach(kind IN LISTS TEST_PLUGIN_KINDS)
  pomcpe_add_domain_plugin(test_plugin_${kind} plugins/test_plugin.cc)
  target_compile_definitions(test_plugin_${kind} PRIVATE TEST_PLUGIN_KIND=${kind_number})
  list(APPEND TEST_PLUGIN_DEFINES TEST_PLUGIN_${kind}="$<TARGET_FILE:test_plugin_${kind}>")
  math(EXPR kind_number "${kind_number} + 1")
endforeach()
pomcpe_test(plugins_test plugins_test.cc tag_test.cc laser_tag_test.cc light_dark_test.cc
  sub_hunt_test.cc)
target_compile_definitions(plugins_test PRIVATE ${TEST_PLUGIN_DEFINES}
  TAG_PLUGIN="$<TARGET_FILE:tag>" LASER_TAG_PLUGIN="$<TARGET_FILE:laser_tag>"
  LIGHT_DARK_PLUGIN="$<TARGET_FILE:light_dark>" SUB_HUNT_PLUGIN="$<TARGET_FILE:sub_hunt>"
  POMCPE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
add_dependencies(plugins_test tag laser_tag light_dark sub_hunt)
foreach(kind IN LISTS TEST_PLUGIN_KINDS)
  add_dependencies(plugins_test test_plugin_${kind})
endforeach()

add_test(NAME Sdk.ATagPluginBuiltOutOfTreeAgainstTheInstalledSdkPlansThroughTheServer
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Sdk.ATagPluginBuiltOutOfTreeAgainstTheInstalledSdkPlansThroughTheServer
  PROPERTIES TIMEOUT 300)

# Results at a simulation budget, bit for bit (tests/golden/planner.tsv): a
# restructure of the search must leave them as they are; a change meant to
# alter them rewrites the file (tests/golden_test.sh BIN SRC --update).
add_test(NAME Golden.ResultsAtASimulationBudgetAreBitIdenticalToTheRecordedOnes
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(Golden.ResultsAtASimulationBudgetAreBitIdenticalToTheRecordedOnes
  PROPERTIES TIMEOUT 600)

# A model that throws, on every path that calls one (tests/plugins/faulty_plugin.cc).
pomcpe_add_domain_plugin(faulty_plugin plugins/faulty_plugin.cc)
add_executable(model_faults_test model_faults_test.cc)
target_link_libraries(model_faults_test PRIVATE pomcpe_service pomcpe_experiment GTest::gtest_main
  GTest::gmock)
target_compile_definitions(model_faults_test PRIVATE FAULTY_PLUGIN="$<TARGET_FILE:faulty_plugin>")
add_dependencies(model_faults_test faulty_plugin)
gtest_discover_tests(model_faults_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
add_test(NAME ModelFaults.ThroughTheBinariesAThrowIsAnErrorNotACrash
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/model_faults_cli_test.sh ${CMAKE_BINARY_DIR}/bin
          $<TARGET_FILE:faulty_plugin>)
set_tests_properties(ModelFaults.ThroughTheBinariesAThrowIsAnErrorNotACrash PROPERTIES TIMEOUT 300)

# The disk fills under the SQLite store: a tmpfs of its own, in a mount
# namespace (skipped, code 77, where the kernel refuses one).
add_test(NAME DiskFull.AFullStoreIsResourceExhaustedLosesNothingAndRecovers
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/disk_full_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(DiskFull.AFullStoreIsResourceExhaustedLosesNothingAndRecovers PROPERTIES
  TIMEOUT 120 SKIP_RETURN_CODE 77)
