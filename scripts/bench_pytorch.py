"""The same policy network trained in PyTorch, fed the way a Python user would:
frames exported by `hns export`, read with h5py in a Dataset, batched by a DataLoader.

Prints samples/s of the whole data path + optimizer steps, and of the network alone
(pre-built batches), as key=value lines. --precision bf16 runs each forward pass under
torch.autocast("cpu", dtype=torch.bfloat16), the loss in fp32 (PyTorch's CPU mixed precision).
"""
import argparse
import time

import h5py
import numpy as np
import torch
import torch.nn as nn


class Block(nn.Module):
    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1 = nn.Conv2d(cin, cout, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(cout)
        self.conv2 = nn.Conv2d(cout, cout, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(cout)
        self.down = None
        if stride != 1 or cin != cout:
            self.down = nn.Sequential(nn.Conv2d(cin, cout, 1, stride, bias=False), nn.BatchNorm2d(cout))

    def forward(self, x):
        y = torch.relu(self.bn1(self.conv1(x)))
        y = self.bn2(self.conv2(y))
        return torch.relu(y + (self.down(x) if self.down is not None else x))


class Policy(nn.Module):
    """ResNet-18 with a 20-channel first convolution and the 512-256-128-2 head."""

    def __init__(self, channels=20):
        super().__init__()
        self.conv1 = nn.Conv2d(channels, 64, 7, 2, 3, bias=False)
        self.bn1 = nn.BatchNorm2d(64)
        layers, cin = [], 64
        for cout, stride in [(64, 1), (128, 2), (256, 2), (512, 2)]:
            layers += [Block(cin, cout, stride), Block(cout, cout, 1)]
            cin = cout
        self.layers = nn.Sequential(*layers)
        self.head = nn.Sequential(nn.Linear(512, 256), nn.ReLU(), nn.Linear(256, 128), nn.ReLU(), nn.Linear(128, 2))

    def forward(self, x):
        y = torch.relu(self.bn1(self.conv1(x)))
        y = torch.max_pool2d(y, 3, 2, 1)
        y = torch.flatten(nn.functional.adaptive_avg_pool2d(self.layers(y), 1), 1)
        return self.head(y)


class StackDataset(torch.utils.data.Dataset):
    """(episode, t, seeker) samples: 5 frames at t-20..t (earliest on the grid repeated), target at t+5."""

    def __init__(self, path, frames=5, spacing=5, horizon=5):
        self.path, self.frames, self.spacing, self.horizon = path, frames, spacing, horizon
        self.file = None
        with h5py.File(path, "r") as f:
            self.index = []
            for name, ep in f["episodes"].items():
                T, S = ep.attrs["num_steps"], ep.attrs["num_seekers"]
                self.index += [(name, t, s) for t in range(T) for s in range(S)]

    def __len__(self):
        return len(self.index)

    def __getitem__(self, i):
        if self.file is None:
            self.file = h5py.File(self.path, "r")
        name, t, s = self.index[i]
        ep = self.file["episodes"][name]
        steps = [max(t - self.spacing * (self.frames - 1 - k), t % self.spacing) for k in range(self.frames)]
        maps = ep["obs/seeker_map"]
        stack = np.concatenate([maps[k, s].transpose(2, 0, 1) for k in steps], 0)
        T = ep.attrs["num_steps"]
        target = ep["seekers_pose"][min(t + self.horizon, T), s, :2]
        return torch.from_numpy(stack).float().div_(255.0), torch.from_numpy(np.asarray(target, np.float32))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("frames_h5")
    ap.add_argument("--steps", type=int, default=3)
    ap.add_argument("--batch", type=int, default=128)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--workers", type=int, default=0)
    ap.add_argument("--precision", choices=["fp32", "bf16"], default="fp32")
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    data = StackDataset(a.frames_h5)
    loader = torch.utils.data.DataLoader(data, batch_size=a.batch, shuffle=True, num_workers=a.workers, drop_last=True)
    net = Policy()
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)  # net in training mode, as built

    def step(x, y):
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=a.precision == "bf16"):
            out = net(x)
        loss = nn.functional.mse_loss(out.float(), y)
        opt.zero_grad()
        loss.backward()
        opt.step()

    it = iter(loader)
    next(it)  # warm-up: open the file, first allocations
    t0 = time.perf_counter()
    batches = []
    for _ in range(a.steps):
        batches.append(next(it))
        step(*batches[-1])
    end_to_end = a.steps * a.batch / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    for x, y in batches:
        step(x, y)
    network = a.steps * a.batch / (time.perf_counter() - t0)
    key = "" if a.precision == "fp32" else a.precision + "_"
    print(f"{key}pytorch_end_to_end_train_samples_per_s={end_to_end:.2f}")
    print(f"{key}pytorch_network_train_samples_per_s={network:.2f}")


if __name__ == "__main__":
    main()
