"""PyTorch twin of qs::nn::PolicyNet (common/nn/policy_net.h), for the golden file and the benchmark.

Same architecture, same equations, PyTorch's own layers. Parameters are exchanged in our layout
(one flat float32 buffer, tensors in PolicyNet's order); the only differences from PyTorch's
state_dict are the channels-last convolution weights ([OC, K, K, IC] ours, [OC, IC, K, K] torch)
and the encoder FC's input order ((y, x, c) ours, (c, y, x) torch), converted here.

Run with Debian's interpreter: /usr/bin/python3 (python3-torch), not a pyenv python.
"""
import math
import struct

import torch
import torch.nn as nn
import torch.nn.functional as F

CONFIG_FIELDS = ["image_size", "conv1_channels", "conv2_channels", "conv3_channels", "encoder_features",
                 "action_vector_size", "action_features", "lstm_hidden", "head_hidden", "n_actions", "init_seed",
                 "head_hidden_first", "critic_lstm", "use_depth", "use_local_map", "use_global_map",
                 "use_action_vector"]
# Fields a golden file written before them lacks, and their value then.
CONFIG_DEFAULTS = dict(head_hidden_first=0, critic_lstm=0, use_depth=1, use_local_map=1, use_global_map=1,
                       use_action_vector=1)
THESIS = dict(image_size=84, conv1_channels=32, conv2_channels=64, conv3_channels=64, encoder_features=256,
              action_vector_size=9, action_features=64, lstm_hidden=256, head_hidden=64, n_actions=6, init_seed=1,
              head_hidden_first=0, critic_lstm=0, use_depth=1, use_local_map=1, use_global_map=1,
              use_action_vector=1)
IMAGES = ["depth", "local", "global"]
IMAGE_SWITCHES = ["use_depth", "use_local_map", "use_global_map"]


def config_from(values):
    """A config dict from a file's config vector (fields it lacks take CONFIG_DEFAULTS)."""
    cfg = dict(CONFIG_DEFAULTS)
    cfg.update(zip(CONFIG_FIELDS, [int(v) for v in values]))
    return cfg


def images_read(cfg):
    """The image names the network reads (its observation switches), in order."""
    return [name for name, switch in zip(IMAGES, IMAGE_SWITCHES) if cfg.get(switch, 1)]


def conv_out(size, k, s):
    return (size - k) // s + 1


class Encoder(nn.Module):
    def __init__(self, cfg):
        super().__init__()
        c1, c2, c3 = cfg["conv1_channels"], cfg["conv2_channels"], cfg["conv3_channels"]
        self.conv1 = nn.Conv2d(1, c1, 8, 4)
        self.conv2 = nn.Conv2d(c1, c2, 4, 2)
        self.conv3 = nn.Conv2d(c2, c3, 3, 1)
        o = conv_out(conv_out(conv_out(cfg["image_size"], 8, 4), 4, 2), 3, 1)
        self.out_hw, self.out_c = o, c3
        self.fc = nn.Linear(c3 * o * o, cfg["encoder_features"])

    def forward(self, x):  # x [N, 1, S, S] in [0, 1]
        x = F.relu(self.conv1(x))
        x = F.relu(self.conv2(x))
        x = F.relu(self.conv3(x))
        return F.relu(self.fc(x.flatten(1)))


class TorchPolicy(nn.Module):
    def __init__(self, cfg):
        super().__init__()
        self.cfg = cfg
        # An input the observation switches turn off has no branch (as in PolicyNet).
        self.images = images_read(cfg)
        self.encoders = nn.ModuleList([Encoder(cfg) for _ in self.images])
        self.action_fc = (nn.Linear(cfg["action_vector_size"], cfg["action_features"])
                          if cfg.get("use_action_vector", 1) else None)
        concat = len(self.images) * cfg["encoder_features"] + (cfg["action_features"] if self.action_fc else 0)
        H, Hh, P = cfg["lstm_hidden"], cfg["head_hidden"], cfg.get("head_hidden_first", 0)
        self.lstm = nn.LSTM(concat, H)
        # sb3-contrib's enable_critic_lstm: the critic's own LSTM; the state is [h_actor, h_critic].
        self.critic_lstm = nn.LSTM(concat, H) if cfg.get("critic_lstm", 0) else None
        # net_arch [P, Hh]: a first hidden layer in each head.
        self.actor_fc0 = nn.Linear(H, P) if P else None
        self.critic_fc0 = nn.Linear(H, P) if P else None
        self.actor_fc1 = nn.Linear(P or H, Hh)
        self.actor_out = nn.Linear(Hh, cfg["n_actions"])
        self.critic_fc1 = nn.Linear(P or H, Hh)
        self.critic_out = nn.Linear(Hh, 1)

    def features(self, obs, av):
        """obs uint8 [N, C, S, S] (the C images read, in order), av [N, V] -> LSTM input [N, C F + E]."""
        x = obs.to(self.lstm.weight_ih_l0.dtype) / 255.0
        feats = [enc(x[:, k:k + 1]) for k, enc in enumerate(self.encoders)]
        if self.action_fc is not None:
            feats.append(F.relu(self.action_fc(av)))
        return torch.cat(feats, dim=1)

    def forward(self, obs, av, starts, h0, c0, steps, batch):
        """Time-major minibatch (row t * batch + b). starts [N] zero the state entering that step.
        Returns logits [N, A], values [N], (h, c) after the last step ([h_actor, h_critic] with a
        critic LSTM)."""
        z = self.features(obs, av).view(steps, batch, -1)
        keep = (1 - starts.to(z.dtype)).view(steps, batch, 1)
        H = self.cfg["lstm_hidden"]
        hs, (h, c) = self.recurrent(self.lstm, z, keep, h0[:, :H], c0[:, :H], steps, batch)
        vs = hs
        if self.critic_lstm is not None:
            vs, (hv, cv) = self.recurrent(self.critic_lstm, z, keep, h0[:, H:], c0[:, H:], steps, batch)
            h, c = torch.cat([h, hv], dim=1), torch.cat([c, cv], dim=1)
        actor_in = F.relu(self.actor_fc0(hs)) if self.actor_fc0 is not None else hs
        critic_in = F.relu(self.critic_fc0(vs)) if self.critic_fc0 is not None else vs
        logits = self.actor_out(F.relu(self.actor_fc1(actor_in)))
        values = self.critic_out(F.relu(self.critic_fc1(critic_in))).squeeze(1)
        return logits, values, h, c

    def recurrent(self, lstm, z, keep, h, c, steps, batch):
        """One LSTM over the sequence with the episode-start masks: (outputs [N, H], (h, c))."""
        if torch.all(keep[1:] == 1):  # no reset after step 0: one LSTM call (SB3 RecurrentPPO's fast path)
            h, c = h * keep[0], c * keep[0]
            out, (hn, cn) = lstm(z, (h.unsqueeze(0), c.unsqueeze(0)))
            h, c = hn[0], cn[0]
        else:  # step by step, masking the state (SB3's and CleanRL's way)
            outs = []
            for t in range(steps):
                h, c = h * keep[t], c * keep[t]
                o, (hn, cn) = lstm(z[t:t + 1], (h.unsqueeze(0), c.unsqueeze(0)))
                h, c = hn[0], cn[0]
                outs.append(o[0])
            out = torch.stack(outs)
        return out.reshape(steps * batch, -1), (h, c)

    # --- our flat layout -----------------------------------------------------------------------
    def layout(self):
        """[(name, our shape, torch parameter, to_ours, from_ours)] in PolicyNet's order."""
        out = []
        for name, enc in zip(self.images, self.encoders):
            for conv_name in ["conv1", "conv2", "conv3"]:
                conv = getattr(enc, conv_name)
                oc, ic, k, _ = conv.weight.shape
                out.append((f"{name}.{conv_name}.weight", (oc, k, k, ic), conv.weight,
                            lambda t: t.permute(0, 2, 3, 1), lambda t: t.permute(0, 3, 1, 2)))
                out.append((f"{name}.{conv_name}.bias", (oc,), conv.bias, None, None))
            o, c3, fo = enc.out_hw, enc.out_c, enc.fc.out_features
            out.append((f"{name}.fc.weight", (fo, o * o * c3), enc.fc.weight,
                        lambda t, o=o, c3=c3, fo=fo: t.view(fo, c3, o, o).permute(0, 2, 3, 1).reshape(fo, -1),
                        lambda t, o=o, c3=c3, fo=fo: t.view(fo, o, o, c3).permute(0, 3, 1, 2).reshape(fo, -1)))
            out.append((f"{name}.fc.bias", (fo,), enc.fc.bias, None, None))
        plain = []
        if self.action_fc is not None:
            plain += [("action.fc.weight", self.action_fc.weight), ("action.fc.bias", self.action_fc.bias)]
        for prefix, lstm in [("lstm", self.lstm), ("critic_lstm", self.critic_lstm)]:
            if lstm is not None:
                plain += [(f"{prefix}.weight_ih", lstm.weight_ih_l0), (f"{prefix}.weight_hh", lstm.weight_hh_l0),
                          (f"{prefix}.bias_ih", lstm.bias_ih_l0), (f"{prefix}.bias_hh", lstm.bias_hh_l0)]
        for prefix, fc0, fc1, out_layer in [("actor", self.actor_fc0, self.actor_fc1, self.actor_out),
                                            ("critic", self.critic_fc0, self.critic_fc1, self.critic_out)]:
            if fc0 is not None:
                plain += [(f"{prefix}.fc0.weight", fc0.weight), (f"{prefix}.fc0.bias", fc0.bias)]
            plain += [(f"{prefix}.fc1.weight", fc1.weight), (f"{prefix}.fc1.bias", fc1.bias),
                      (f"{prefix}.out.weight", out_layer.weight), (f"{prefix}.out.bias", out_layer.bias)]
        out += [(n, tuple(p.shape), p, None, None) for n, p in plain]
        return out

    def num_params(self):
        return sum(math.prod(shape) for _, shape, _, _, _ in self.layout())

    def load_flat(self, flat):
        """Loads our flat buffer (1-D tensor) into the torch parameters."""
        assert flat.numel() == self.num_params(), (flat.numel(), self.num_params())
        off = 0
        with torch.no_grad():
            for name, shape, p, _, from_ours in self.layout():
                n = math.prod(shape)
                t = flat[off:off + n].view(shape).to(p.dtype)
                p.copy_(from_ours(t) if from_ours else t)
                off += n

    def flat(self, grads=False):
        """Parameters (or their .grad) as our flat buffer."""
        parts = []
        for name, shape, p, to_ours, _ in self.layout():
            t = (p.grad if grads else p).detach()
            parts.append((to_ours(t) if to_ours else t).reshape(-1))
        return torch.cat(parts)


def ppo_loss(logits, values, actions, old_logp, adv, returns, clip=0.2, vf_coef=0.5, ent_coef=0.01):
    """Stable-Baselines3's PPO loss (learner/ppo/ppo_loss.h). Returns the total and its parts."""
    dist = torch.distributions.Categorical(logits=logits)
    logp = dist.log_prob(actions)
    entropy = dist.entropy().mean()
    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    log_ratio = logp - old_logp
    ratio = torch.exp(log_ratio)
    policy = -torch.min(adv * ratio, adv * torch.clamp(ratio, 1 - clip, 1 + clip)).mean()
    value = F.mse_loss(values, returns)
    loss = policy + vf_coef * value - ent_coef * entropy
    with torch.no_grad():
        approx_kl = ((ratio - 1) - log_ratio).mean()
        clip_fraction = ((ratio - 1).abs() > clip).to(ratio.dtype).mean()
    return loss, [loss.item(), policy.item(), value.item(), entropy.item(), approx_kl.item(), clip_fraction.item()]


# --- QSTENSOR1 files (tests/common/nn/tensor_file.h) -------------------------------------------
_DTYPES = {torch.float32: 0, torch.uint8: 1, torch.int32: 2, torch.float64: 3, torch.int64: 4}
_FROM = {v: k for k, v in _DTYPES.items()}
_SIZE = {0: 4, 1: 1, 2: 4, 3: 8, 4: 8}


def read_tensor_file(path):
    with open(path, "rb") as f:
        data = f.read()
    assert data[:10] == b"QSTENSOR1\n", f"{path}: not a QSTENSOR1 file"
    (count,), pos, out = struct.unpack_from("<I", data, 10), 14, {}
    for _ in range(count):
        (n,) = struct.unpack_from("<I", data, pos)
        name = data[pos + 4:pos + 4 + n].decode()
        pos += 4 + n
        dtype, rank = data[pos], struct.unpack_from("<I", data, pos + 1)[0]
        pos += 5
        shape = struct.unpack_from(f"<{rank}q", data, pos)
        pos += 8 * rank
        nbytes = math.prod(shape) * _SIZE[dtype]
        out[name] = torch.frombuffer(bytearray(data[pos:pos + nbytes]), dtype=_FROM[dtype]).reshape(shape)
        pos += nbytes
    return out


def write_tensor_file(path, tensors):
    with open(path, "wb") as f:
        f.write(b"QSTENSOR1\n")
        f.write(struct.pack("<I", len(tensors)))
        for name, t in tensors.items():
            t = t.detach().contiguous()
            f.write(struct.pack("<I", len(name)) + name.encode())
            f.write(struct.pack("<BI", _DTYPES[t.dtype], t.dim()))
            f.write(struct.pack(f"<{t.dim()}q", *t.shape))
            f.write(t.numpy().tobytes())
