#!/usr/bin/env python3
"""Writes tests/agent/data/world_model_reference.json: one loss of a small
agent::WorldModel (64 px, one channel, flows on prior and posterior,
continuation head, an episode boundary inside the chunk) computed in PyTorch
by tools/bench/train_step_torch.py, with its weights, inputs, losses and all
parameter gradients, for tests/agent/test_world_model_reference.cpp.

    /usr/bin/python3 tests/agent/data/make_reference.py
"""
import json
import os
import sys

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tools", "bench"))
import train_step_torch as wm  # noqa: E402


def small_config():
    return dict(image_size=64, channels=1, action_dim=2, belief=8, stoch=4, hidden=8, cnn_depth=2, flow_steps=2,
                flow_hidden=8, free_nats=0.0, kl_scale=1.0, recon_scale=1.0, reward_scale=1.0, reward_symlog=1,
                continuation=1, cont_scale=1.0, terminal_weight=5.0, reward_layers=2, reward_units=8)


def flat(t, digits=6):
    return [float(f"{v:.{digits}g}") for v in t.detach().reshape(-1).tolist()]


def rounded(t):
    """t as stored in the JSON (6 significant digits), so both sides compute on the same numbers."""
    return torch.tensor(flat(t), dtype=torch.float32).reshape(t.shape)


def main():
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(1234)
    cfg = small_config()
    T, B = 4, 2
    p, bufs = wm.init_params(cfg, gen)
    p = {n: rounded(t).requires_grad_(True) for n, t in p.items()}
    batch = wm.random_batch(cfg, T, B, gen)
    batch["actions"], batch["rewards"] = rounded(batch["actions"]), rounded(batch["rewards"])
    noise = rounded(torch.randn(T, B, cfg["stoch"], generator=gen))
    loss, recon, reward, kl, cont = wm.loss_fn(p, bufs, cfg, batch, noise)
    loss.backward()
    out = {
        "config": cfg,
        "chunk": T,
        "batch": B,
        "params": {n: {"shape": list(t.shape), "data": flat(t)} for n, t in p.items()},
        "buffers": bufs,
        "inputs": {"images": batch["images"].reshape(-1).tolist(), "actions": flat(batch["actions"]),
                   "rewards": flat(batch["rewards"]), "first": batch["first"].reshape(-1).int().tolist(),
                   "terminal": batch["terminal"].reshape(-1).int().tolist(), "noise": flat(noise)},
        "outputs": {"loss": float(loss), "recon": float(recon), "reward": float(reward), "kl": float(kl),
                    "cont": float(cont)},
        "grads": {n: flat(t.grad, 5) for n, t in p.items()},  # the test allows 1e-3 of each tensor's max
    }
    path = os.path.join(HERE, "world_model_reference.json")
    with open(path, "w") as f:
        json.dump(out, f)
    print(f"wrote {path}: loss {float(loss):.6f}, {os.path.getsize(path)} bytes")


if __name__ == "__main__":
    main()
