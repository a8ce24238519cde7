target_sources(qs_actor PRIVATE)
