# qs_add_test(test_actor_sim ...) linking qs_actor
