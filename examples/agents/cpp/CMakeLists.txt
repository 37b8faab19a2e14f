# A remote agent in C++ against an installed pomcpe (the client library
# pomcpe::client): plays Tiger against a running pomcpe-server.
#   cmake -S PREFIX/share/pomcpe/examples/agents/cpp -B build -G Ninja -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build && build/tiger_agent --server=127.0.0.1:50051
cmake_minimum_required(VERSION 3.25)
project(pomcpe_tiger_agent LANGUAGES CXX)
find_package(pomcpe 3 CONFIG REQUIRED COMPONENTS client)
add_executable(tiger_agent tiger_agent.cc)
target_link_libraries(tiger_agent PRIVATE pomcpe::client)
target_compile_features(tiger_agent PRIVATE cxx_std_20)
