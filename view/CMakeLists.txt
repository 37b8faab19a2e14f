# What people see of a search, below every tool that shows it: the GetTree
# message made from the planner's TreeView (the server and
# pomcpe-experiment), its text outline and Graphviz forms (the CLI and
# pomcpe-experiment), and the JSON form of every message the tools print.
add_library(pomcpe_view tree_message.cc tree_format.cc json.cc)
target_include_directories(pomcpe_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pomcpe_view PUBLIC pomcpe_proto pomcpe_planner absl::strings
  absl::str_format)
