"""Train the hns policy network in plain PyTorch from a robomimic export, with no
hns code: h5py reads `hns export --format robomimic` (its frame keys stacked back
into the policy's input, its actions times action_scale in metres), and the loop is hns train's
(Adam, shuffled batches, mean squared error on the exported actions, BatchNorm
statistics re-estimated over 50 training batches after every epoch, validation on
mask/valid, the best epoch kept).

    hns export data.h5 --format robomimic --out export.h5
    /usr/bin/python3 scripts/train_pytorch.py export.h5 --epochs 5 [--out policy.pt]

Prints one line per epoch and, at the end, key=value lines (best_val, ...) to set
beside the `best validation` of `hns info RUN` for the same data and settings.
"""
import argparse
import sys
import time

import h5py
import numpy as np
import torch
import torch.nn as nn

from bench_pytorch import Policy  # the same ResNet-18 and head (scripts/bench_pytorch.py)


def demo_stacks(obs):
    """robomimic's per-frame image keys back to the policy's input, uint8
    [T, frames*4, N, N]: frame f's three colours then its own-disc mask."""
    frames = sorted((k for k in obs if k.startswith("frame_") and not k.endswith("_self")),
                    key=lambda k: int(k.split("_")[1]))
    return np.concatenate([np.moveaxis(obs[k][()], -1, 1) for f in frames for k in (f, f + "_self")], axis=1)


def load_split(path, mask):
    """Every sample of the demos named in mask/<mask>: uint8 stacks, and the
    targets in metres (the file's actions times its action_scale)."""
    with h5py.File(path, "r") as f:
        scale = float(f["data"].attrs.get("action_scale", 1.0))
        names = [n.decode() for n in f["mask"][mask][()]]
        stacks = [demo_stacks(f["data"][n]["obs"]) for n in names]
        actions = [f["data"][n]["actions"][()] for n in names]
    if not names:
        return np.zeros((0,), np.uint8), np.zeros((0, 2), np.float32)
    return np.concatenate(stacks), (np.concatenate(actions) * scale).astype(np.float32)


def he_init(net):
    """torchvision's ResNet initialisation, as hns's encoder uses."""
    for m in net.modules():
        if isinstance(m, nn.Conv2d):
            nn.init.kaiming_normal_(m.weight, mode="fan_out", nonlinearity="relu")
        elif isinstance(m, nn.BatchNorm2d):
            nn.init.ones_(m.weight)
            nn.init.zeros_(m.bias)


def batches(n, batch, rng):
    order = rng.permutation(n)
    return [order[k:k + batch] for k in range(0, n, batch)]


def to_input(stacks):
    return torch.from_numpy(stacks).float().div_(255.0)


def mean_loss(net, stacks, targets, batch):
    """Mean squared error over every value of the split, in eval mode."""
    net.eval()
    total = 0.0
    with torch.no_grad():
        for k in range(0, len(stacks), batch):
            pred = net(to_input(stacks[k:k + batch]))
            total += float(((pred - torch.from_numpy(targets[k:k + batch])) ** 2).sum())
    return total / max(1, targets.size)


def recalibrate(net, stacks, batch, batches_used, rng):
    """BatchNorm running statistics as an exact average over training batches."""
    norms = [m for m in net.modules() if isinstance(m, nn.BatchNorm2d)]
    for bn in norms:
        bn.reset_running_stats()
        bn.momentum = None
    net.train()
    with torch.no_grad():
        for idx in batches(len(stacks), batch, rng)[:batches_used]:
            net(to_input(stacks[np.sort(idx)]))
    for bn in norms:
        bn.momentum = 0.1
    net.eval()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("export", help="hns export --format robomimic output")
    parser.add_argument("--epochs", type=int, default=150, help="as train.epochs")
    parser.add_argument("--batch", type=int, default=128, help="as train.batch")
    parser.add_argument("--lr", type=float, default=1e-3, help="as train.lr")
    parser.add_argument("--bn-recalibrate", type=int, default=50, help="as train.bn_recalibrate (0: off)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=0, help="torch threads (0: all cores)")
    parser.add_argument("--out", help="save the best state_dict here")
    args = parser.parse_args()
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)

    train_x, train_y = load_split(args.export, "train")
    val_x, val_y = load_split(args.export, "valid")
    if len(train_x) == 0:
        sys.exit(f"{args.export}: mask/train names no samples")
    print(f"train_pytorch: {len(train_x)} train / {len(val_x)} valid samples of {train_x.shape[1:]}", flush=True)

    net = Policy(train_x.shape[1])
    he_init(net)
    optimizer = torch.optim.Adam(net.parameters(), lr=args.lr)
    best, best_epoch, best_state = float("inf"), -1, None
    start = time.perf_counter()
    seen = 0
    for epoch in range(args.epochs):
        net.train()
        loss_sum = 0.0
        for idx in batches(len(train_x), args.batch, rng):
            pred = net(to_input(train_x[idx]))
            loss = nn.functional.mse_loss(pred, torch.from_numpy(train_y[idx]))
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            loss_sum += float(loss) * len(idx)
            seen += len(idx)
        if args.bn_recalibrate > 0:
            recalibrate(net, train_x, args.batch, args.bn_recalibrate, rng)
        val = mean_loss(net, val_x, val_y, args.batch) if len(val_x) else loss_sum / len(train_x)
        if val < best:
            best, best_epoch = val, epoch
            best_state = {k: v.clone() for k, v in net.state_dict().items()}
        rate = seen / (time.perf_counter() - start)
        print(f"epoch {epoch + 1}/{args.epochs} train {loss_sum / len(train_x):.4f} val {val:.4f} "
              f"({rate:.0f} samples/s)", flush=True)
    if args.out:
        torch.save(best_state, args.out)
    print(f"best_val={best:.4f}\nbest_epoch={best_epoch + 1}\nsamples_per_s={rate:.1f}")


if __name__ == "__main__":
    main()
