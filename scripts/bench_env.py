"""Agent steps/s of hns.VecEnv stepped from Python against the same C++ loop with
no Python in between (hns.bench_env, what `hns bench env` runs), in one process.

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_env.py [--envs 1,16] [--steps 100]

An agent step is one seeker's decision step: 10 physics steps of its arena, its
map refreshed and its 20-channel frame stack handed over.
"""
import argparse
import time

import hns


def python_loop(n, steps, setting, overrides, threads):
    env = hns.VecEnv(n, setting=setting, seed=0, overrides=overrides, threads=threads)
    for _ in range(5):  # warm-up, as hns.bench_env
        env.step(None)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(None)
    return n * env.num_agents * steps / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", default="1,16", help="comma list of arena counts")
    parser.add_argument("--steps", type=int, default=100, help="decision steps of every arena")
    parser.add_argument("--setting", default="3v3")
    parser.add_argument("--size", type=int, default=156, help="observation.size (map pixels)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    args = parser.parse_args()
    overrides = {"observation.size": args.size}
    print(f"bench env (python): setting {args.setting}, {args.size}x{args.size} maps, {args.steps} steps per arena")
    for n in [int(v) for v in args.envs.split(",")]:
        cpp = hns.bench_env(n, args.steps, setting=args.setting, overrides=overrides, threads=args.threads)
        py = python_loop(n, args.steps, args.setting, overrides, args.threads)
        print(f"envs={n} threads={cpp['threads']} cpp_agent_steps_per_s={cpp['agent_steps_per_s']:.0f} "
              f"agent_steps_per_s={py:.0f} python_over_cpp={py / cpp['agent_steps_per_s']:.3f}")


if __name__ == "__main__":
    main()
