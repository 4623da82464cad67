"""The difference in success between two evaluations of the same episodes, with its
paired 95% interval: `hns eval` JSONs of two policies (or teams) on the same settings,
seeds and episode counts. Each episode (seed, index) is one pair; the interval is
mean(d) +- 1.96 * sd(d) / sqrt(n) over the per-episode differences d in {-1, 0, 1}.

    /usr/bin/python3 scripts/paired_diff.py A.json B.json
    # diff_points=<100 * (A - B)> ci95_points=<half-width> pairs=<n> a=<%> b=<%> resolved=<yes|no>

`resolved=yes` where the interval excludes 0: only then is the difference a claim.
"""
import json
import math
import sys


def outcomes(path):
    with open(path) as f:
        data = json.load(f)
    if "episodes" not in data:
        sys.exit(f"{path}: no per-episode outcomes (an hns eval JSON lists them under 'episodes')")
    return data.get("setting"), {(e["seed"], e["episode"]): 1.0 if e["success"] else 0.0 for e in data["episodes"]}


def paired(a, b):
    keys = sorted(set(a) & set(b))
    d = [a[k] - b[k] for k in keys]
    n = len(d)
    mean = sum(d) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1)) if n > 1 else float("inf")
    return mean, 1.96 * sd / math.sqrt(n), n, sum(a[k] for k in keys) / n, sum(b[k] for k in keys) / n


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    (sa, a), (sb, b) = outcomes(sys.argv[1]), outcomes(sys.argv[2])
    if sa != sb:
        sys.exit(f"{sys.argv[1]} is {sa} and {sys.argv[2]} is {sb}: not the same episodes")
    if set(a) != set(b):
        sys.exit(f"{sys.argv[1]} and {sys.argv[2]} hold different (seed, episode) pairs: "
                 f"{len(set(a) ^ set(b))} in one only")
    mean, half, n, ra, rb = paired(a, b)
    resolved = "yes" if abs(mean) > half else "no"
    print(f"diff_points={100 * mean:.1f} ci95_points={100 * half:.1f} pairs={n} a={100 * ra:.1f} b={100 * rb:.1f} "
          f"resolved={resolved}")


if __name__ == "__main__":
    main()
