# qs_add_test(test_actor_belief ...) linking qs_actor
