# The binaries that combine both roles (docs/design.md, "Layering"): each may use actor/ and
# learner/ alike; nothing below them uses them.
add_subdirectory(export)  # first: qs-bench links qs_export
add_subdirectory(train)
add_subdirectory(bench)
add_subdirectory(replay)
add_subdirectory(monitor)
add_subdirectory(keys)
