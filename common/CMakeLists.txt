# qs_common: code both roles need (config, errors, RNG, nn, transport, io, statistics).
add_library(qs_common STATIC)
target_include_directories(qs_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(qs_common PUBLIC qs_proto Eigen3::Eigen spdlog::spdlog Threads::Threads OpenMP::OpenMP_CXX
                                        zstd::libzstd_shared DNNL::dnnl)
target_sources(qs_common PRIVATE cli.cpp logging.cpp process.cpp stats.cpp thread_pool.cpp)
add_subdirectory(config)
add_subdirectory(nn)
add_subdirectory(rollout)
add_subdirectory(io)
# DDS transport (common/transport): the IDL envelope library and Cyclone DDS.
target_link_libraries(qs_common PUBLIC qs_envelope CycloneDDS::ddsc)
add_subdirectory(transport)
