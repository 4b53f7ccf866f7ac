motiongen_add_benchmark(bench_rl SOURCES bench_rl.cpp)
