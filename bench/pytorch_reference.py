#!/usr/bin/python3
"""The PyTorch peer of bench/models_bench.cpp: the same reference networks
(../shared/spec/architectures.md), batches, thread counts and steps, timed with
Debian's python3-torch 1.13 on the CPU.

Prints one JSON object {case: milliseconds per iteration}, with case names as
Google Benchmark prints them, e.g. "BM_GeneratorForward/batch:64/threads:2".
bench/compare.py runs this next to motion_bench and prints the ratio.

    /usr/bin/python3 bench/pytorch_reference.py [--min-time 1.0] [--filter REGEX] [--repetitions N]
"""
import argparse
import ctypes
import json
import re
import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

CLUSTERS = {
    "upper": [0, 1, 2, 3, 4, 5, 6],
    "centre": [4, 5, 6, 11, 12],
    "lower": [4, 7, 8, 9, 10, 13, 14],
}


def features(markers):
    return [3 * m + a for m in markers for a in range(3)]


class Branch(nn.Module):
    def __init__(self, channels):
        super().__init__()
        self.c1 = nn.Conv1d(channels, 8, 3, dilation=2, padding=2)
        self.c2 = nn.Conv1d(8, 8, 3, dilation=2, padding=2)
        self.c3 = nn.Conv1d(8, 8, 3, dilation=1, padding=1)

    def forward(self, x):
        x = F.max_pool1d(F.relu(self.c1(x)), 2)
        x = F.max_pool1d(F.relu(self.c2(x)), 2)
        x = F.max_pool1d(F.relu(self.c3(x)), 2)
        return x.flatten(1)


class Classifier(nn.Module):
    def __init__(self, n_classes):
        super().__init__()
        self.index = [torch.tensor(features(m)) for m in CLUSTERS.values()]
        self.branches = nn.ModuleList([Branch(len(i)) for i in self.index])
        self.fc1 = nn.Linear(96, 24)
        self.fc2 = nn.Linear(24, n_classes)

    def forward(self, x):  # (B, T, 48)
        x = x.transpose(1, 2)
        h = torch.cat([b(x.index_select(1, i)) for b, i in zip(self.branches, self.index)], 1)
        return self.fc2(F.dropout(F.relu(self.fc1(h)), 0.5, self.training))


class Generator(nn.Module):
    def __init__(self, cond):
        super().__init__()
        self.fc = nn.Linear(100 + cond, 1536)
        self.c1 = nn.Conv1d(384, 192, 5, padding=2)
        self.c2 = nn.Conv1d(192, 96, 5, padding=2)
        self.c3 = nn.Conv1d(96, 48, 5, padding=2)

    def forward(self, z, y):
        h = F.leaky_relu(self.fc(torch.cat([z, y], 1)), 0.2).view(-1, 384, 4)
        h = F.leaky_relu(self.c1(F.interpolate(h, scale_factor=2, mode="nearest")), 0.2)
        h = F.leaky_relu(self.c2(F.interpolate(h, scale_factor=2, mode="nearest")), 0.2)
        return self.c3(F.interpolate(h, scale_factor=2, mode="nearest")).transpose(1, 2)


class Critic(nn.Module):
    def __init__(self, cond):
        super().__init__()
        self.c1 = nn.Conv1d(48 + cond, 96, 5, stride=2, padding=2)
        self.c2 = nn.Conv1d(96, 192, 5, stride=2, padding=2)
        self.c3 = nn.Conv1d(192, 384, 5, stride=2, padding=2)
        self.fc = nn.Linear(384 * 4, 1)

    def forward(self, x, y):
        x = x.transpose(1, 2)
        x = torch.cat([x, y[:, :, None].expand(-1, -1, x.shape[2])], 1)
        h = F.leaky_relu(self.c1(x), 0.2)
        h = F.leaky_relu(self.c2(h), 0.2)
        h = F.leaky_relu(self.c3(h), 0.2)
        return self.fc(h.flatten(1))


def conditions(batch):
    y = torch.zeros(batch, 5)
    y[torch.arange(batch), torch.randint(0, 3, (batch,))] = 1
    y[torch.arange(batch), 3 + torch.randint(0, 2, (batch,))] = 1
    return y


def gradient_penalty(critic, real, fake, y):
    eps = torch.rand(real.shape[0], 1, 1)
    x_hat = (eps * real + (1 - eps) * fake).requires_grad_(True)
    (g,) = torch.autograd.grad(critic(x_hat, y).sum(), x_hat, create_graph=True)
    return ((g.flatten(1).norm(dim=1) - 1) ** 2).mean()


def make_cases():
    cases = {}

    def generator_forward(batch):
        g, z, y = Generator(5), torch.randn(batch, 100), conditions(batch)

        def run():
            with torch.no_grad():
                g(z, y)
        return run

    def classifier_forward(batch):
        c, x = Classifier(2).eval(), torch.randn(batch, 32, 48)

        def run():
            with torch.no_grad():
                c(x)
        return run

    def critic_step(batch):
        g, d = Generator(5), Critic(5)
        opt = torch.optim.Adam(d.parameters(), 1e-4, betas=(0.5, 0.9))
        real, y, z = torch.randn(batch, 32, 48), conditions(batch), torch.randn(batch, 100)

        def run():
            with torch.no_grad():
                fake = g(z, y)
            opt.zero_grad()
            loss = d(fake, y).mean() - d(real, y).mean() + 10 * gradient_penalty(d, real, fake, y)
            loss.backward()
            opt.step()
        return run

    def generator_step(batch):
        g, d = Generator(5), Critic(5)
        opt = torch.optim.Adam(g.parameters(), 1e-4, betas=(0.5, 0.9))
        y = conditions(batch)

        def run():
            opt.zero_grad()
            loss = -d(g(torch.randn(batch, 100), y), y).mean()
            loss.backward(inputs=list(g.parameters()))  # the critic's weight gradients are not needed
            opt.step()
        return run

    def gemm_square(size):
        a, b = torch.randn(size, size), torch.randn(size, size)

        def run():
            torch.mm(a, b)
        return run

    for threads in (1, 2):
        cases[f"BM_GemmSquare/size:1024/threads:{threads}"] = (threads, lambda: gemm_square(1024))
        for batch in (1, 2, 4, 8, 64):
            cases[f"BM_GeneratorForward/batch:{batch}/threads:{threads}"] = (threads, lambda b=batch: generator_forward(b))
        for batch in (1, 64):
            cases[f"BM_ClassifierForward/batch:{batch}/threads:{threads}"] = (threads, lambda b=batch: classifier_forward(b))
        cases[f"BM_CriticStep/batch:64/threads:{threads}"] = (threads, lambda: critic_step(64))
        cases[f"BM_GeneratorStep/batch:64/threads:{threads}"] = (threads, lambda: generator_step(64))
    return cases


def set_blas_threads(threads):
    """torch.set_num_threads leaves the BLAS its dense layers and torch.mm call alone. Debian's libblas.so.3
    may be OpenBLAS's pthread build (installed with the engine's dependencies), which starts one thread per
    core: hold it to the case's thread count, as the engine is held."""
    for path in sorted({line.split()[-1] for line in open("/proc/self/maps") if "openblas" in line}):
        library = ctypes.CDLL(path)
        if hasattr(library, "openblas_set_num_threads"):
            library.openblas_set_num_threads(threads)


def time_case(run, min_time):
    for _ in range(3):  # warm-up
        run()
    iterations, elapsed = 0, 0.0
    start = time.perf_counter()
    while elapsed < min_time or iterations < 5:
        run()
        iterations += 1
        elapsed = time.perf_counter() - start
    return 1000.0 * elapsed / iterations


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--min-time", type=float, default=1.0, help="seconds per case")
    parser.add_argument("--filter", default="",
                        help="only cases whose name this regular expression finds (as motion_bench's filter)")
    parser.add_argument("--repetitions", type=int, default=1, help="timings per case; the fastest is printed")
    args = parser.parse_args()
    torch.manual_seed(1)
    results = {}
    for name, (threads, make) in sorted(make_cases().items()):
        if not re.search(args.filter, name):
            continue
        torch.set_num_threads(threads)
        set_blas_threads(threads)
        run = make()
        results[name] = min(time_case(run, args.min_time) for _ in range(max(1, args.repetitions)))
        print(f"pytorch {name}: {results[name]:.4f} ms", file=sys.stderr)
    results["_torch_version"] = torch.__version__
    print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
