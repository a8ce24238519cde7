# Protobuf messages shared by every process (and by the rollout store on disk).
# protoc runs with the repository root as import path, so generated code includes
# "proto/<name>.pb.h" and lands in <build>/proto/.
set(QS_PROTOS config weights)
set(qs_proto_sources)
foreach(name IN LISTS QS_PROTOS)
  set(out ${CMAKE_BINARY_DIR}/proto/${name}.pb)
  add_custom_command(
    OUTPUT ${out}.cc ${out}.h
    COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/proto/${name}.proto
    DEPENDS ${PROJECT_SOURCE_DIR}/proto/${name}.proto protobuf::protoc
    COMMENT "protoc proto/${name}.proto")
  list(APPEND qs_proto_sources ${out}.cc)
endforeach()
add_library(qs_proto STATIC ${qs_proto_sources})
target_link_libraries(qs_proto PUBLIC protobuf::libprotobuf)
target_include_directories(qs_proto PUBLIC ${CMAKE_BINARY_DIR})
