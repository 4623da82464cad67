"""The learning curve's table and plot from scripts/scale_curve's folder.

    /usr/bin/python3 scripts/scale_table.py OUT_DIR TABLES_DIR

For each evaluated point OUT_DIR/eval/NAME.json (NAME = base or LEVER-VALUE): the run's
training samples, epochs, training minutes (OUT_DIR/times), best validation loss and mean
samples/s (its metrics.csv), 3v3 success, and the paired difference against base on
the same games (scripts/paired_diff.py's rule). Writes TABLES_DIR/scale.csv and scale.png.
"""
import csv
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from paired_diff import outcomes, paired  # noqa: E402

COLUMNS = ["lever", "value", "samples", "epochs", "train_minutes", "val_loss", "success_3v3", "episodes",
           "samples_per_s", "diff_vs_base", "ci95", "pairs"]


def run_facts(run):
    facts = {"samples": "", "epochs": "", "val_loss": "", "samples_per_s": ""}
    with open(os.path.join(run, "log.txt")) as f:
        log = f.read()
    m = re.search(r"D_heuristic: (\d+) samples \((\d+) train", log)
    if m:
        facts["samples"] = m.group(2)
    with open(os.path.join(run, "metrics.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["stage"] == "il-long"]
    if rows:
        facts["epochs"] = str(len(rows))
        facts["val_loss"] = f"{min(float(r['val_loss']) for r in rows):.3f}"
        facts["samples_per_s"] = f"{sum(float(r['samples_per_s']) for r in rows) / len(rows):.0f}"
    return facts


def main():
    out, tables = sys.argv[1], sys.argv[2]
    base_json = os.path.join(out, "eval", "base.json")
    base = outcomes(base_json)[1] if os.path.exists(base_json) else None
    rows = []
    for name in sorted(os.listdir(os.path.join(out, "eval"))):
        if not name.endswith(".json"):
            continue
        point = name[:-5]
        lever, value = ("base", "profile") if point == "base" else point.split("-", 1)
        run = os.path.join(out, "runs", point)
        facts = run_facts(run)
        times = os.path.join(out, "times", point + ".train_s")
        minutes = sum(float(x) for x in open(times).read().split()) / 60 if os.path.exists(times) else float("nan")
        with open(os.path.join(out, "eval", name)) as f:
            result = json.load(f)
        mine = outcomes(os.path.join(out, "eval", name))[1]
        diff = ci = pairs = ""
        if base is not None and point != "base":
            d, h, n, _, _ = paired(mine, base)
            diff, ci, pairs = f"{100 * d:.1f}", f"{100 * h:.1f}", str(n)
        rows.append({"lever": lever, "value": value, "samples": facts["samples"], "epochs": facts["epochs"],
                     "train_minutes": f"{minutes:.1f}", "val_loss": facts["val_loss"],
                     "success_3v3": f"{100 * result['success_mean']:.1f}",
                     "episodes": value if lever == "episodes" else "40",
                     "samples_per_s": facts["samples_per_s"], "diff_vs_base": diff, "ci95": ci, "pairs": pairs})
    order = {"base": 0}
    rows.sort(key=lambda r: (order.get(r["lever"], 1), r["lever"], float(re.sub(r"[^0-9.]", "", r["value"]) or 0)))
    os.makedirs(tables, exist_ok=True)
    with open(os.path.join(tables, "scale.csv.tmp"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(os.path.join(tables, "scale.csv.tmp"), os.path.join(tables, "scale.csv"))
    plot(rows, os.path.join(tables, "scale.png"))
    for r in rows:
        print(",".join(r[c] for c in COLUMNS))


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    base = next((r for r in rows if r["lever"] == "base"), None)
    for r in rows:
        x, y = float(r["train_minutes"]), float(r["success_3v3"])
        err = float(r["ci95"]) if r["ci95"] else 0
        ax.errorbar(x, y, yerr=err, fmt="o", capsize=3)
        ax.annotate(f"{r['lever']} {r['value']}", (x, y), textcoords="offset points", xytext=(5, 4), fontsize=8)
    if base:
        ax.axhline(float(base["success_3v3"]), color="grey", lw=0.8, ls="--")
    ax.set_xlabel("training minutes (this machine, IL-Long's final stage)")
    ax.set_ylabel("3v3 success on tuning seeds (%)")
    ax.set_title("IL-Long on 3v3: one lever at a time (bars: paired 95% vs base)")
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=120)
    os.replace(path + ".tmp.png", path)


if __name__ == "__main__":
    main()
