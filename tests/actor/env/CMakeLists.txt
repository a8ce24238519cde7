# qs_add_test(test_actor_env ...) linking qs_actor
