# DDS transport: participant, typed writer / reader over the envelope, QoS profiles, topics.
# The shipped profiles deploy/cyclonedds-*.xml are built in (TransportConfig.profile "local" /
# "multihost"), so a binary needs no file at run time; editing them re-runs CMake.
set(qs_profile_local ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-local.xml)
set(qs_profile_multihost ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-multihost.xml)
file(READ ${qs_profile_local} QS_PROFILE_LOCAL)
file(READ ${qs_profile_multihost} QS_PROFILE_MULTIHOST)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${qs_profile_local} ${qs_profile_multihost})
configure_file(builtin_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp @ONLY)

target_sources(qs_common PRIVATE
  dds_check.cpp
  topics.cpp
  qos.cpp
  transport_config.cpp
  participant.cpp
  envelope_cdr.cpp
  envelope_endpoint.cpp
  signal_shutdown.cpp
  transport_flags.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp)
