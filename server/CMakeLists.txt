add_library(pomcpe_planner_config planner_config.cc)
target_link_libraries(pomcpe_planner_config PUBLIC pomcpe_proto pomcpe_planner)

find_package(OpenSSL REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
add_library(pomcpe_service service.cc convert.cc call_deadline.cc search_turns.cc rpc_log.cc
  session_manager.cc durable_sessions.cc session_record.cc
  digest.cc server.cc model_source.cc shared_models.cc access.cc cpu_slots.cc search_workers.cc call_alarms.cc
  metrics.cc metered_store.cc)
target_link_libraries(pomcpe_service PUBLIC pomcpe_planner_config pomcpe_view pomcpe_domains pomcpe_store
  OpenSSL::Crypto prometheus-cpp::core prometheus-cpp::pull
  gRPC::grpc++ gRPC::grpc++_reflection absl::flat_hash_map absl::status absl::statusor
  absl::strings absl::str_format absl::time)

add_executable(pomcpe-server server_main.cc)
target_link_libraries(pomcpe-server PRIVATE pomcpe_service
  absl::flags absl::flags_parse absl::flags_usage)
