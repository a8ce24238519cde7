# Baselines of the thesis's evaluation (§5.2): privileged greedy and random.
target_sources(qs_actor PRIVATE random_policy.cpp greedy_policy.cpp)
