"""The learning curve's table and plot from scripts/scale_curve's folder.

    /usr/bin/python3 scripts/scale_table.py OUT_DIR TABLES_DIR

For each evaluated point OUT_DIR/eval/NAME[@SEED].json (NAME = base or LEVER-VALUE; SEED a
training seed, 42 without it): the run's training samples, epochs, training minutes
(OUT_DIR/times), best validation loss and mean samples/s (its metrics.csv), 3v3 success, and
the paired difference against base on the same games (scripts/paired_diff.py's rule). A point
on several training seeds is their mean; its interval pools the paired games of every seed,
and sign_agrees says whether each seed's own difference has the pooled one's sign.
Writes TABLES_DIR/scale.csv and scale.png.
"""
import csv
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hns_stats  # noqa: E402

COLUMNS = ["lever", "value", "samples", "epochs", "train_minutes", "val_loss", "success_3v3", "episodes",
           "samples_per_s", "diff_vs_base", "ci95", "pairs", "train_seeds", "sign_agrees"]
DEFAULT_SEED = "42"  # the profile's train.seed: a point without @SEED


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
        facts["val_loss"] = min(float(r["val_loss"]) for r in rows)
        facts["samples_per_s"] = sum(float(r["samples_per_s"]) for r in rows) / len(rows)
    return facts


def parse(point):
    """NAME[@SEED] -> (lever, value, seed)."""
    name, _, seed = point.partition("@")
    lever, value = ("base", "profile") if name == "base" else name.split("-", 1)
    return lever, value, seed or DEFAULT_SEED


def collect_points(out):
    """Per (lever, value): per training seed, the run's facts and its per-game outcomes."""
    points = {}
    for name in sorted(os.listdir(os.path.join(out, "eval"))):
        if not name.endswith(".json"):
            continue
        point = name[:-5]
        lever, value, seed = parse(point)
        facts = run_facts(os.path.join(out, "runs", point))
        times = os.path.join(out, "times", point + ".train_s")
        seconds = sum(float(x) for x in open(times).read().split()) if os.path.exists(times) else float("nan")
        facts["minutes"] = seconds / 60
        facts["outcomes"] = hns_stats.outcomes(os.path.join(out, "eval", name))[1]
        points.setdefault((lever, value), {})[seed] = facts
    return points


def mean(values):
    values = [v for v in values if v != ""]
    return sum(values) / len(values) if values else float("nan")


def row_of(lever, value, seeds, base):
    """The point's mean over its training seeds; its difference against base pooled over
    the paired games of every seed that base also ran on."""
    row = {"lever": lever, "value": value, "episodes": value if lever == "episodes" else "40",
           "train_seeds": " ".join(sorted(seeds))}
    row["samples"] = seeds[sorted(seeds)[0]]["samples"]
    row["epochs"] = seeds[sorted(seeds)[0]]["epochs"]
    row["train_minutes"] = f"{mean([f['minutes'] for f in seeds.values()]):.1f}"
    row["val_loss"] = f"{mean([f['val_loss'] for f in seeds.values()]):.3f}"
    row["samples_per_s"] = f"{mean([f['samples_per_s'] for f in seeds.values()]):.0f}"
    row["success_3v3"] = f"{100 * mean([sum(f['outcomes'].values()) / len(f['outcomes']) for f in seeds.values()]):.1f}"
    row["diff_vs_base"] = row["ci95"] = row["pairs"] = row["sign_agrees"] = ""
    shared = sorted(s for s in seeds if base and s in base)
    if lever != "base" and shared:
        (d, h, n, _, _), own = hns_stats.pooled([(seeds[s]["outcomes"], base[s]["outcomes"]) for s in shared])
        row.update(diff_vs_base=f"{100 * d:.1f}", ci95=f"{100 * h:.1f}", pairs=str(n),
                   sign_agrees="yes" if hns_stats.signs_alike(own) else "no")
    return row


def main():
    out, tables = sys.argv[1], sys.argv[2]
    points = collect_points(out)
    base = points.get(("base", "profile"))
    rows = [row_of(lever, value, seeds, base) for (lever, value), seeds in points.items()]
    order = {"base": 0, "best": 2}
    rows.sort(key=lambda r: (order.get(r["lever"], 1), r["lever"], float(re.sub(r"[^0-9.]", "", r["value"])[:8] or 0)))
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
