# proto_library(<target> IMPORT_DIR <dir> PROTOS <paths relative to IMPORT_DIR> [GRPC])
#
# Runs protoc (and grpc_cpp_plugin with GRPC) with an explicit import root and
# builds one static library whose include directory is the generated root, so
# sources write #include "pomcpe/v1/summary.pb.h". CMake 3.25's
# protobuf_generate() mangles paths of protos outside the source directory,
# hence this small wrapper.
set(PROTO_GEN_DIR ${CMAKE_BINARY_DIR}/gen)
function(proto_library target)
  cmake_parse_arguments(A "GRPC" "IMPORT_DIR" "PROTOS" ${ARGN})
  set(srcs)
  foreach(p IN LISTS A_PROTOS)
    string(REGEX REPLACE "\\.proto$" "" base "${p}")
    set(outs ${PROTO_GEN_DIR}/${base}.pb.h ${PROTO_GEN_DIR}/${base}.pb.cc)
    set(args --cpp_out=${PROTO_GEN_DIR})
    set(deps ${A_IMPORT_DIR}/${p} protobuf::protoc)
    if(A_GRPC)
      list(APPEND outs ${PROTO_GEN_DIR}/${base}.grpc.pb.h ${PROTO_GEN_DIR}/${base}.grpc.pb.cc)
      list(APPEND args --grpc_out=${PROTO_GEN_DIR}
                       --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>)
      list(APPEND deps gRPC::grpc_cpp_plugin)
    endif()
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROTO_GEN_DIR}
      COMMAND protobuf::protoc ${args} -I ${A_IMPORT_DIR} ${A_IMPORT_DIR}/${p}
      DEPENDS ${deps}
      COMMENT "protoc ${p}"
      VERBATIM)
    list(APPEND srcs ${outs})
  endforeach()
  add_library(${target} STATIC ${srcs})
  target_include_directories(${target} SYSTEM PUBLIC $<BUILD_INTERFACE:${PROTO_GEN_DIR}>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target} PUBLIC protobuf::libprotobuf)
  if(A_GRPC)
    target_link_libraries(${target} PUBLIC gRPC::grpc++)
  endif()
endfunction()
