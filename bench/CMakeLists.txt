add_executable(pomcpe-entropy-numerics entropy_numerics.cc)
target_link_libraries(pomcpe-entropy-numerics PRIVATE pomcpe_planner)
