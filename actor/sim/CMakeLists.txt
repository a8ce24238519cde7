target_sources(qs_actor PRIVATE embree_scene.cpp depth_camera.cpp collision.cpp)
