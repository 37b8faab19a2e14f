# Cassandra's .pomdp format: parser, sampled model, writer. Its own library so
# that the fuzzer links only what it exercises.
add_library(pomcpe_pomdp_file
  lexer.cc
  parser.cc
  pomdp.cc
  row_store.cc
  row_sampler.cc
  file_model.cc
  writer.cc)
target_link_libraries(pomcpe_pomdp_file PUBLIC pomcpe_model absl::status absl::statusor
  absl::strings absl::str_format absl::flat_hash_map absl::node_hash_map absl::flat_hash_set absl::span)
