target_sources(qs_actor PRIVATE belief_map.cpp target_sensor.cpp egocentric_maps.cpp)
