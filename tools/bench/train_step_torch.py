#!/usr/bin/env python3
"""PyTorch twin of egads' benchmark world model (include/egads/bench/train_step.h).

Same parameter names, shapes and maths as BenchWorldModel, written
functionally over a dict of named tensors. Used two ways:
  * as a benchmark:  /usr/bin/python3 tools/bench/train_step_torch.py --image-size 64 --threads 2 --json
    prints {"ms_per_step", "gflops", "gflop_per_step", "parts_ms", ...} like egads::bench::RunTrainStep;
  * as a library by tests/nn/data/make_reference.py (small config, reference dump).
"""
import argparse
import json
import math
import time

import torch
import torch.nn.functional as F

HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


def egads_config(image_size=64):
    cfg = dict(image_size=image_size, channels=3, enc_channels=[32, 64, 128, 256], dec_input=1024,
               deconvs=[[128, 5, 2, 0], [64, 5, 2, 0], [32, 6, 2, 0], [3, 6, 2, 0]], action_dim=2, belief=200,
               stoch=30, hidden=200, reward_hidden=[400, 400], flow_steps=5, flow_hidden=128, free_nats=3.0)
    if image_size == 128:
        cfg["deconvs"] = [[128, 5, 2, 0], [64, 5, 2, 0], [32, 6, 2, 0], [16, 6, 2, 0], [3, 6, 2, 2]]
    return cfg


def embed_dim(cfg):
    s = cfg["image_size"]
    for _ in cfg["enc_channels"]:
        s = (s - 4) // 2 + 1
    return cfg["enc_channels"][-1] * s * s


def param_shapes(cfg):
    """(name, shape) in the order BenchWorldModel registers them."""
    out = []
    cin = cfg["channels"]
    for i, c in enumerate(cfg["enc_channels"]):
        out += [(f"encoder.conv{i}.weight", (c, cin, 4, 4)), (f"encoder.conv{i}.bias", (c,))]
        cin = c
    S, A, H, Bl, E = cfg["stoch"], cfg["action_dim"], cfg["hidden"], cfg["belief"], embed_dim(cfg)

    def lin(name, i, o):
        return [(name + ".weight", (o, i)), (name + ".bias", (o,))]

    out += lin("rssm.fc_input", S + A, H)
    out += [("rssm.gru.weight_ih", (3 * Bl, H)), ("rssm.gru.weight_hh", (3 * Bl, Bl)),
            ("rssm.gru.bias_ih", (3 * Bl,)), ("rssm.gru.bias_hh", (3 * Bl,))]
    out += lin("rssm.fc_prior", Bl, H) + lin("rssm.fc_prior_out", H, 2 * S)
    out += lin("rssm.fc_post", Bl + E, H) + lin("rssm.fc_post_out", H, 2 * S)
    FH = cfg["flow_hidden"]
    for flow in ("prior_flow", "post_flow"):
        for k in range(cfg["flow_steps"]):
            p = f"{flow}.steps.{k}."
            out += [(p + "lu.lower", (S, S)), (p + "lu.upper", (S, S)), (p + "lu.log_s", (S,)), (p + "lu.bias", (S,))]
            c = p + "coupling.conditioner."
            out += lin(c + "in", S + Bl, FH) + lin(c + "fc1", FH, FH) + lin(c + "fc2", FH, FH) + lin(c + "out", FH, 2 * S)
    out += lin("decoder.fc", Bl + S, cfg["dec_input"])
    cin = cfg["dec_input"]
    for i, (o, k, _, _) in enumerate(cfg["deconvs"]):
        out += [(f"decoder.deconv{i}.weight", (cin, o, k, k)), (f"decoder.deconv{i}.bias", (o,))]
        cin = o
    prev = Bl + S
    for i, h in enumerate(cfg["reward_hidden"] + [1]):
        out += lin(f"reward.layers.{i}", prev, h)
        prev = h
    return out


def init_params(cfg, gen):
    """PyTorch-default-like uniform init, LU pieces small; plus fixed buffers (permutations)."""
    params = {}
    for name, shape in param_shapes(cfg):
        if name.endswith(("lu.lower", "lu.upper")):
            t = torch.randn(shape, generator=gen) * (0.3 / math.sqrt(shape[0]))
        elif name.endswith("lu.log_s"):
            t = torch.randn(shape, generator=gen) * 0.05
        elif name.endswith("lu.bias"):
            t = torch.zeros(shape)
        else:
            if ".gru." in name:
                fan_in = cfg["belief"]
            elif name.startswith("decoder.deconv"):
                w_shape = dict(param_shapes(cfg))[name.rsplit(".", 1)[0] + ".weight"]
                fan_in = w_shape[1] * w_shape[2] * w_shape[3]
            else:
                w_shape = dict(param_shapes(cfg))[name.rsplit(".", 1)[0] + ".weight"]
                fan_in = int(torch.tensor(w_shape[1:]).prod())
            b = 1.0 / math.sqrt(fan_in)
            t = (torch.rand(shape, generator=gen) * 2 - 1) * b
        params[name] = t.float().requires_grad_(True)
    buffers = {}
    S = cfg["stoch"]
    for flow in ("prior_flow", "post_flow"):
        for k in range(cfg["flow_steps"]):
            p = f"{flow}.steps.{k}."
            buffers[p + "perm"] = torch.randperm(S, generator=gen).tolist()
            buffers[p + "lu.P"] = torch.randperm(S, generator=gen).tolist()
    return params, buffers


FLOPS = [0.0]  # forward GEMM/conv flops of the last model call


def linear(x, p, name):
    w = p[name + ".weight"]
    FLOPS[0] += 2.0 * x.shape[0] * w.shape[0] * w.shape[1]
    return F.linear(x, w, p[name + ".bias"])


def lu_weight(p, bufs, pre, S):
    eye = torch.eye(S)
    L = torch.tril(p[pre + "lower"], -1) + eye
    U = torch.triu(p[pre + "upper"], 1) + torch.diag(torch.exp(p[pre + "log_s"]))
    P = torch.zeros(S, S)
    P[torch.arange(S), torch.tensor(bufs[pre + "P"])] = 1.0
    return P @ L @ U


def coupling_st(p, pre, src, ctx, parity, S):
    m = torch.tensor([1.0 if i % 2 == parity else 0.0 for i in range(S)])
    inp = torch.cat([src * m, ctx], 1)
    c = pre + "conditioner."
    h = F.elu(linear(inp, p, c + "in"))
    h = h + linear(F.elu(linear(h, p, c + "fc1")), p, c + "fc2")
    st = linear(F.elu(h), p, c + "out")
    s = torch.tanh(st[:, :S]) * (1 - m)
    t = st[:, S:] * (1 - m)
    return s, t


def flow_forward(p, bufs, flow, cfg, x, ctx):
    S = cfg["stoch"]
    logdet = torch.zeros(x.shape[0])
    for k in range(cfg["flow_steps"]):
        pre = f"{flow}.steps.{k}."
        x = x[:, bufs[pre + "perm"]]
        W = lu_weight(p, bufs, pre + "lu.", S)
        x = F.linear(x, W, p[pre + "lu.bias"])
        logdet = logdet + p[pre + "lu.log_s"].sum()
        s, t = coupling_st(p, pre + "coupling.", x, ctx, k % 2, S)
        x = x * torch.exp(s) + t
        logdet = logdet + s.sum(1)
    return x, logdet


def flow_inverse(p, bufs, flow, cfg, y, ctx):
    S = cfg["stoch"]
    logdet = torch.zeros(y.shape[0])
    for k in reversed(range(cfg["flow_steps"])):
        pre = f"{flow}.steps.{k}."
        s, t = coupling_st(p, pre + "coupling.", y, ctx, k % 2, S)
        y = (y - t) * torch.exp(-s)
        logdet = logdet - s.sum(1)
        W = lu_weight(p, bufs, pre + "lu.", S)
        y = F.linear(y - p[pre + "lu.bias"], torch.linalg.inv(W))
        logdet = logdet - p[pre + "lu.log_s"].sum()
        perm = bufs[pre + "perm"]
        inv = [0] * S
        for i, j in enumerate(perm):
            inv[j] = i
        y = y[:, inv]
    return y, logdet


def normal_logprob(x, mean, std):
    z = (x - mean) / std
    return (-0.5 * z * z - torch.log(std) - HALF_LOG_2PI).sum(-1)


def split(ms, S):
    return ms[:, :S], F.softplus(ms[:, S:]) + 0.1


def encode(p, cfg, images):
    x = images
    for i in range(len(cfg["enc_channels"])):
        w = p[f"encoder.conv{i}.weight"]
        x = F.relu(F.conv2d(x, w, p[f"encoder.conv{i}.bias"], stride=2))
        FLOPS[0] += 2.0 * x.numel() * w.shape[1] * w.shape[2] * w.shape[3]
    return x.reshape(images.shape[0], -1)


def rssm(p, bufs, cfg, embed, actions, noise):
    T, B = actions.shape[0], actions.shape[1]
    S = cfg["stoch"]
    h = torch.zeros(B, cfg["belief"])
    s = torch.zeros(B, S)
    hs, ss, kls = [], [], []
    for t in range(T):
        x = F.elu(linear(torch.cat([s, actions[t]], 1), p, "rssm.fc_input"))
        FLOPS[0] += 2.0 * B * 3 * cfg["belief"] * (x.shape[1] + cfg["belief"])
        h = torch._VF.gru_cell(x, h, p["rssm.gru.weight_ih"], p["rssm.gru.weight_hh"], p["rssm.gru.bias_ih"],
                               p["rssm.gru.bias_hh"])
        pm, pstd = split(linear(F.elu(linear(h, p, "rssm.fc_prior")), p, "rssm.fc_prior_out"), S)
        e_t = embed[t * B:(t + 1) * B]
        qm, qstd = split(linear(F.elu(linear(torch.cat([h, e_t], 1), p, "rssm.fc_post")), p, "rssm.fc_post_out"), S)
        s0 = qm + qstd * noise[t]
        s, ld_q = flow_forward(p, bufs, "post_flow", cfg, s0, h)
        log_q = normal_logprob(s0, qm, qstd) - ld_q
        z0, ld_p = flow_inverse(p, bufs, "prior_flow", cfg, s, h)
        log_p = normal_logprob(z0, pm, pstd) + ld_p
        kls.append(log_q - log_p)
        hs.append(h)
        ss.append(s)
    feat = torch.cat([torch.stack(hs, 0).reshape(T * B, -1), torch.stack(ss, 0).reshape(T * B, -1)], 1)
    return feat, torch.stack(kls, 0)


def heads(p, cfg, feat, images, rewards, kl):
    T, B = rewards.shape
    d = linear(feat, p, "decoder.fc").reshape(T * B, cfg["dec_input"], 1, 1)
    n = len(cfg["deconvs"])
    for i, (_, k, st, pad) in enumerate(cfg["deconvs"]):
        w = p[f"decoder.deconv{i}.weight"]
        FLOPS[0] += 2.0 * d.numel() * w.shape[1] * w.shape[2] * w.shape[3]
        d = F.conv_transpose2d(d, w, p[f"decoder.deconv{i}.bias"], stride=st, padding=pad)
        if i + 1 < n:
            d = F.relu(d)
    assert d.shape == images.shape, (d.shape, images.shape)
    recon = 0.5 * ((d - images) ** 2).reshape(T * B, -1).sum(1).mean()
    r_pred = linear(feat, p, "reward.layers.0")
    for i in range(1, len(cfg["reward_hidden"]) + 1):
        r_pred = linear(F.elu(r_pred), p, f"reward.layers.{i}")
    reward = 0.5 * ((r_pred.reshape(T, B) - rewards) ** 2).mean()
    klv = torch.clamp(kl, min=cfg["free_nats"]).mean()
    return recon + reward + klv, recon, reward, klv


def loss_fn(p, bufs, cfg, images, actions, rewards, noise):
    embed = encode(p, cfg, images)
    feat, kl = rssm(p, bufs, cfg, embed, actions, noise)
    return heads(p, cfg, feat, images, rewards, kl)


def bench(image_size, threads, batch, seq, repeats):
    torch.set_num_threads(threads)
    gen = torch.Generator().manual_seed(1)
    cfg = egads_config(image_size)
    p, bufs = init_params(cfg, gen)
    opt = torch.optim.Adam(list(p.values()), lr=1e-3, eps=1e-7)
    T, B = seq, batch
    images = torch.rand(T * B, 3, image_size, image_size, generator=gen) - 0.5
    actions = torch.rand(T, B, 2, generator=gen) * 2 - 1
    rewards = torch.randn(T, B, generator=gen)
    noise = torch.randn(T, B, cfg["stoch"], generator=gen)
    parts = [0.0] * 5
    steps = []
    loss_v = 0.0
    fwd_flops = 0.0
    for step in range(repeats + 1):
        t0 = time.perf_counter()
        FLOPS[0] = 0.0
        embed = encode(p, cfg, images)
        t1 = time.perf_counter()
        feat, kl = rssm(p, bufs, cfg, embed, actions, noise)
        t2 = time.perf_counter()
        loss, _, _, _ = heads(p, cfg, feat, images, rewards, kl)
        t3 = time.perf_counter()
        opt.zero_grad()
        loss.backward()
        t4 = time.perf_counter()
        torch.nn.utils.clip_grad_norm_(list(p.values()), 100.0)
        opt.step()
        t5 = time.perf_counter()
        loss_v = float(loss)
        fwd_flops = FLOPS[0]
        if step == 0:
            continue
        for i, (a, b) in enumerate([(t0, t1), (t1, t2), (t2, t3), (t3, t4), (t4, t5)]):
            parts[i] += (b - a) * 1e3
        steps.append((t5 - t0) * 1e3)
    ms = sum(steps) / repeats
    # Backward costs two forward GEMMs per layer (inputs and weights), except
    # the first conv, whose input (the images) needs no gradient.
    w0 = p["encoder.conv0.weight"]
    s0 = (image_size - 4) // 2 + 1
    first = 2.0 * T * B * w0.shape[0] * s0 * s0 * w0.shape[1] * 16
    flop = 3.0 * fwd_flops - first
    names = ["encoder", "rssm", "decoder_and_losses", "backward", "adam"]
    return {"image_size": image_size, "threads": threads, "batch": batch, "seq": seq, "repeats": repeats,
            "ms_per_step": ms, "gflop_per_step": flop / 1e9, "gflops": flop / 1e9 / (ms / 1e3), "loss": loss_v,
            "steps_ms": steps, "parts_ms": {n: v / repeats for n, v in zip(names, parts)},
            "torch_version": torch.__version__}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--image-size", type=int, default=64, choices=[64, 128])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--seq", type=int, default=32)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    r = bench(a.image_size, a.threads, a.batch, a.seq, a.repeats)
    if a.json:
        print(json.dumps(r))
    else:
        print(f"pytorch {r['torch_version']}: {r['ms_per_step']:.1f} ms/step, {r['gflops']:.1f} GFLOP/s "
              f"({r['gflop_per_step']:.1f} GFLOP/step) parts {r['parts_ms']}")


if __name__ == "__main__":
    main()
