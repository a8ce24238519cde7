# qs_learner: PPO (rollout batch, GAE, minibatches, losses), optimiser, checkpoints, the service.
