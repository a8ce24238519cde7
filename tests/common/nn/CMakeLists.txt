# qs_add_test(test_common_nn ...) linking qs_common
