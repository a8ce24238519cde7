# Policy network: layers with forward/backward, PolicyNet, flat parameter store.
# target_sources(qs_common PRIVATE ...)
