# libFuzzer targets, one per parser the services expose to the network or the disk. A project of
# its own (clang, -fsanitize=fuzzer,address,undefined) that compiles only the few sources the
# parsers need, not the simulator or the network: deploy/fuzz.sh configures, builds and runs it.
cmake_minimum_required(VERSION 3.25)
project(qs_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
get_filename_component(QS_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(Protobuf REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # common/nn/tensor.h (ShapeString) includes it
find_package(zstd REQUIRED)  # compressed observations (common/rollout/obs_codec.cpp)
find_package(spdlog REQUIRED)  # common/nn/precision.cpp warns when bf16 falls back to fp32

set(san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_compile_options(${san} -fsanitize=fuzzer-no-link)
add_link_options(-fsanitize=address,undefined)

# The schemas, generated as the main build does (imports are relative to the repository root).
set(protos config env_config network_config ppo_config storage_config transport_config weights return_stats rollout metrics episode status rollout_record)
set(pb_sources)
foreach(name IN LISTS protos)
  set(out ${CMAKE_BINARY_DIR}/proto/${name}.pb)
  add_custom_command(OUTPUT ${out}.cc ${out}.h
    COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${QS_ROOT} ${QS_ROOT}/proto/${name}.proto
    DEPENDS ${QS_ROOT}/proto/${name}.proto)
  list(APPEND pb_sources ${out}.cc)
  list(APPEND pb_headers ${out}.h)
endforeach()
set_source_files_properties(${pb_sources} PROPERTIES OBJECT_DEPENDS "${pb_headers}")

# transport_config.cpp resolves the built-in Cyclone profiles, as common/transport does.
file(READ ${QS_ROOT}/common/transport/profiles/cyclonedds-local.xml QS_PROFILE_LOCAL)
file(READ ${QS_ROOT}/common/transport/profiles/cyclonedds-multihost.xml QS_PROFILE_MULTIHOST)
configure_file(${QS_ROOT}/common/transport/builtin_profiles.cpp.in ${CMAKE_BINARY_DIR}/builtin_profiles.cpp @ONLY)

add_library(qs_fuzz_parsers STATIC ${pb_sources} ${CMAKE_BINARY_DIR}/builtin_profiles.cpp
  ${QS_ROOT}/common/config/text_config.cpp
  ${QS_ROOT}/common/config/scenario.cpp
  ${QS_ROOT}/common/config/env_config.cpp
  ${QS_ROOT}/common/config/storage_config.cpp
  ${QS_ROOT}/common/config/run_config.cpp
  ${QS_ROOT}/common/config/observation_inputs.cpp
  ${QS_ROOT}/common/io/crc32c.cpp
  ${QS_ROOT}/common/io/posix_file.cpp
  ${QS_ROOT}/common/io/record_file.cpp
  ${QS_ROOT}/common/nn/network_config.cpp
  ${QS_ROOT}/common/nn/precision.cpp
  ${QS_ROOT}/common/nn/param_layout.cpp
  ${QS_ROOT}/common/nn/tensor.cpp
  ${QS_ROOT}/common/nn/weights_io.cpp
  ${QS_ROOT}/common/transport/envelope_cdr.cpp
  ${QS_ROOT}/common/transport/transport_config.cpp
  ${QS_ROOT}/common/config/ppo_config.cpp
  ${QS_ROOT}/common/rollout/rollout_batch.cpp
  ${QS_ROOT}/common/rollout/rollout_chunk.cpp
  ${QS_ROOT}/common/rollout/obs_codec.cpp)
target_include_directories(qs_fuzz_parsers PUBLIC ${QS_ROOT} ${CMAKE_BINARY_DIR})
target_link_libraries(qs_fuzz_parsers PUBLIC protobuf::libprotobuf Eigen3::Eigen zstd::libzstd_shared spdlog::spdlog)

foreach(t envelope weights run_config record obs_payload)
  add_executable(${t}_fuzz ${t}_fuzz.cpp)
  target_link_libraries(${t}_fuzz PRIVATE qs_fuzz_parsers)
  target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
