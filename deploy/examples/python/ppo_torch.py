#!/usr/bin/env python3
"""Recurrent PPO in plain PyTorch on quadsearch's vector env: what a Python user would write
(docs/python.md). Not a second trainer: qs-train is the project's trainer; this is an example of
the Python API that a researcher can start from.

    PYTHONPATH=build/release/python deploy/examples/python/ppo_torch.py --env-steps 100000 \
        --config single-room --csv runs/py-ppo/curve.csv

The network is the thesis's (thesis Table 3.1, docs/network.md): a NatureCNN per image, FC 64
on the action vector, an LSTM of 256, actor and critic heads of 64. PPO: GAE, clipped loss,
value loss, entropy bonus, gradient clipping, the config's defaults (proto/ppo_config.proto) but
a shorter horizon. Sequence minibatches are whole rollouts of a subset of the
envs, the LSTM state reset where an episode began. Truncated episodes bootstrap from the value
of info["final_obs"] (the vector env resets in the same step). One CSV row per update with the
columns of qs-train's metrics (deploy/analysis/qs-analysis compare-curves reads it); the episode
means are over the episodes that ended in the update (nan, and episodes 0, where none did).
"""
import argparse
import csv
import math
import os
import time

import numpy as np
import torch
import torch.nn as nn

import quadsearch

IMAGES = ("depth", "local_map", "global_map")
COLUMNS = ("update", "env_steps", "episodes", "mean_return", "success_rate", "mean_final_entropy",
           "mean_invalid_actions", "entropy", "approx_kl", "clip_fraction", "explained_variance", "grad_norm",
           "value_loss", "learning_rate", "env_steps_per_s", "policy_loss")


def nature_cnn(size):
    conv = nn.Sequential(nn.Conv2d(1, 32, 8, 4), nn.ReLU(), nn.Conv2d(32, 64, 4, 2), nn.ReLU(),
                         nn.Conv2d(64, 64, 3, 1), nn.ReLU(), nn.Flatten())
    with torch.no_grad():
        n = conv(torch.zeros(1, 1, size, size)).shape[1]
    return nn.Sequential(conv, nn.Linear(n, 256), nn.ReLU())


class Policy(nn.Module):
    def __init__(self, size, num_actions, hidden=256):
        super().__init__()
        self.encoders = nn.ModuleList(nature_cnn(size) for _ in IMAGES)
        self.action_vector = nn.Sequential(nn.Linear(9, 64), nn.ReLU())
        self.lstm = nn.LSTM(3 * 256 + 64, hidden)
        self.actor = nn.Sequential(nn.Linear(hidden, 64), nn.Tanh(), nn.Linear(64, num_actions))
        self.critic = nn.Sequential(nn.Linear(hidden, 64), nn.Tanh(), nn.Linear(64, 1))

    def features(self, obs):
        """obs: dict of [B, ...] tensors (images uint8) -> [B, 832]."""
        parts = [enc(obs[name].unsqueeze(1).float() / 255.0) for enc, name in zip(self.encoders, IMAGES)]
        return torch.cat(parts + [self.action_vector(obs["action_vector"])], dim=1)

    def forward(self, obs, state, episode_start):
        """obs: [T, B, ...]; episode_start: [T, B] (1 where obs[t] is an episode's first, so the
        LSTM state is reset before it); state: (h, c) of [1, B, hidden]. -> logits, value, state."""
        T, B = episode_start.shape
        feats = self.features({k: v.reshape((T * B,) + v.shape[2:]) for k, v in obs.items()}).reshape(T, B, -1)
        h, c = state
        outs = []
        for t in range(T):
            keep = (1.0 - episode_start[t]).view(1, B, 1)
            out, (h, c) = self.lstm(feats[t:t + 1], (h * keep, c * keep))
            outs.append(out)
        out = torch.cat(outs).reshape(T * B, -1)
        return self.actor(out), self.critic(out).squeeze(-1), (h, c)


def as_batch(obs):
    """The env's views as [1, N, ...] tensors (copies: the views change at the next step)."""
    return {k: torch.from_numpy(np.array(v)).unsqueeze(0) for k, v in obs.items()}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default="single-room", help="scenario name or run config .pbtxt")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="config override, repeatable")
    p.add_argument("--env-steps", type=int, default=100000, help="env steps to train for")
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--n-steps", type=int, default=64, help="rollout horizon per env per update")
    p.add_argument("--epochs", type=int, default=2)
    p.add_argument("--minibatches", type=int, default=2, help="sequence minibatches per epoch (envs split)")
    p.add_argument("--lr", type=float, default=2.5e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--clip", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.01)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--seed", type=int, default=1000000, help="world seed base (the config's training worlds)")
    p.add_argument("--env-threads", type=int, default=1)
    p.add_argument("--torch-threads", type=int, default=1)
    p.add_argument("--csv", default="", help="learning curve, one row per update")
    args = p.parse_args()
    if args.envs % args.minibatches:
        p.error("--envs must be a multiple of --minibatches")
    overrides = {}
    for s in args.set:
        key, eq, value = s.partition("=")
        if not eq:
            p.error(f"--set {s}: expected KEY=VALUE")
        overrides[key] = value

    torch.manual_seed(args.seed)
    torch.set_num_threads(args.torch_threads)
    env = quadsearch.make_vec(args.config, num_envs=args.envs, seed=args.seed, threads=args.env_threads,
                              overrides=overrides)
    N, T = args.envs, args.n_steps
    net = Policy(env.single_observation_space["depth"].shape[0], env.single_action_space.n)
    opt = torch.optim.Adam(net.parameters(), lr=args.lr, eps=1e-5)

    writer, out = None, None
    if args.csv:
        os.makedirs(os.path.dirname(os.path.abspath(args.csv)), exist_ok=True)
        out = open(args.csv, "w", newline="")
        out.write(f"# ppo_torch.py --config {args.config} --envs {N} --n-steps {T} "
                  f"{' '.join('--set ' + s for s in args.set)}\n")
        writer = csv.writer(out)
        writer.writerow(COLUMNS)

    obs, _ = env.reset(seed=args.seed)
    hidden = net.lstm.hidden_size
    state = (torch.zeros(1, N, hidden), torch.zeros(1, N, hidden))
    episode_start = torch.ones(N)
    ep_return, ep_invalid = np.zeros(N), np.zeros(N)
    env_steps, update = 0, 0
    while env_steps < args.env_steps:
        t0 = time.time()
        update += 1
        first_state = (state[0].clone(), state[1].clone())
        b_obs = {k: [] for k in obs}
        b_start, b_act, b_logp, b_val, b_rew = [], [], [], [], []
        finished = []  # (return, success, final H_mu, invalid actions) of episodes that ended
        for t in range(T):
            batch = as_batch(obs)
            with torch.no_grad():
                logits, value, state = net(batch, state, episode_start.unsqueeze(0))
            dist = torch.distributions.Categorical(logits=logits)
            action = dist.sample()
            for k in obs:
                b_obs[k].append(batch[k][0])
            b_start.append(episode_start)
            b_act.append(action)
            b_logp.append(dist.log_prob(action))
            b_val.append(value)
            obs, reward, terminated, truncated, info = env.step(action.numpy())
            reward = torch.from_numpy(reward.copy())
            ep_return += reward.numpy()
            ep_invalid += info["invalid"]
            if truncated.any():  # bootstrap a cut-off episode from the value of its last observation
                with torch.no_grad():
                    _, final_value, _ = net(as_batch(info["final_obs"]), state, torch.zeros(1, N))
                reward += args.gamma * final_value * torch.from_numpy(truncated.astype(np.float32))
            done = terminated | truncated
            for k in np.flatnonzero(done):
                finished.append((ep_return[k], info["success"][k], info["mean_entropy"][k], ep_invalid[k]))
                ep_return[k], ep_invalid[k] = 0.0, 0.0
            b_rew.append(reward)
            episode_start = torch.from_numpy(done.astype(np.float32))
        env_steps += N * T
        rollout_s = time.time() - t0

        with torch.no_grad():
            _, next_value, _ = net(as_batch(obs), state, episode_start.unsqueeze(0))
        obs_t = {k: torch.stack(v) for k, v in b_obs.items()}
        starts, actions = torch.stack(b_start), torch.stack(b_act)
        logps, values, rewards = torch.stack(b_logp), torch.stack(b_val), torch.stack(b_rew)
        advantages = torch.zeros(T, N)
        last = torch.zeros(N)
        for t in reversed(range(T)):
            next_v = next_value if t == T - 1 else values[t + 1]
            nonterminal = 1.0 - (episode_start if t == T - 1 else starts[t + 1])
            delta = rewards[t] + args.gamma * next_v * nonterminal - values[t]
            last = delta + args.gamma * args.gae_lambda * nonterminal * last
            advantages[t] = last
        returns = advantages + values

        stats = {k: [] for k in ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "grad_norm")}
        per_mb = N // args.minibatches
        for _ in range(args.epochs):
            for mb in torch.randperm(N).split(per_mb):
                logits, value, _ = net({k: v[:, mb] for k, v in obs_t.items()},
                                       (first_state[0][:, mb], first_state[1][:, mb]), starts[:, mb])
                dist = torch.distributions.Categorical(logits=logits)
                logp = dist.log_prob(actions[:, mb].reshape(-1))
                ratio = torch.exp(logp - logps[:, mb].reshape(-1))
                adv = advantages[:, mb].reshape(-1)
                adv = (adv - adv.mean()) / (adv.std() + 1e-8)
                policy_loss = torch.max(-adv * ratio, -adv * ratio.clamp(1 - args.clip, 1 + args.clip)).mean()
                value_loss = 0.5 * (value - returns[:, mb].reshape(-1)).pow(2).mean()
                entropy = dist.entropy().mean()
                loss = policy_loss + args.vf_coef * value_loss - args.ent_coef * entropy
                opt.zero_grad()
                loss.backward()
                grad_norm = nn.utils.clip_grad_norm_(net.parameters(), args.max_grad_norm)
                with torch.no_grad():
                    log_ratio = logp - logps[:, mb].reshape(-1)
                    stats["approx_kl"].append(((ratio - 1) - log_ratio).mean().item())
                    stats["clip_fraction"].append(((ratio - 1).abs() > args.clip).float().mean().item())
                stats["policy_loss"].append(policy_loss.item())
                stats["value_loss"].append(value_loss.item())
                stats["entropy"].append(entropy.item())
                stats["grad_norm"].append(float(grad_norm))
                opt.step()

        var = returns.var().item()
        explained = float("nan") if var == 0 else 1.0 - (returns - values).var().item() / var
        ep = np.array(finished, dtype=np.float64).reshape(-1, 4)
        mean = (lambda col: float(ep[:, col].mean()) if len(ep) else float("nan"))
        row = {"update": update, "env_steps": env_steps, "episodes": len(ep), "mean_return": mean(0),
               "success_rate": mean(1), "mean_final_entropy": mean(2), "mean_invalid_actions": mean(3),
               "explained_variance": explained, "learning_rate": args.lr,
               "env_steps_per_s": N * T / (time.time() - t0)}
        row.update({k: float(np.mean(v)) for k, v in stats.items()})
        for k in ("policy_loss", "value_loss", "entropy", "approx_kl", "grad_norm"):
            if not math.isfinite(row[k]):
                raise SystemExit(f"update {update}: {k} = {row[k]} is not finite")
        if writer:
            writer.writerow([row[c] for c in COLUMNS])
            out.flush()
        print(f"update {update}  steps {env_steps}  episodes {len(ep)}  return {row['mean_return']:.2f}  "
              f"H_mu {row['mean_final_entropy']:.3f}  pi {row['policy_loss']:+.4f}  v {row['value_loss']:.4f}  "
              f"ent {row['entropy']:.3f}  kl {row['approx_kl']:.4f}  clip {row['clip_fraction']:.3f}  "
              f"ev {explained:+.2f}  {row['env_steps_per_s']:.0f} steps/s (rollout {rollout_s:.1f} s)", flush=True)
    env.close()
    if out:
        out.close()


if __name__ == "__main__":
    main()
