"""The guidance curve's tables from scripts/guidance_curve's evaluations (called by it):

    /usr/bin/python3 scripts/guidance_table.py RESULTS TABLES/guidance.csv OPERATOR FINETUNE SEED [TAG]

guidance.csv: one row per (operator, finetune, train_seed, minutes, setting), each amount's
success paired against 0 minutes on the same games (diff_vs_0, ci95_vs_0, in points) and
`hns analyze guidance`'s held-out agreement (%) where it ran; the rows of this operator,
fine-tuning and seed are replaced, the others kept (rows from before the finetune column
were the paper's target: future, seed 42). TAG, the results' name, is guidance_curve's
(OPERATOR_FINETUNE[@SEED]) unless given: the first study's files are guidance_OPERATOR_*.
guidance_seeds.csv beside it: where an amount ran on several training seeds, the pooled
paired difference against 0 minutes and whether every seed's own difference has its sign
(a rise is a claim only where the pooled interval excludes 0 and the signs agree).
guidance_agreement.csv beside it: one row per fine-tuned amount with an `hns analyze guidance`
report, what the head learned of the operator on the held-out guided steps: agreement (%) and
error (m, against the report's label) before and after, and their paired change with its 95%
interval clustered by episode (empty for reports from before that line).
"""
import csv
import json
import os
import pathlib
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hns_stats  # noqa: E402

FIELDS = ["operator", "finetune", "train_seed", "minutes", "policy", "team", "setting", "mean", "std",
          "diff_vs_0", "ci95_vs_0", "agreement"]
TEAMS = [("2v1", "heuristic+pe-t", "1+1"), ("2v2", "heuristic+pe-t", "1+1"), ("3v3", "il-long+pe-t", "2+1")]


AGREEMENT_FIELDS = ["operator", "finetune", "train_seed", "minutes", "label", "steps", "agreement_before",
                    "agreement_after", "agreement_change", "agreement_ci95", "error_before_m", "error_after_m",
                    "error_change_m", "error_ci95_m"]


def agreement(report, side):
    """The held-out within-45-degree agreement (%) of one side (before/after) of a report."""
    return report_row(report.read_text())[f"agreement_{side}"]


def amount_of(path, tag):
    """The minutes of guidance in a curve file's name (guidance_TAG_Mmin_...)."""
    return path.name[len(f"guidance_{tag}_"):].split("min_")[0]


def curve_rows(res, op, finetune, seed, tag):
    """This curve's rows: every amount evaluated so far (earlier calls' too)."""
    found = sorted({amount_of(p, tag) for p in res.glob(f"guidance_{tag}_*min_*.json")}, key=float)
    reports = sorted(res.glob(f"guidance_{tag}_*min_agreement.txt"))
    rows = []
    for m in found:
        report = res / f"guidance_{tag}_{m}min_agreement.txt"
        before = agreement(reports[0], "before") if reports and m == "0" else ""
        agree = agreement(report, "after") if report.exists() else before
        for s, policy, team in TEAMS:
            path, zero = res / f"guidance_{tag}_{m}min_{s}.json", res / f"guidance_{tag}_0min_{s}.json"
            if not path.exists():
                continue  # a setting left out (--settings)
            _, a = hns_stats.outcomes(path)
            summary = json.loads(path.read_text())
            diff = half = ""
            if zero.exists():
                d, h, *_ = hns_stats.paired(a, hns_stats.outcomes(zero)[1])
                diff, half = f"{100 * d:.1f}", f"{100 * h:.1f}"
            rows.append(dict(operator=op, finetune=finetune, train_seed=seed, minutes=m, policy=policy, team=team,
                             setting=s, mean=f"{100 * summary['success_mean']:.1f}",
                             std=f"{100 * summary['success_std']:.1f}", diff_vs_0=diff,
                             ci95_vs_0=half, agreement=agree))
    return rows


def report_row(text):
    """One `hns analyze guidance` report's held-out figures (agreement in %, error in m)."""
    def find(pattern):
        m = re.search(pattern, text, re.M)
        return m.groups() if m else None
    row = {}
    steps, label = find(r"^guidance: (\d+) human-controlled"), find(r"^labels: human_target=(\w+)")
    row["steps"], row["label"] = steps[0] if steps else "", label[0] if label else ""
    for side in ("before", "after"):
        m = find(rf"^{side}: error_m=([0-9.]+) within_45deg_of_operator=([0-9.]+)")
        cells = (f"{float(m[0]):.3f}", f"{100 * float(m[1]):.1f}") if m else ("", "")
        row[f"error_{side}_m"], row[f"agreement_{side}"] = cells
    m = find(r"^after_minus_before: within_45deg=([-+0-9.]+) ci95=([0-9.]+) error_m=([-+0-9.]+) ci95=([0-9.]+)")
    row["agreement_change"], row["agreement_ci95"], row["error_change_m"], row["error_ci95_m"] = (
        (f"{100 * float(m[0]):.1f}", f"{100 * float(m[1]):.1f}", f"{float(m[2]):.3f}", f"{float(m[3]):.3f}")
        if m else ("", "", "", ""))
    return row


def agreement_rows(res, op, finetune, seed, tag):
    """This curve's `analyze guidance` reports, one row per amount."""
    return [dict(operator=op, finetune=finetune, train_seed=seed, minutes=amount_of(report, tag),
                 **report_row(report.read_text())) for report in res.glob(f"guidance_{tag}_*min_agreement.txt")]


def tag_of(op, finetune, seed):
    """The name scripts/guidance_curve gives a curve's runs and results."""
    return f"{op}_{finetune.replace('+', '-')}" + ("" if seed == "42" else f"@{seed}")


def pooled_rows(res, rows, op, finetune):
    """This curve's amounts on several training seeds: the paired difference against 0 minutes pooled."""
    groups = {}
    for r in rows:
        if (r["operator"], r["finetune"]) == (op, finetune) and float(r["minutes"]) and r["diff_vs_0"]:
            groups.setdefault((r["minutes"], r["setting"]), []).append(r["train_seed"])
    out = []
    for (m, s), seeds in sorted(groups.items(), key=lambda g: (float(g[0][0]), g[0][1])):
        if len(seeds) < 2:
            continue
        pairs = [(hns_stats.outcomes(res / f"guidance_{tag_of(op, finetune, seed)}_{m}min_{s}.json")[1],
                  hns_stats.outcomes(res / f"guidance_{tag_of(op, finetune, seed)}_0min_{s}.json")[1])
                 for seed in sorted(seeds)]
        (d, h, n, ra, rb), signs = hns_stats.pooled(pairs)
        out.append(dict(operator=op, finetune=finetune, minutes=m, setting=s, train_seeds=" ".join(sorted(seeds)),
                        success_0=f"{100 * rb:.1f}", success=f"{100 * ra:.1f}", diff=f"{100 * d:.1f}",
                        ci95=f"{100 * h:.1f}", pairs=n, resolved="yes" if hns_stats.resolved(d, h) else "no",
                        sign_agrees="yes" if hns_stats.sign_agrees(signs, d) else "no"))
    return out


def merge(path, fields, mine, new_rows, order):
    """The table at `path` with the rows `mine` selects replaced by `new_rows`, sorted by `order`;
    rows from before the finetune and train_seed columns read as the paper's target on seed 42."""
    old = []
    if path.exists():
        for r in csv.DictReader(open(path)):
            r = {k: r.get(k) or "" for k in fields}
            r |= {k: v for k, v in {"finetune": r.get("finetune") or "future",
                                    "train_seed": r.get("train_seed") or "42"}.items() if k in fields}
            if not mine(r):
                old.append(r)
    rows = sorted(old + new_rows, key=order)
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    tmp.rename(path)
    return rows


def main():
    res, dest, op, finetune, seed = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), *sys.argv[3:6]
    tag = sys.argv[6] if len(sys.argv) > 6 else tag_of(op, finetune, seed)  # older results' own names

    def mine(r):  # this curve's rows (this operator, fine-tuning and training seed)
        return (r["operator"], r["finetune"], r["train_seed"]) == (op, finetune, seed)

    rows = merge(dest, FIELDS, mine, curve_rows(res, op, finetune, seed, tag),
                 lambda r: (r["operator"], r["finetune"], r["train_seed"], r["setting"], float(r["minutes"])))
    merge(dest.with_name("guidance_agreement.csv"), AGREEMENT_FIELDS, mine,
          agreement_rows(res, op, finetune, seed, tag),
          lambda r: (r["operator"], r["finetune"], r["train_seed"], float(r["minutes"])))
    pooled = pooled_rows(res, rows, op, finetune)
    if pooled:
        merge(dest.with_name("guidance_seeds.csv"), list(pooled[0]),
              lambda r: (r["operator"], r["finetune"]) == (op, finetune), pooled,
              lambda r: (r["operator"], r["finetune"], float(r["minutes"]), r["setting"]))
    print(dest.read_text(), end="")
    for r in pooled:
        print(f"pooled {r['setting']} {r['finetune']} {r['minutes']} min over seeds {r['train_seeds']}: "
              f"{r['diff']} ± {r['ci95']} resolved={r['resolved']} sign_agrees={r['sign_agrees']}")


if __name__ == "__main__":
    main()
