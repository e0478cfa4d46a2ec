# motion_proto: C++ and gRPC code generated from the .proto files here
# (protoc + grpc_cpp_plugin of Debian's protobuf-compiler-grpc).
set(MOTION_PROTO_FILES motion/v1/motion.proto grpc/health/v1/health.proto)

if(TARGET gRPC::grpc_cpp_plugin)
  set(MOTION_GRPC_CPP_PLUGIN $<TARGET_FILE:gRPC::grpc_cpp_plugin>)
else()
  find_program(MOTION_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
endif()
if(TARGET protobuf::protoc)
  set(MOTION_PROTOC $<TARGET_FILE:protobuf::protoc>)
else()
  find_program(MOTION_PROTOC protoc REQUIRED)
endif()

set(MOTION_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${MOTION_PROTO_OUT})
set(MOTION_PROTO_SOURCES)
foreach(proto ${MOTION_PROTO_FILES})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  set(outputs ${MOTION_PROTO_OUT}/${stem}.pb.cc ${MOTION_PROTO_OUT}/${stem}.pb.h ${MOTION_PROTO_OUT}/${stem}.grpc.pb.cc
              ${MOTION_PROTO_OUT}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${MOTION_PROTOC} --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${MOTION_PROTO_OUT}
            --grpc_out=${MOTION_PROTO_OUT} --plugin=protoc-gen-grpc=${MOTION_GRPC_CPP_PLUGIN}
            ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    COMMENT "protoc ${proto}"
    VERBATIM)
  list(APPEND MOTION_PROTO_SOURCES ${MOTION_PROTO_OUT}/${stem}.pb.cc ${MOTION_PROTO_OUT}/${stem}.grpc.pb.cc)
endforeach()

add_library(motion_proto STATIC ${MOTION_PROTO_SOURCES})
# Generated code is not ours to fix: no -Werror, no pedantic warnings on it.
target_compile_options(motion_proto PRIVATE -w)
target_include_directories(motion_proto SYSTEM PUBLIC ${MOTION_PROTO_OUT})
target_link_libraries(motion_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)
