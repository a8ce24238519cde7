# DDS transport: participant, typed writer / reader over the envelope, QoS profiles, topics.
# The shipped profiles common/transport/profiles/cyclonedds-*.xml are built in (TransportConfig.profile "local" /
# "multihost"), so a binary needs no file at run time; editing them re-runs CMake.
set(qs_profile_local ${PROJECT_SOURCE_DIR}/common/transport/profiles/cyclonedds-local.xml)
set(qs_profile_multihost ${PROJECT_SOURCE_DIR}/common/transport/profiles/cyclonedds-multihost.xml)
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
  keystore.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_profiles.cpp)

# DDS Security (keystore.h): OpenSSL checks the keystore's files before Cyclone loads its
# built-in plugins, which Debian ships beside libddsc in libddsc0debian/ (not on the loader's
# path, so they are named by absolute path).
find_file(QS_DDS_SECURITY_AUTH libdds_security_auth.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib /usr/local/lib
          PATH_SUFFIXES libddsc0debian NO_DEFAULT_PATH)
if(QS_DDS_SECURITY_AUTH)
  get_filename_component(qs_dds_security_dir ${QS_DDS_SECURITY_AUTH} DIRECTORY)
  set_source_files_properties(keystore.cpp PROPERTIES COMPILE_DEFINITIONS QS_DDS_SECURITY_PLUGIN_DIR="${qs_dds_security_dir}")
else()
  message(WARNING "Cyclone DDS security plugins not found: --keystore will fail at run time")
endif()
target_link_libraries(qs_common PRIVATE OpenSSL::Crypto)
