add_executable(pomcpe cli_main.cc)
target_link_libraries(pomcpe PRIVATE pomcpe_run_flags pomcpe_planner_config grpc_health_proto
  gRPC::grpc++ absl::flags absl::flags_parse absl::flags_usage)
