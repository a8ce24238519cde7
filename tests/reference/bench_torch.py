#!/usr/bin/python3
"""PyTorch baseline for `qs-bench nn` (deploy/apps/bench/nn_bench.cpp): the thesis network in PyTorch
(torch_policy.py), measured on the same shapes as our benchmark.

Two modes:
  bench_torch.py [--reps N]   prints "metric value" lines (medians of N repetitions):
      train_samples_per_s   forward + backward + clip + Adam on a minibatch of SEQS x STEPS samples
      act_steps_per_s_b1    one Act step (features, LSTM step, heads, sampling; no grad) for 1 env
      act_steps_per_s_b16   ... for 16 envs
  bench_torch.py --serve      reads commands from stdin, one per line, and answers each with
      "seconds S" for one timed repetition: "train", "act K" (--act-calls calls), "quit".
      qs-bench nn uses this to interleave PyTorch's repetitions with its own, so that load from
      other processes on a shared machine falls on both alike.
Run with /usr/bin/python3 (Debian python3-torch).
"""
import argparse
import statistics
import sys
import time

import torch

from torch_policy import THESIS, TorchPolicy, ppo_loss


class Bench:
    def __init__(self, seqs, steps, act_calls):
        torch.manual_seed(0)
        cfg = THESIS
        self.S, self.V, self.H, A = cfg["image_size"], cfg["action_vector_size"], cfg["lstm_hidden"], cfg["n_actions"]
        self.model = TorchPolicy(cfg)
        self.opt = torch.optim.Adam(self.model.parameters(), lr=2.5e-4, eps=1e-5)
        self.act_calls = act_calls
        self.T, self.B = steps, seqs
        N = self.T * self.B
        self.N = N
        self.obs = torch.randint(0, 256, (N, 3, self.S, self.S), dtype=torch.uint8)
        self.av = torch.rand(N, self.V)
        self.starts = torch.zeros(N, dtype=torch.uint8)
        self.starts[(self.T // 2) * self.B] = 1  # one episode boundary, as in qs-bench nn
        self.h0, self.c0 = torch.zeros(self.B, self.H), torch.zeros(self.B, self.H)
        self.actions = torch.randint(0, A, (N,))
        self.old_logp = torch.full((N,), -1.79)
        self.adv, self.ret = torch.randn(N), torch.randn(N)
        self.act_inputs = {}

    def train(self):
        t0 = time.perf_counter()
        self.opt.zero_grad()
        logits, values, _, _ = self.model(self.obs, self.av, self.starts, self.h0, self.c0, self.T, self.B)
        loss, _ = ppo_loss(logits, values, self.actions, self.old_logp, self.adv, self.ret)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.model.parameters(), 0.5)
        self.opt.step()
        return time.perf_counter() - t0

    def act(self, k):
        if k not in self.act_inputs:
            self.act_inputs[k] = (torch.randint(0, 256, (k, 3, self.S, self.S), dtype=torch.uint8),
                                  torch.rand(k, self.V), torch.zeros(k, dtype=torch.uint8),
                                  torch.zeros(k, self.H), torch.zeros(k, self.H))
        o, a, st, h, c = self.act_inputs[k]
        t0 = time.perf_counter()
        with torch.no_grad():
            for _ in range(self.act_calls):
                logits, values, h, c = self.model(o, a, st, h, c, 1, k)
                torch.distributions.Categorical(logits=logits).sample()
        return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--seqs", type=int, default=16)
    ap.add_argument("--steps", type=int, default=64)
    ap.add_argument("--act-calls", type=int, default=20)
    ap.add_argument("--serve", action="store_true")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    b = Bench(args.seqs, args.steps, args.act_calls)
    b.train(), b.act(1), b.act(16)  # warm-up
    if args.serve:
        print("ready", flush=True)
        for line in sys.stdin:
            cmd = line.split()
            if not cmd or cmd[0] == "quit":
                break
            t = b.train() if cmd[0] == "train" else b.act(int(cmd[1]))
            print(f"seconds {t:.9f}", flush=True)
        return
    print(f"train_samples_per_s {b.N / statistics.median(b.train() for _ in range(args.reps)):.3f}", flush=True)
    for k in (1, 16):
        t = statistics.median(b.act(k) for _ in range(args.reps))
        print(f"act_steps_per_s_b{k} {k * args.act_calls / t:.3f}", flush=True)


if __name__ == "__main__":
    main()
