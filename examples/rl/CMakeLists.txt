# rl: PPO on standard tasks (Pendulum-v1; InvertedPendulum-v4 in MuJoCo when motiongen::mujoco is built).
if(TARGET motiongen_mujoco)
  motiongen_add_example(ppo_standard_tasks SOURCES ppo_standard_tasks.cpp LIBS motiongen_mujoco
                        SMOKE_ARGS --tasks pendulum,inverted_pendulum,hopper)
  target_compile_definitions(ppo_standard_tasks PRIVATE MOTIONGEN_HAVE_MUJOCO=1)
else()
  motiongen_add_example(ppo_standard_tasks SOURCES ppo_standard_tasks.cpp)
endif()
