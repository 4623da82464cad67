"""The paired statistics every table uses, in one place (standard library only): two `hns eval`
JSONs of the same episodes paired game by game, the difference in success (or, on the games both
won, in the last capture's time) with its paired 95% interval, its pooling over training seeds and
the claim rule. scripts/paired_diff.py is its command-line face; scripts/study imports it.

Each episode (seed, index) is one pair; the interval is mean(d) +- 1.96 * sd(d) / sqrt(n) over the
per-episode differences d. Several training seeds pool their paired games (each keyed apart by its
seed's place), and each seed keeps its own difference. A difference over training seeds is a claim
only where it is resolved (the interval excludes 0), every seed's own difference has the pooled
one's sign, and there are at least two seeds.
"""
import json
import math
import sys


FORMAT_VERSION = 2  # the newest eval JSON this module reads (src/eval/evaluate.cpp writes it)


def load(path):
    """An `hns eval` JSON's document, checked to be one this module reads."""
    with open(path) as f:
        try:
            data = json.load(f)
        except json.JSONDecodeError as e:
            sys.exit(f"{path}: not an eval JSON ({e})")
    version = data.get("format_version", 1)
    if version > FORMAT_VERSION or "episodes" not in data:
        sys.exit(f"{path}: not an eval JSON this script reads (format_version {version}; "
                 f"per-episode outcomes under 'episodes')")
    return data


def episode_outcomes(data):
    """{(seed, episode): 1.0 won, 0.0 lost}."""
    return {(e["seed"], e["episode"]): 1.0 if e["success"] else 0.0 for e in data["episodes"]}


def episode_captures(data):
    """{(seed, episode): the last capture's time (s)} of the games won: paired, the games both won."""
    return {(e["seed"], e["episode"]): e["last_capture_s"] for e in data["episodes"] if e["success"]}


def episode_figures(data, key):
    """Every episode's value of an optional per-episode figure (spread_m, close_in_deg), in file
    order, the episodes without one (null, or a file from before it) left out."""
    return [e[key] for e in data["episodes"] if e.get(key) is not None]


def read_eval(path):
    """One `hns eval` JSON as a dict: setting, team ('single' or 'K+M'), plays (each distinct
    policy's run as given, in team order: 'heuristic', a run folder or a checkpoint), eval_seeds
    (the seeds, in order), episodes (per seed), precision, success (the mean), guided (an operator
    played beside the seekers), config (the resolved config's text), outcomes and captures; the
    seekers' collaboration: collaboration (the file has the figures: games before them do not),
    spreads and close_ins (the episodes' spread_m and close_in_deg that are not null). Format 1 (no
    format_version) keeps the plays and precision only in its config text; a JSON of outcomes
    only (a test's) has neither."""
    data = load(path)
    plays, precision = None, None
    if data.get("format_version", 1) >= 2:
        plays, precision = [p["run"] for p in data["policies"]], data["precision"]
    elif "config" in data:
        import yaml  # python3-yaml: format 1 keeps its policies in the config text
        ev = yaml.safe_load(data["config"])["eval"]
        plays = [p.split("=", 1)[-1] for p in str(ev["policy"]).split(",")]
        precision = ev.get("precision", "fp32")
    seeds = data.get("seeds", [])
    return dict(setting=data.get("setting"), team=data.get("team", "single"), plays=plays,
                eval_seeds=tuple(s["seed"] for s in seeds), episodes=seeds[0]["episodes"] if seeds else None,
                precision=precision, success=data.get("success_mean"), guided="human_share" in data,
                config=data.get("config", ""), outcomes=episode_outcomes(data), captures=episode_captures(data),
                collaboration=any("spread_m" in e for e in data["episodes"]),
                spreads=episode_figures(data, "spread_m"), close_ins=episode_figures(data, "close_in_deg"))


def pair_of(path_a, path_b, common):
    """The two evaluations' outcomes, checked to be of the same episodes (common: those both hold)."""
    (sa, a), (sb, b) = [(d.get("setting"), episode_outcomes(d)) for d in (load(path_a), load(path_b))]
    if sa != sb:
        sys.exit(f"{path_a} is {sa} and {path_b} is {sb}: not the same episodes")
    if not set(a) & set(b) or (set(a) != set(b) and not common):
        sys.exit(f"{path_a} and {path_b} hold different (seed, episode) pairs: "
                 f"{len(set(a) ^ set(b))} in one only (--common pairs those both hold)")
    return a, b


def paired(a, b):
    """The paired difference over the episodes both hold: (mean of a - b, its 95% half-width,
    pairs, a's rate, b's rate), fractions of 1."""
    keys = sorted(set(a) & set(b))
    d, n = [a[k] - b[k] for k in keys], len(keys)
    if not n:
        return math.nan, math.nan, 0, math.nan, math.nan
    mean = sum(d) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1)) if n > 1 else float("inf")
    return mean, 1.96 * sd / math.sqrt(n), n, sum(a[k] for k in keys) / n, sum(b[k] for k in keys) / n


def pooled(pairs):
    """Several training seeds' (A, B) outcomes: the paired statistics over all their games (each
    seed's keyed apart by its place) and each seed's own difference."""
    pooled_a = {(k,) + key: v for k, (a, _) in enumerate(pairs) for key, v in a.items()}
    pooled_b = {(k,) + key: v for k, (_, b) in enumerate(pairs) for key, v in b.items()}
    return paired(pooled_a, pooled_b), [paired(a, b)[0] for a, b in pairs]


def resolved(diff, half):
    """The interval excludes 0."""
    return abs(diff) > half


def sign_agrees(own, diff):
    """Every training seed's own difference has the pooled difference's sign (a 0 never agrees)."""
    return all(x * diff > 0 for x in own)


def claim(diff, half, own):
    """The claim rule: resolved, every seed's sign agreeing, and at least two training seeds."""
    return resolved(diff, half) and sign_agrees(own, diff) and len(own) > 1
