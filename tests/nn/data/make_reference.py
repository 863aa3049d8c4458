#!/usr/bin/env python3
"""Writes tests/nn/data/world_model_reference.json: a small world-model step in
PyTorch (tools/bench/train_step_torch.py) with its weights, inputs, losses and
all parameter gradients, for tests/nn/test_world_model.cpp.

    /usr/bin/python3 tests/nn/data/make_reference.py
"""
import json
import os
import sys

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tools", "bench"))
import train_step_torch as wm  # noqa: E402


def small_config():
    return dict(image_size=16, channels=3, enc_channels=[4, 8], dec_input=16, deconvs=[[8, 5, 2, 0], [3, 8, 2, 0]],
                action_dim=2, belief=8, stoch=4, hidden=8, reward_hidden=[8, 8], flow_steps=2, flow_hidden=8,
                free_nats=-100.0, seq=3, batch=2)


def flat(t):
    return [round(float(v), 8) for v in t.detach().reshape(-1).tolist()]


def main():
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(1234)
    cfg = small_config()
    T, B = cfg["seq"], cfg["batch"]
    p, bufs = wm.init_params(cfg, gen)
    images = torch.rand(T * B, 3, 16, 16, generator=gen) - 0.5
    actions = torch.rand(T, B, 2, generator=gen) * 2 - 1
    rewards = torch.randn(T, B, generator=gen)
    noise = torch.randn(T, B, cfg["stoch"], generator=gen)
    loss, recon, reward, kl = wm.loss_fn(p, bufs, cfg, images, actions, rewards, noise)
    loss.backward()
    out = {
        "config": cfg,
        "params": {n: {"shape": list(t.shape), "data": flat(t)} for n, t in p.items()},
        "buffers": bufs,
        "inputs": {"images": flat(images), "actions": flat(actions), "rewards": flat(rewards), "noise": flat(noise)},
        "outputs": {"loss": float(loss), "recon": float(recon), "reward": float(reward), "kl": float(kl)},
        "grads": {n: flat(t.grad) for n, t in p.items()},
    }
    path = os.path.join(HERE, "world_model_reference.json")
    with open(path, "w") as f:
        json.dump(out, f)
    print(f"wrote {path}: loss {float(loss):.6f}, {os.path.getsize(path)} bytes")


if __name__ == "__main__":
    main()
