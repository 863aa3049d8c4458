#!/usr/bin/env python3
"""PyTorch twin of egads' world model (agent::WorldModel::Loss, src/agent/world_model.cpp).

Same parameter names, shapes and maths as the model the agent trains, written
functionally over a dict of named tensors: conv encoder, RSSM with resets at
episode starts, posterior and prior through normalizing flows (one-sample
KL), decoder, symlog reward head on r_{t-1}, continuation head. Used two ways:
  * as a benchmark:  /usr/bin/python3 tools/bench/train_step_torch.py --image-size 64 --threads 2 --json
    prints {"ms_per_step", "gflops", "gflop_per_step", "parts_ms", ...} like egads::bench::RunTrainStep;
  * as a library by tests/agent/data/make_reference.py (small config, reference dump).
"""
import argparse
import json
import math
import time

import torch
import torch.nn.functional as F

HALF_LOG_2PI = 0.5 * math.log(2.0 * math.pi)


def agent_config(image_size=64):
    """The paper-sized agent (AgentConfig's defaults)."""
    return dict(image_size=image_size, channels=3, action_dim=2, belief=200, stoch=30, hidden=200, cnn_depth=32,
                flow_steps=5, flow_hidden=128, free_nats=3.0, kl_scale=1.0, recon_scale=1.0, reward_scale=1.0,
                reward_symlog=1, continuation=1, cont_scale=1.0, terminal_weight=5.0, reward_layers=2,
                reward_units=400)


def convs(cfg):
    return 5 if cfg["image_size"] == 128 else 4


def embed_dim(cfg):
    s = cfg["image_size"]
    for _ in range(convs(cfg)):
        s = (s - 4) // 2 + 1
    return cfg["cnn_depth"] * (1 << (convs(cfg) - 1)) * s * s


def deconvs(cfg):
    """(out channels, kernel, padding) of the decoder's stride-2 deconvs."""
    d, c = cfg["cnn_depth"], cfg["channels"]
    out = [(4 * d, 5, 0), (2 * d, 5, 0), (d, 6, 0)]
    if cfg["image_size"] == 128:
        out += [(max(1, d // 2), 6, 0), (c, 6, 2)]
    else:
        out += [(c, 6, 0)]
    return out


def param_shapes(cfg):
    """(name, shape) in the order agent::WorldModel registers them."""
    out = []
    cin = cfg["channels"]
    for i in range(convs(cfg)):
        c = cfg["cnn_depth"] << i
        out += [(f"encoder.conv{i}.weight", (c, cin, 4, 4)), (f"encoder.conv{i}.bias", (c,))]
        cin = c
    S, A, H, Bl, E = cfg["stoch"], cfg["action_dim"], cfg["hidden"], cfg["belief"], embed_dim(cfg)

    def lin(name, i, o):
        return [(name + ".weight", (o, i)), (name + ".bias", (o,))]

    def mlp(name, i):
        rows, prev = [], i
        for k, h in enumerate([cfg["reward_units"]] * cfg["reward_layers"] + [1]):
            rows += lin(f"{name}.layers.{k}", prev, h)
            prev = h
        return rows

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
    out += lin("decoder.fc", Bl + S, 32 * cfg["cnn_depth"])
    cin = 32 * cfg["cnn_depth"]
    for i, (o, k, _) in enumerate(deconvs(cfg)):
        out += [(f"decoder.deconv{i}.weight", (cin, o, k, k)), (f"decoder.deconv{i}.bias", (o,))]
        cin = o
    out += mlp("reward", Bl + S)
    if cfg["continuation"]:
        out += mlp("continuation", Bl + S)
    return out


def init_params(cfg, gen):
    """PyTorch-default-like uniform init, LU pieces small; plus fixed buffers (permutations)."""
    shapes = dict(param_shapes(cfg))
    params = {}
    for name, shape in param_shapes(cfg):
        if name.endswith(("lu.lower", "lu.upper")):
            t = torch.randn(shape, generator=gen) * (0.3 / math.sqrt(shape[0]))
        elif name.endswith("lu.log_s"):
            t = torch.randn(shape, generator=gen) * 0.05
        elif name.endswith("lu.bias"):
            t = torch.zeros(shape)
        else:
            w_shape = shapes[name.rsplit(".", 1)[0] + ".weight"] if not name.startswith("rssm.gru") else None
            if w_shape is None:
                fan_in = cfg["belief"]
            elif name.startswith("decoder.deconv"):
                fan_in = w_shape[1] * w_shape[2] * w_shape[3]
            else:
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


def mlp(x, p, name, layers):
    for k in range(layers):
        x = F.elu(linear(x, p, f"{name}.layers.{k}"))
    return linear(x, p, f"{name}.layers.{layers}").reshape(-1)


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


def normal_kl(qm, qs, pm, ps):
    return (torch.log(ps / qs) + (qs * qs + (qm - pm) ** 2) / (2 * ps * ps) - 0.5).sum(-1)


def split(ms, S):
    return ms[:, :S], F.softplus(ms[:, S:]) + 0.1


def symlog(x):
    return torch.sign(x) * torch.log1p(torch.abs(x))


def images_to_float(images_hwc):
    """uint8 (N, S, S, C) -> float (N, C, S, S) in [-0.5, 0.5], as WorldModel::ImagesToVar."""
    return images_hwc.permute(0, 3, 1, 2).float() / 255.0 - 0.5


def encode(p, cfg, images):
    x = images
    for i in range(convs(cfg)):
        w = p[f"encoder.conv{i}.weight"]
        x = F.relu(F.conv2d(x, w, p[f"encoder.conv{i}.bias"], stride=2))
        FLOPS[0] += 2.0 * x.numel() * w.shape[1] * w.shape[2] * w.shape[3]
    return x.reshape(images.shape[0], -1)


def filter_posterior(p, bufs, cfg, embed, actions, first, noise):
    """WorldModel::Filter: features (T*B, belief + stoch) and the KL estimate (T, B)."""
    T, B, A = actions.shape
    S = cfg["stoch"]
    h = torch.zeros(B, cfg["belief"])
    s = torch.zeros(B, S)
    a = torch.zeros(B, A)
    hs, ss, kls = [], [], []
    for t in range(T):
        if t > 0 and bool(first[t].any()):
            keep = (~first[t]).float().reshape(B, 1)
            h, s, a = h * keep, s * keep, a * keep
        x = F.elu(linear(torch.cat([s, a], 1), p, "rssm.fc_input"))
        FLOPS[0] += 2.0 * B * 3 * cfg["belief"] * (x.shape[1] + cfg["belief"])
        h = torch._VF.gru_cell(x, h, p["rssm.gru.weight_ih"], p["rssm.gru.weight_hh"], p["rssm.gru.bias_ih"],
                               p["rssm.gru.bias_hh"])
        e_t = embed[t * B:(t + 1) * B]
        qm, qstd = split(linear(F.elu(linear(torch.cat([h, e_t], 1), p, "rssm.fc_post")), p, "rssm.fc_post_out"), S)
        pm, pstd = split(linear(F.elu(linear(h, p, "rssm.fc_prior")), p, "rssm.fc_prior_out"), S)
        s0 = qm + qstd * noise[t]
        if cfg["flow_steps"] > 0:
            s, ld_q = flow_forward(p, bufs, "post_flow", cfg, s0, h)
            log_q = normal_logprob(s0, qm, qstd) - ld_q
            z0, ld_p = flow_inverse(p, bufs, "prior_flow", cfg, s, h)
            kls.append(log_q - (normal_logprob(z0, pm, pstd) + ld_p))
        else:
            s = s0
            kls.append(normal_kl(qm, qstd, pm, pstd))
        hs.append(h)
        ss.append(s)
        a = actions[t]
    feat = torch.cat([torch.stack(hs, 0).reshape(T * B, -1), torch.stack(ss, 0).reshape(T * B, -1)], 1)
    return feat, torch.stack(kls, 0)


def decode(p, cfg, feat):
    d = linear(feat, p, "decoder.fc").reshape(feat.shape[0], 32 * cfg["cnn_depth"], 1, 1)
    layers = deconvs(cfg)
    for i, (_, _, pad) in enumerate(layers):
        w = p[f"decoder.deconv{i}.weight"]
        FLOPS[0] += 2.0 * d.numel() * w.shape[1] * w.shape[2] * w.shape[3]
        d = F.conv_transpose2d(d, w, p[f"decoder.deconv{i}.bias"], stride=2, padding=pad)
        if i + 1 < len(layers):
            d = F.relu(d)
    return d


def heads(p, cfg, feat, images, rewards, first, terminal, kl):
    """Decoder, reward and continuation heads and the joint loss, as WorldModel::Loss."""
    T, B = rewards.shape
    n = T * B
    d = decode(p, cfg, feat)
    assert d.shape == images.shape, (d.shape, images.shape)
    recon = 0.5 * ((d - images) ** 2).reshape(n, -1).sum(1).mean()
    # r_hat(s_t) ~ r_{t-1}, masked at t = 0 and at episode starts.
    target = torch.zeros(T, B)
    target[1:] = rewards[:-1]
    if cfg["reward_symlog"]:
        target = symlog(target)
    mask = (~first).float()
    mask[0] = 0.0
    head = mlp(feat, p, "reward", cfg["reward_layers"]).reshape(T, B)
    reward = 0.5 * (((head - target) ** 2) * mask).sum() / max(1.0, float(mask.sum()))
    klv = kl.mean()
    loss = (recon * cfg["recon_scale"] + reward * cfg["reward_scale"] +
            torch.clamp(kl, min=cfg["free_nats"]).mean() * cfg["kl_scale"])
    cont = torch.zeros(())
    if cfg["continuation"]:
        logit = mlp(feat, p, "continuation", cfg["reward_layers"])
        y = 1.0 - terminal.reshape(-1).float()
        w = torch.where(terminal.reshape(-1), torch.tensor(float(cfg["terminal_weight"])), torch.tensor(1.0))
        cont = ((F.softplus(logit) - logit * y) * w).mean()
        loss = loss + cont * cfg["cont_scale"]
    return loss, recon, reward, klv, cont


def loss_fn(p, bufs, cfg, batch, noise):
    """batch: images uint8 (T*B, S, S, C), actions (T, B, A), rewards (T, B), first and terminal bool (T, B)."""
    images = images_to_float(batch["images"])
    embed = encode(p, cfg, images)
    feat, kl = filter_posterior(p, bufs, cfg, embed, batch["actions"], batch["first"], noise)
    return heads(p, cfg, feat, images, batch["rewards"], batch["first"], batch["terminal"], kl)


def random_batch(cfg, T, B, gen):
    """Random data shaped like a replay batch: every column starts an episode at t = 0, and the odd
    columns end one (terminal) at T/2 - 1 and start the next at T/2 (RunTrainStep's layout)."""
    px, c = cfg["image_size"], cfg["channels"]
    first = torch.zeros(T, B, dtype=torch.bool)
    terminal = torch.zeros(T, B, dtype=torch.bool)
    first[0] = True
    first[T // 2, 1::2] = True
    terminal[T // 2 - 1, 1::2] = True
    return {"images": torch.randint(0, 256, (T * B, px, px, c), generator=gen, dtype=torch.uint8),
            "actions": torch.rand(T, B, cfg["action_dim"], generator=gen) * 2 - 1,
            "rewards": torch.randn(T, B, generator=gen) * 3, "first": first, "terminal": terminal}


def bench(image_size, threads, batch, seq, repeats):
    torch.set_num_threads(threads)
    gen = torch.Generator().manual_seed(1)
    cfg = agent_config(image_size)
    p, bufs = init_params(cfg, gen)
    opt = torch.optim.Adam(list(p.values()), lr=1e-3, eps=1e-7)
    data = random_batch(cfg, seq, batch, gen)
    noise = torch.randn(seq, batch, cfg["stoch"], generator=gen)
    parts = [0.0] * 3
    steps = []
    loss_v = 0.0
    fwd_flops = 0.0
    for step in range(repeats + 1):
        t0 = time.perf_counter()
        FLOPS[0] = 0.0
        loss = loss_fn(p, bufs, cfg, data, noise)[0]
        t1 = time.perf_counter()
        opt.zero_grad()
        loss.backward()
        t2 = time.perf_counter()
        torch.nn.utils.clip_grad_norm_(list(p.values()), 100.0)
        opt.step()
        t3 = time.perf_counter()
        loss_v = float(loss)
        fwd_flops = FLOPS[0]
        if step == 0:
            continue
        for i, (a, b) in enumerate([(t0, t1), (t1, t2), (t2, t3)]):
            parts[i] += (b - a) * 1e3
        steps.append((t3 - t0) * 1e3)
    ms = sum(steps) / repeats
    # Backward costs two forward GEMMs per layer (inputs and weights), except
    # the first conv, whose input (the images) needs no gradient.
    w0 = p["encoder.conv0.weight"]
    s0 = (image_size - 4) // 2 + 1
    first = 2.0 * seq * batch * w0.shape[0] * s0 * s0 * w0.shape[1] * 16
    flop = 3.0 * fwd_flops - first
    names = ["forward", "backward", "adam"]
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
