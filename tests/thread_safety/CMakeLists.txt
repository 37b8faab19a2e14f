# The lock annotations are checked by Clang. In a GCC build, check.py runs
# Clang's analysis over every translation unit that locks, with the build's
# flags (compile_commands.json). In a Clang build (the fuzz build) the
# analysis is part of every compile (the top-level CMakeLists.txt adds
# -Wthread-safety -Werror=thread-safety), and the tests below build a file
# that reads a guarded field without its lock, passing only when that build
# fails: if the flags are ever dropped, the check is gone and this says so.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_test(NAME ThreadSafety.EveryFileThatLocksPassesClangsAnalysis
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check.py ${CMAKE_BINARY_DIR}
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(ThreadSafety.EveryFileThatLocksPassesClangsAnalysis PROPERTIES TIMEOUT 900)
else()
  add_library(thread_safety_violation OBJECT EXCLUDE_FROM_ALL unguarded_read.cc)
  target_link_libraries(thread_safety_violation PRIVATE absl::time)
  target_include_directories(thread_safety_violation PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ThreadSafety.AGuardedFieldReadWithoutItsLockFailsTheBuild
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target thread_safety_violation)
  set_tests_properties(ThreadSafety.AGuardedFieldReadWithoutItsLockFailsTheBuild
    PROPERTIES WILL_FAIL TRUE)
  # The same file with the read under the lock builds: the failure above is
  # the analysis, not a broken file.
  add_library(thread_safety_guarded OBJECT EXCLUDE_FROM_ALL unguarded_read.cc)
  target_compile_definitions(thread_safety_guarded PRIVATE POMCPE_READ_UNDER_LOCK)
  target_link_libraries(thread_safety_guarded PRIVATE absl::time)
  target_include_directories(thread_safety_guarded PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ThreadSafety.TheSameReadUnderItsLockBuilds
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target thread_safety_guarded)
endif()
