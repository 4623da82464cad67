"""The robot-domain tables of scripts/reproduce_real: hns's results beside the
paper's real-world table ("Real-World Success Rate", successes / 20), and the
pose-noise sweep (CSV and a plot).

    /usr/bin/python3 scripts/real_tables.py RESULTS_DIR TABLES_DIR
"""
import csv
import json
import os
import sys

# The paper's table: (policy, setting, team) -> successes of 20.
PAPER = [
    ("heuristic", "2v1", "single", 11), ("heuristic", "2v2", "single", 10),
    ("heuristic", "3v2", "single", 13), ("heuristic", "3v3", "single", 11),
    ("il-long", "2v1", "single", 10), ("il-long", "2v2", "single", 7),
    ("il-long", "3v2", "single", 15), ("il-long", "3v3", "single", 9),
    ("il-long+pe-t", "2v1", "1+1", 12), ("il-long+pe-t", "2v2", "1+1", 11),
    ("il-long+pe-t", "3v2", "2+1", 16), ("il-long+pe-t", "3v2", "1+2", 17),
    ("il-long+pe-t", "3v3", "2+1", 16), ("il-long+pe-t", "3v3", "1+2", 16),
]
LEVELS = [0, 1, 2, 4]


def load(results, name, setting, protocol):
    path = os.path.join(results, f"{name}_{setting}_{protocol}.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def result_name(policy, team):
    return policy if team == "single" else f"{policy}_{team}"


def main():
    results, tables = sys.argv[1], sys.argv[2]
    os.makedirs(tables, exist_ok=True)
    rows = []
    for policy, setting, team, paper in PAPER:
        p20 = load(results, result_name(policy, team), setting, "p20")
        p150 = load(results, result_name(policy, team), setting, "p150")
        wins20 = None if p20 is None else sum(e["success"] for e in p20["episodes"])
        rows.append({
            "policy": policy, "setting": setting, "team": team, "paper_successes_of_20": paper,
            "hns_successes_of_20": "" if wins20 is None else wins20,
            "hns_3x50_mean": "" if p150 is None else round(100 * p150["success_mean"], 1),
            "hns_3x50_std": "" if p150 is None else round(100 * p150["success_std"], 1),
        })
    with open(os.path.join(tables, "table.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    names = {"heuristic": "Heuristic", "il-long": "IL-Long", "il-long+pe-t": "IL-Long+PE-T"}
    lines = [
        "# Robot domain (simulated): success rates beside the paper's real-world table",
        "",
        "`scripts/reproduce --profile real`: configs/domains/real.yaml under configs/profiles/real.yaml.",
        "Paper: successes of 20 trials on DJI RoboMaster S1 robots. hns: 20 episodes (seed 2000) and",
        "3 seeds x 50 episodes (mean +- std over seeds, %). The paper's combination row reads 2+1 twice",
        "for 3v2; its second 3v2 column is evaluated as 1+2 here.",
        "",
        "| policy | setting | team | paper (/20) | hns (/20) | hns 3 x 50 (%) |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        ours = f"{r['hns_successes_of_20']}/20" if r["hns_successes_of_20"] != "" else "not run"
        wide = f"{r['hns_3x50_mean']} +- {r['hns_3x50_std']}" if r["hns_3x50_mean"] != "" else "not run"
        lines.append(f"| {names[r['policy']]} | {r['setting']} | {r['team']} | {r['paper_successes_of_20']}/20 | "
                     f"{ours} | {wide} |")

    sweep = []
    for level in LEVELS:
        for label, name in (("heuristic", f"sweep{level}_heuristic"),
                            ("il-long+pe-t 2+1", f"sweep{level}_il-long+pe-t_2+1"),
                            ("heuristic, seekers noisy only", f"sweep{level}_heuristic_seekers"),
                            ("heuristic, hiders noisy only", f"sweep{level}_heuristic_hiders")):
            r = load(results, name, "3v3", "p150")
            if r is not None:
                sweep.append({"pose_noise_level": level, "policy": label,
                              "success_mean": round(100 * r["success_mean"], 1),
                              "success_std": round(100 * r["success_std"], 1)})
    if sweep:
        with open(os.path.join(tables, "noise_sweep.csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(sweep[0]))
            writer.writeheader()
            writer.writerows(sweep)
        columns = sorted({s["policy"] for s in sweep})
        lines += ["", "## Pose-noise sweep (3v3, 3 x 50 episodes)", "",
                  "Level k: k x the domain's motion-capture noise (1 cm and 1 degree jitter, 2% dropped frames).", "",
                  "| level | " + " | ".join(columns) + " |", "|---" * (len(columns) + 1) + "|"]
        for level in LEVELS:
            cells = [f"{s['success_mean']} +- {s['success_std']}" for s in sorted(sweep, key=lambda s: s["policy"])
                     if s["pose_noise_level"] == level]
            if cells:
                lines.append(f"| {level} | " + " | ".join(cells) + " |")
        plot_sweep(sweep, os.path.join(tables, "noise_sweep.png"))
    with open(os.path.join(tables, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def plot_sweep(sweep, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for label in sorted({s["policy"] for s in sweep}):
        pts = [s for s in sweep if s["policy"] == label]
        ax.errorbar([s["pose_noise_level"] for s in pts], [s["success_mean"] for s in pts],
                    yerr=[s["success_std"] for s in pts], marker="o", capsize=3, label=label)
    ax.set_xlabel("pose noise (x the domain's motion capture)")
    ax.set_ylabel("3v3 success (%)")
    ax.set_xticks(LEVELS)
    ax.set_ylim(0, 100)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


if __name__ == "__main__":
    main()
