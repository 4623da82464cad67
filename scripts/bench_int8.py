"""How far int8 could take policy inference here (issue "int8 evaluation"): the
policy's ResNet-18 in PyTorch (Debian's python3-torch 1.13, the oneDNN our LibTorch
uses) in fp32 and quantized after training to int8 (FX post-training static
quantization: per-channel weights, static activations, calibrated on the given
stacks or on uniform noise), both on the same batches and threads.

    /usr/bin/python3 scripts/bench_int8.py [--size 32] [--batch 128] [--threads 2] [--steps 20]
    # fp32_per_s=... int8_per_s=... int8_vs_fp32=... engine=onednn

scripts/bench_int8 runs it beside `hns bench train` (hns's own fp32 inference, dense
small convolutions included) and prints int8 against hns.
"""
import argparse
import time

import torch
from torch.ao.quantization import get_default_qconfig_mapping
from torch.ao.quantization.quantize_fx import convert_fx, prepare_fx

from bench_pytorch import Policy


def rate(model, batches):
    with torch.no_grad():
        model(batches[0])  # warm-up
        t0 = time.perf_counter()
        for x in batches:
            model(x)
        return len(batches) * batches[0].shape[0] / (time.perf_counter() - t0)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--size", type=int, default=32)
    p.add_argument("--batch", type=int, default=128)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--engine", default="onednn", choices=["onednn", "qnnpack"])
    p.add_argument("--channels-last", action="store_true", help="NHWC weights and inputs (hns's own layout)")
    a = p.parse_args()
    torch.manual_seed(0)
    torch.set_num_threads(a.threads)
    torch.backends.quantized.engine = a.engine
    model = Policy(20).eval()
    # Stacks are uint8 maps scaled to [0, 1], as hns feeds them.
    batches = [torch.rand(a.batch, 20, a.size, a.size) for _ in range(a.steps)]
    if a.channels_last:
        model = model.to(memory_format=torch.channels_last)
        batches = [x.contiguous(memory_format=torch.channels_last) for x in batches]
    fp32 = rate(model, batches)
    prepared = prepare_fx(model, get_default_qconfig_mapping(a.engine), (batches[0],))
    with torch.no_grad():
        for x in batches[:4]:
            prepared(x)  # calibration of the activations' ranges
    int8 = convert_fx(prepared)
    q = rate(int8, batches)
    with torch.no_grad():
        gap = (int8(batches[0]) - model(batches[0])).abs().max().item()
    print(f"fp32_per_s={fp32:.1f}\nint8_per_s={q:.1f}\nint8_vs_fp32={q / fp32:.3f}\n"
          f"int8_max_output_gap={gap:.4g}\nengine={a.engine}\nchannels_last={int(a.channels_last)}")


if __name__ == "__main__":
    main()
