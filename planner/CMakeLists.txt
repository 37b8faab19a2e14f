add_library(pomcpe_planner
  belief_bound.cc
  belief_bound_builder.cc
  belief_bound_cache.cc
  checkpoint.cc
  deep_stack.cc
  entropy.cc
  leaf_evaluator.cc
  options.cc
  particle_counts.cc
  planner.cc
  results.cc
  root_parallel.cc
  search.cc
  search_tree.cc
  selection.cc
  shared_tree.cc
  tree_search.cc
  tree_view.cc
  visit_tables.cc)
target_link_libraries(pomcpe_planner PUBLIC pomcpe_model absl::status absl::statusor
  absl::strings absl::time absl::span absl::flat_hash_map absl::flat_hash_set absl::synchronization
  Threads::Threads)
# GCC's -O2 vectorizes only loops whose trip count it knows; the belief
# bound's dot products run over every alpha vector, a count known at run time.
set_source_files_properties(belief_bound.cc belief_bound_builder.cc PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>")
