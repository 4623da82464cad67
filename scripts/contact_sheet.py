#!/usr/bin/env python3
"""One row of god-view frames per team, at the same game times: the watched games of a
results page (frames from `hns replay DATA --episode K --frames DIR`, one PNG a 0.2 s step).

  contact_sheet.py --out sheet.png --times 0,10,20,30,45,60 LABEL=FRAMES_DIR [LABEL=FRAMES_DIR ...]
"""
import argparse, os

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--out", required=True)
parser.add_argument("--times", default="0,10,20,30,45,60", help="seconds into the game, comma-separated")
parser.add_argument("--step", type=float, default=0.2, help="seconds per frame (the decision step)")
parser.add_argument("rows", nargs="+", help="LABEL=FRAMES_DIR")
args = parser.parse_args()
times = [float(t) for t in args.times.split(",")]
rows = [r.split("=", 1) for r in args.rows]
fig, axes = plt.subplots(len(rows), len(times), figsize=(2.2 * len(times), 2.3 * len(rows)), squeeze=False)
for i, (label, folder) in enumerate(rows):
    frames = sorted(f for f in os.listdir(folder) if f.endswith(".png"))
    for j, t in enumerate(times):
        ax = axes[i][j]
        ax.axis("off")
        k = int(round(t / args.step))
        title = f"{t:.0f} s" if i == 0 else ""
        if k < len(frames):  # a game that ended sooner shows its last frame once
            ax.imshow(mpimg.imread(os.path.join(folder, frames[k])))
        elif j == 0 or int(round(times[j - 1] / args.step)) < len(frames):
            ax.imshow(mpimg.imread(os.path.join(folder, frames[-1])))
            title = (title + "\n" if title else "") + f"ended {len(frames) * args.step - args.step:.0f} s"
        ax.set_title(title, fontsize=8)
        if j == 0:
            ax.text(-0.05, 0.5, label, transform=ax.transAxes, ha="right", va="center", fontsize=9, rotation=90)
fig.tight_layout()
fig.savefig(args.out, dpi=80)
print(f"contact sheet: {len(rows)} teams x {len(times)} times -> {args.out}")
