"""The guidance curve's plot from scripts/guidance_curve's table (called by scripts/plot):

    /usr/bin/python3 scripts/plot_guidance.py TABLES/guidance.csv OUT.png

Success against minutes of guidance, one colour per setting: a line per curve of training
seed 42 (solid: the planner fine-tuned on its clicks, waypoint; dashed: the paper's target,
future; dotted: the scripted operator), the other training seeds' points as open markers.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"2v1": "tab:blue", "2v2": "tab:orange", "3v3": "tab:green"}


def curve_key(r):
    """A curve: operator, fine-tuning (rows from before the column were the paper's target), team, setting."""
    return r["operator"], r.get("finetune") or "future", r["policy"], r["setting"]


def line_style(op, finetune):
    return ":" if op != "planner" else ("-" if finetune.startswith("waypoint") else "--")


def plot(rows, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key in sorted({curve_key(r) for r in rows}):
        op, ft, policy, setting = key
        mine = [r for r in rows if curve_key(r) == key]
        for seed in sorted({r.get("train_seed") or "42" for r in mine}):
            pts = sorted((float(r["minutes"]), float(r["mean"]), float(r["std"])) for r in mine
                         if (r.get("train_seed") or "42") == seed)
            xs, ys, es = zip(*pts)
            if seed == "42":
                ax.errorbar(xs, ys, yerr=es, marker="o", capsize=2, linestyle=line_style(op, ft),
                            color=COLOURS.get(setting), label=f"{policy} {setting} ({op}, {ft})")
            else:
                ax.plot(xs, ys, marker="o", linestyle="none", markerfacecolor="none", color=COLOURS.get(setting),
                        label=f"{policy} {setting}, training seed {seed}")
    ax.set_xlabel("minutes of guidance (D_human used to fine-tune PE-T)")
    ax.set_ylabel("success (%)")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_guidance.py TABLES/guidance.csv OUT.png")
    plot(list(csv.DictReader(open(sys.argv[1]))), sys.argv[2])
