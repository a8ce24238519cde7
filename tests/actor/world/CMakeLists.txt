# qs_add_test(test_actor_world ...) linking qs_actor
