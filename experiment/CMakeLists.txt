add_library(pomcpe_experiment runner.cc progress.cc)
target_link_libraries(pomcpe_experiment PUBLIC pomcpe_planner pomcpe_domains pomcpe_proto pomcpe_view
  pomcpe_provenance
  absl::status absl::statusor absl::strings absl::str_format absl::time)

add_library(pomcpe_run_flags run_flags.cc)
target_link_libraries(pomcpe_run_flags PUBLIC pomcpe_experiment absl::flags)

add_executable(pomcpe-experiment experiment_main.cc)
target_link_libraries(pomcpe-experiment PRIVATE pomcpe_run_flags pomcpe_view
  absl::flags absl::flags_parse absl::flags_usage)
