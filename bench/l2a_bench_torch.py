#!/usr/bin/env python3
"""PyTorch side of bench/l2a_bench.cc at the same shapes: one MPPI action of
agent/policy/mppi.cc on the adapted model of agent/model/maml_model.cc (the
inner step on M = 16 transitions, then N = 500 sequences rolled out as one
batch over H = 15 steps, normalised inputs and outputs, return-weighted
average) and one second-order MAML meta-gradient over 20 segments of
M + K = 32 transitions (autograd through the inner step, create_graph=True).
Prints
    torch_version <version>
    mppi_action_ms <median wall milliseconds>
    mppi_action_cpu_ms <mean process CPU milliseconds>
    meta_step_ms <median wall milliseconds>
    meta_step_cpu_ms <mean process CPU milliseconds>
Usage: l2a_bench_torch.py <width> <hidden layers> <repeats>"""
import statistics
import sys
import time

import torch

width = int(sys.argv[1]) if len(sys.argv) > 1 else 128
layers = int(sys.argv[2]) if len(sys.argv) > 2 else 2
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 30
torch.set_num_threads(1)
torch.manual_seed(0)

OBS, ACT, M, N, H, TASKS, ALPHA = 17, 6, 16, 500, 15, 20, 0.01
sizes = [OBS + ACT] + [width] * layers + [OBS + 1]
params = []
for i in range(len(sizes) - 1):
    bound = 1.0 / sizes[i] ** 0.5
    params.append((torch.empty(sizes[i], sizes[i + 1]).uniform_(-bound, bound).requires_grad_(),
                   torch.empty(sizes[i + 1]).uniform_(-bound, bound).requires_grad_()))
in_mean, in_std = torch.zeros(OBS + ACT), torch.ones(OBS + ACT)
out_mean, out_std = torch.zeros(OBS + 1), torch.ones(OBS + 1)


def forward(p, x):
    for i, (w, b) in enumerate(p):
        x = torch.addmm(b, x, w)
        if i < len(p) - 1:
            x = torch.relu(x)
    return x


def adapt(p, x, t, create_graph):
    loss = ((forward(p, x) - t) ** 2).mean()
    flat = [v for pair in p for v in pair]
    grads = torch.autograd.grad(loss, flat, create_graph=create_graph)
    new = [v - ALPHA * g for v, g in zip(flat, grads)]
    return [(new[2 * i], new[2 * i + 1]) for i in range(len(p))]


past_x, past_t = torch.randn(M, OBS + ACT), torch.randn(M, OBS + 1)
obs0 = torch.randn(OBS)
nominal = torch.zeros(H, ACT)


def mppi_action():
    adapted = [(w.detach(), b.detach()) for w, b in adapt(params, past_x, past_t, False)]
    with torch.no_grad():
        seq = (nominal + 0.5 * torch.randn(N, H, ACT)).clamp(-1, 1)
        seq[0] = nominal
        obs = obs0.expand(N, OBS).clone()
        ret = torch.zeros(N)
        for t in range(H):
            x = (torch.cat([obs, seq[:, t]], 1) - in_mean) / in_std
            y = forward(adapted, x) * out_std + out_mean
            obs = obs + y[:, :OBS]
            ret += y[:, OBS]
        w = torch.exp((ret - ret.max()) / (0.1 * ret.std(unbiased=False)))
        w /= w.sum()
        return (w[:, None, None] * seq).sum(0)[0]


seg_x, seg_t = torch.randn(2 * M, OBS + ACT), torch.randn(2 * M, OBS + 1)


def meta_step():
    total = 0.0
    for _ in range(TASKS):
        adapted = adapt(params, seg_x[:M], seg_t[:M], True)
        total = total + ((forward(adapted, seg_x[M:]) - seg_t[M:]) ** 2).mean() / TASKS
    flat = [v for pair in params for v in pair]
    return torch.autograd.grad(total, flat)


def timing_ms(fn, n):
    """(median wall, mean process CPU) milliseconds of fn after 3 warm-up calls."""
    for _ in range(3):
        fn()
    times = []
    cpu = time.process_time()
    for _ in range(n):
        t = time.perf_counter()
        fn()
        times.append(1e3 * (time.perf_counter() - t))
    return statistics.median(times), 1e3 * (time.process_time() - cpu) / n


print("torch_version", torch.__version__)
wall, cpu = timing_ms(mppi_action, repeats)
print("mppi_action_ms", wall)
print("mppi_action_cpu_ms", cpu)
wall, cpu = timing_ms(meta_step, max(3, repeats // 3 + 1))
print("meta_step_ms", wall)
print("meta_step_cpu_ms", cpu)
