add_subdirectory(pomdp_file)

add_library(pomcpe_domains
  long_hallway.cc
  plugins.cc
  registry.cc
  rocksample.cc
  tiger.cc)
target_link_libraries(pomcpe_domains PUBLIC pomcpe_model pomcpe_pomdp_file absl::status absl::statusor absl::strings
  ${CMAKE_DL_LIBS})
