# Session stores: bytes by session id, versioned. No planner, no gRPC.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's HiredisConfigVersion.cmake is broken (find_package(hiredis CONFIG)
# stops with a string(REPLACE) error); its pkg-config file works.
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)

add_library(pomcpe_store open_store.cc sqlite_store.cc redis_primary.cc redis_store.cc)
target_include_directories(pomcpe_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pomcpe_store PUBLIC absl::status absl::statusor absl::strings absl::time
  PRIVATE SQLite::SQLite3 PkgConfig::HIREDIS)
