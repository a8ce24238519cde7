# qs-keys (a shell script over openssl) beside the binaries: qs-train --secure runs it from its
# own folder, as it does qs-learner and qs-actor.
configure_file(qs-keys ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/qs-keys COPYONLY)
