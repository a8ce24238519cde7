# Protobuf messages shared by every process (and by the rollout store on disk).
# protoc runs with the repository root as import path, so generated code includes
# "proto/<name>.pb.h" and lands in <build>/proto/.
set(QS_PROTOS config env_config network_config ppo_config storage_config transport_config weights return_stats rollout metrics episode status tensorboard checkpoint rollout_record)
set(qs_proto_sources)
set(qs_proto_headers)
foreach(name IN LISTS QS_PROTOS)
  set(out ${CMAKE_BINARY_DIR}/proto/${name}.pb)
  add_custom_command(
    OUTPUT ${out}.cc ${out}.h
    COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/proto/${name}.proto
    DEPENDS ${PROJECT_SOURCE_DIR}/proto/${name}.proto protobuf::protoc
    COMMENT "protoc proto/${name}.proto")
  list(APPEND qs_proto_sources ${out}.cc)
  list(APPEND qs_proto_headers ${out}.h)
endforeach()
# A schema may import another (checkpoint imports weights and config), so every generated .cc
# waits for all the generated headers, also on a first parallel build.
set_source_files_properties(${qs_proto_sources} PROPERTIES OBJECT_DEPENDS "${qs_proto_headers}")
add_library(qs_proto STATIC ${qs_proto_sources})
target_link_libraries(qs_proto PUBLIC protobuf::libprotobuf)
target_include_directories(qs_proto PUBLIC ${CMAKE_BINARY_DIR})

# The DDS envelope (envelope.idl): idlc writes <build>/proto/envelope.{c,h}; code includes
# "proto/envelope.h". GLOBAL so that CycloneDDS::ddsc is visible to common/ and the tests.
find_package(CycloneDDS 0.10 REQUIRED GLOBAL)
idlc_generate(TARGET qs_envelope_idl FILES envelope.idl)
add_library(qs_envelope STATIC)
target_link_libraries(qs_envelope PRIVATE qs_envelope_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(qs_envelope PUBLIC ${CMAKE_BINARY_DIR})
