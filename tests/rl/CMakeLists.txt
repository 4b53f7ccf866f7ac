# rl: running statistics, the Gaussian head, GAE, the clipped losses (hand-computed values and
# finite differences), Pendulum-v1, VectorEnv determinism across thread counts, PPO determinism,
# policy save/load. Eigen only.
motiongen_add_test_module(rl LIBS GTest::gmock)
