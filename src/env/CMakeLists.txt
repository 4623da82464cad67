# The arena as an environment (Python's ParallelEnv/VecEnv, hns bench env).
hns_module(env SOURCES env.cpp DEPS hns_render hns_eval Threads::Threads)
