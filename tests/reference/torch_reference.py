#!/usr/bin/python3
"""Writes the PyTorch golden file that tests/learner/golden_test.cpp compares our network with.

  /usr/bin/python3 tests/reference/torch_reference.py --weights INIT.bin --out tests/reference/golden_policy.bin

INIT.bin comes from qs_export_reference_weights (our reduced-width network and its initial
parameters). This script builds the same network in PyTorch (tests/reference/torch_policy.py),
loads those parameters, makes a small time-major minibatch (episode starts inside it, PPO
inputs with ratios on both sides of the clip range), and records in float64:
  * logits, values and the final LSTM state,
  * the PPO loss and its parts, the gradient of every parameter (in our layout), its global norm,
  * three PPO steps (loss, backward, clip_grad_norm_ 0.5, Adam lr 1e-3 eps 1e-5) and the
    parameters after them.
Everything is deterministic (torch.manual_seed); the file is about 0.5 MB.
"""
import argparse

import torch

from torch_policy import TorchPolicy, config_from, images_read, ppo_loss, read_tensor_file, write_tensor_file

STEPS, BATCH = 5, 2
CLIP, VF, ENT, MAX_NORM, LR, ADAM_EPS, ADAM_STEPS = 0.2, 0.5, 0.01, 0.5, 1e-3, 1e-5, 3


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--weights", required=True, help="QSTENSOR1 file from qs_export_reference_weights")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()

    init = read_tensor_file(args.weights)
    cfg = config_from(init["config"])
    torch.manual_seed(1234)
    model = TorchPolicy(cfg).double()
    model.load_flat(init["params"])
    assert torch.equal(model.flat().float(), init["params"]), "layout conversion does not round-trip"

    S, V, A, N = cfg["image_size"], cfg["action_vector_size"], cfg["n_actions"], STEPS * BATCH
    H = cfg["lstm_hidden"] * (2 if cfg.get("critic_lstm", 0) else 1)  # the recurrent state's width
    obs = torch.randint(0, 256, (N, len(images_read(cfg)), S, S), dtype=torch.uint8)
    av = torch.rand(N, V, dtype=torch.float32)
    starts = torch.zeros(N, dtype=torch.uint8)
    starts[0 * BATCH + 1] = 1  # sequence 1 begins an episode at step 0
    starts[3 * BATCH + 0] = 1  # sequence 0 begins a new one at step 3
    h0 = (torch.rand(BATCH, H) - 0.5).float()
    c0 = (torch.rand(BATCH, H) - 0.5).float()
    actions = torch.randint(0, A, (N,), dtype=torch.int32)
    advantages = torch.randn(N).float()
    returns = torch.randn(N).float()

    def run(model):
        return model(obs, av.double(), starts, h0.double(), c0.double(), STEPS, BATCH)

    with torch.no_grad():
        logits, values, hT, cT = run(model)
        logp = torch.distributions.Categorical(logits=logits).log_prob(actions.long())
    # Behaviour log-probabilities off by up to ±0.4: ratios from 0.67 to 1.5, so both branches of
    # the clipped objective appear.
    old_logp = (logp + (torch.rand(N, dtype=torch.float64) - 0.5) * 0.8).float()

    def loss_of(model):
        lg, v, _, _ = run(model)
        return ppo_loss(lg, v, actions.long(), old_logp.double(), advantages.double(), returns.double(), CLIP, VF, ENT)

    model.zero_grad()
    loss, parts = loss_of(model)
    loss.backward()
    grads = model.flat(grads=True)
    grad_norm = grads.norm()

    opt = torch.optim.Adam(model.parameters(), lr=LR, eps=ADAM_EPS)
    adam_losses = []
    for _ in range(ADAM_STEPS):
        opt.zero_grad()
        loss, _ = loss_of(model)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), MAX_NORM)
        opt.step()
        adam_losses.append(loss.item())

    write_tensor_file(args.out, {
        "config": init["config"],
        "shape": torch.tensor([STEPS, BATCH], dtype=torch.int64),
        "hyper": torch.tensor([CLIP, VF, ENT, MAX_NORM, LR, ADAM_EPS, ADAM_STEPS], dtype=torch.float64),
        "params": init["params"],
        "obs": obs, "action_vec": av, "episode_start": starts, "h0": h0, "c0": c0,
        "actions": actions, "old_logp": old_logp, "advantages": advantages, "returns": returns,
        "logits": logits.float(), "values": values.float(), "final_h": hT.float(), "final_c": cT.float(),
        "loss": torch.tensor(parts, dtype=torch.float64),
        "grads": grads.float(), "grad_norm": grad_norm.reshape(1),
        "adam_losses": torch.tensor(adam_losses, dtype=torch.float64),
        "params_after_adam": model.flat().float(),
    })
    print(f"wrote {args.out}: {N} samples, {grads.numel()} parameters, loss {parts[0]:.6f}, "
          f"clip fraction {parts[5]:.2f}, grad norm {grad_norm.item():.4f}")


if __name__ == "__main__":
    main()
