# qs_add_test(test_learner ...) linking qs_learner
