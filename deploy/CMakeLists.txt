# deploy/: the binaries that combine both roles (apps/) and the examples built against them;
# the scripts, presets, units and the analysis package need no build.
add_subdirectory(apps)
add_subdirectory(examples)
