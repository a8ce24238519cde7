#!/usr/bin/env python3
"""Python vector-env stepping against the C++ BatchedEnv it wraps, same envs, same threads.

  PYTHONPATH=build/release/python deploy/apps/bench/pyenv_bench.py [--config NAME] [--envs N]
      [--threads N] [--steps N] [--reps N]

python_step_per_s:       quadsearch.VecEnv.step from a Python loop with uniformly random
                         actions (numpy), env steps/s (N per call): the argument checks, the
                         GIL release, BatchedEnv::Step, the gather into the views, the tuple.
batched_env_step_per_s:  BatchedEnv::Step of the same envs in a C++ loop, random actions, no
                         Python per step (VecEnvCore.native_steps), the baseline.
ratio:                   python / C++ per repetition, then the median (goal >= 0.9).

The two sides alternate in blocks (the order swapped every repetition) on the same envs, so that
both see the same machine load and the same worlds; one JSON object per line, as qs-bench
(deploy/apps/bench/report.h).
"""
import argparse
import json
import statistics
import time

import numpy as np

import quadsearch


def line(metric, unit, value, reps, extra, baseline=None, ratio=None):
    d = {"bench": "pyenv", "metric": metric, "value": round(value, 6), "unit": unit}
    if baseline:
        d.update(baseline=baseline, ratio=round(ratio, 4))
    d["reps"] = reps
    d.update(extra)
    print(json.dumps(d), flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="multi-room")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--steps", type=int, default=64, help="vector steps per block")
    p.add_argument("--blocks", type=int, default=4, help="blocks of each side per repetition")
    p.add_argument("--reps", type=int, default=5)
    args = p.parse_args()
    env = quadsearch.make_vec(args.config, num_envs=args.envs, seed=1000000, threads=args.threads)
    env.reset()
    rng = np.random.default_rng(1)
    for _ in range(16):  # warm-up: first frames, allocator pools
        env.step(rng.integers(0, quadsearch.NUM_ACTIONS, args.envs))
    py_rates, cpp_rates, ratios = [], [], []
    for rep in range(args.reps):
        py_s = cpp_s = 0.0
        for block in range(2 * args.blocks):
            if (block + rep) % 2 == 0:
                t0 = time.perf_counter()
                for _ in range(args.steps):
                    env.step(rng.integers(0, quadsearch.NUM_ACTIONS, args.envs))
                py_s += time.perf_counter() - t0
            else:
                cpp_s += env._core.native_steps(args.steps, 100 * rep + block)
        n = args.blocks * args.steps * args.envs
        py_rates.append(n / py_s)
        cpp_rates.append(n / cpp_s)
        ratios.append(py_rates[-1] / cpp_rates[-1])
    env.close()
    extra = {"scenario": args.config, "envs": args.envs, "threads": args.threads}
    line("batched_env_step_per_s", "steps/s", statistics.median(cpp_rates), args.reps, extra)
    line("python_step_per_s", "steps/s", statistics.median(py_rates), args.reps, extra,
         baseline="batched_env_step_per_s", ratio=statistics.median(ratios))


if __name__ == "__main__":
    main()
