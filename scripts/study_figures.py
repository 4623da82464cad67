#!/usr/bin/python3
"""The figures of a study's tables, drawn from the CSVs beside them (issue 66), and a run's
training curves.

    scripts/study_figures.py studies/NAME.yaml ...           # results/NAME/*.png where stale
    scripts/study_figures.py --check studies/NAME.yaml ...   # one line per stale figure, exit 1
    scripts/study_figures.py --run RUN_FOLDER [--out FILE.png]   # loss per epoch, a panel a stage
    (--force: draw every figure; --results DIR: one study's figures in another folder than results/NAME)

Each table's CSV (KEY.csv) gets KEY.png: a bar per row, its mean success over training seeds,
each seed's rate a dot, and the paper's figure beside the rows the study gives one (a `paper`
column, or the rows of its `readme:` block). A table whose labels carry minutes of guidance
("10 min", "before fine-tuning"; a label without them: the profile's amount) is drawn as curves
over minutes instead, where its rows make curves. Each comparisons CSV gets a forest plot of the
same name (comparisons.png, KEY_comparisons.png). figures.json beside them records, per PNG, the
sha256 of what it was drawn from (the CSV texts and the part of the study file it reads):
--check compares that record, not pixels, and needs no matplotlib.

scripts/study imports draw_study and check_study; drawing needs Debian's python3-matplotlib.
"""
import argparse
import csv
import hashlib
import io
import json
import math
import os
import pathlib
import re
import sys
import textwrap

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
DEFAULTS = ROOT / "configs/default.yaml"  # the defaults a profile leaves as they are
RECORD = "figures.json"  # beside the PNGs: {png name: sha256 of its inputs}
# Part of every digest: raise it when a figure's drawing changes, so every figure reads stale.
VERSION = 1
WIDTH, DPI = 10.0, 100  # inches, dots per inch: a figure's size depends on its rows only
PLOT_WIDTH, CHAR_WIDTH = 6.0, 0.068  # inches: the axes of bars and forest plots; a label character at 9 pt
MINUTES = re.compile(r"(\d+(?:\.\d+)?) min\b")
BEFORE = "before fine-tuning"  # a label's 0 minutes
MAX_REFERENCES = 4  # rows beside a curve without minutes of their own (the heuristic alone)
PAPER = re.compile(r"^\s*([-+]?\d+(?:\.\d+)?)\s*(?:±|\+-|\+/-)\s*(\d+(?:\.\d+)?)\s*$")
TRIALS = re.compile(r"^\s*(\d+)\s*/\s*(\d+)\s*$")  # the paper's robot trials: "11/20"
# Matplotlib's own defaults, whatever a matplotlibrc says, and nothing that varies between runs.
RC = {"font.size": 9, "axes.titlesize": 10, "axes.spines.top": False, "axes.spines.right": False,
      "svg.hashsalt": "hns", "image.interpolation": "nearest", "savefig.facecolor": "white"}
CLAIM, OTHER, PAPER_COLOR = "#b2182b", "#6f6f6f", "#ffffff"


# ---- reading ------------------------------------------------------------------------------------


def read_text(path):
    with open(path, newline="") as f:
        return f.read()


def csv_rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def number(text):
    """A cell as a finite float, or None (empty, 'inf', 'nan', not a number)."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def numbers(text):
    """A per_seed cell: space-separated numbers ('54.2 58.7', '+6.9 -3.6'); the unreadable dropped."""
    return [v for v in (number(x) for x in (text or "").split()) if v is not None]


def paper_figure(text):
    """The paper's figure as (value, error or None): '86.0 ± 4.3', '11/20' (trials, in %), '55'."""
    text = str(text or "")
    if m := PAPER.match(text):
        return float(m.group(1)), float(m.group(2))
    if (m := TRIALS.match(text)) and int(m.group(2)):
        return 100.0 * int(m.group(1)) / int(m.group(2)), None
    value = number(text)
    return None if value is None else (value, None)


def load_study(path):
    with open(path) as f:
        return yaml.safe_load(f) or {}


def profile_minutes(doc):
    """The minutes of guidance a PE-T run of the study's profile fine-tunes on: the last profile
    that names train.guidance_minutes (methods.pe-t's over the profile's own), else the defaults';
    None where that is 0 (a fraction of D_human, not minutes)."""
    profiles = doc.get("profile") or []
    value = 0
    for config in [DEFAULTS, *(ROOT / p for p in (profiles if isinstance(profiles, list) else [profiles]))]:
        cfg = (yaml.safe_load(read_text(config)) or {}) if pathlib.Path(config).exists() else {}
        for block in (cfg, (cfg.get("methods") or {}).get("pe-t") or {}):
            value = (block.get("train") or {}).get("guidance_minutes", value)
    return float(value) if number(value) else None


def set_minutes(sets):
    """train.guidance_minutes=N among a run's or row's overrides, or None."""
    for kv in sets or []:
        key, _, value = str(kv).partition("=")
        if key.strip() == "train.guidance_minutes" and number(value) is not None:
            return float(value)
    return None


def row_minutes(doc, row):
    """The minutes a row's own overrides, or a run it plays, fine-tune on; None where neither says."""
    found = [set_minutes(row.get("set"))]
    for play in str(row.get("play", "")).split(","):
        run = (doc.get("runs") or {}).get(play.split(":")[0].strip()) or {}
        found.append(set_minutes(run.get("set")))
    return next((m for m in found if m is not None), None)


# ---- what each figure is drawn from -------------------------------------------------------------


def comparisons_csv(results_dir, key):
    return results_dir / ("comparisons.csv" if key == "table" else f"{key}_comparisons.csv")


def paper_rows(doc, key, readme_rows):
    """[setting, label, the paper's figure] of the readme block's rows, where it shows this table."""
    readme = doc.get("readme") or {}
    if readme.get("table", "table") != key:
        return []
    rows = readme_rows if readme_rows is not None else readme.get("rows") or []
    return [[str(r[0]), str(r[1]), str(r[3])] for r in rows if len(r) >= 4]


def is_guidance(text):
    """A table whose labels carry minutes of guidance: curves are tried before bars."""
    return any(MINUTES.search(r.get("policy") or "") for r in csv_rows(text))


def guidance_inputs(doc, table, comparisons_text):
    """What the curves read beside the table: its comparisons (which rows each pairs), the minutes
    each row's runs set, the profile's amount."""
    refs = {str(ref) for ref in table.get("rows") or []}
    rows = {(str(r.get("setting")), str(r.get("label"))): r for r in doc.get("rows") or []}
    pairs = [[str(c[0]), str(c[1]), str(c[2]), str(c[3])] for c in doc.get("comparisons") or []
             if isinstance(c, list) and len(c) == 4 and f"{c[1]} {c[2]}" in refs and f"{c[1]} {c[3]}" in refs]
    minutes = {ref: row_minutes(doc, rows.get(tuple(ref.split(" ", 1)), {})) for ref in sorted(refs)}
    return dict(comparisons_csv=comparisons_text, pairs=pairs, run_minutes=minutes, profile_minutes=profile_minutes(doc))


def study_figures(doc, results_dir, readme_rows=None):
    """{png name: inputs} for every table and comparisons CSV of the study that exists; the inputs
    are all a figure reads, so their digest is what figures.json records."""
    figures, title = {}, str(doc.get("title", ""))
    for key, table in (doc.get("tables") or {}).items():
        path, comparisons = results_dir / f"{key}.csv", comparisons_csv(results_dir, key)
        if not path.exists():
            continue
        text = read_text(path)
        comparisons_text = read_text(comparisons) if comparisons.exists() else ""
        inputs = dict(figure="table", version=VERSION, source=path.name, title=f"{title}: {key}", csv=text,
                      paper=paper_rows(doc, key, readme_rows))
        if is_guidance(text):
            inputs.update(guidance_inputs(doc, table or {}, comparisons_text))
        figures[f"{key}.png"] = inputs
        if comparisons_text:
            figures[f"{comparisons.stem}.png"] = dict(figure="comparisons", version=VERSION, source=comparisons.name,
                                                      title=f"{title}: {key}, paired differences", csv=comparisons_text)
    return figures


def digest(inputs):
    return hashlib.sha256(json.dumps(inputs, sort_keys=True, ensure_ascii=False).encode()).hexdigest()


def read_record(results_dir):
    path = results_dir / RECORD
    try:
        return json.loads(read_text(path)) if path.exists() else {}
    except json.JSONDecodeError:
        return {}  # an unreadable record: every figure reads stale, and is drawn again


def write_atomically(path, data):
    """Bytes to a temporary name beside path, then renamed over it: a reader never sees half."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


# ---- the bars -----------------------------------------------------------------------------------


def row_label(r):
    """'SETTING POLICY', with a mixed team where the label does not already say it."""
    team, policy = r.get("team") or "", r.get("policy") or ""
    return f"{r.get('setting', '')} {policy}" + (f" [{team}]" if "+" in team and team not in policy else "")


def bar_rows(inputs):
    """The table's rows as drawn: label, setting, mean, seeds, the table's own text, the paper's."""
    paper = {(s, l): p for s, l, p in inputs["paper"]}
    rows = []
    for r in csv_rows(inputs["csv"]):
        mean = number(r.get("mean"))
        if mean is None:
            continue
        quoted = r.get("paper") or paper.get((r.get("setting"), r.get("policy")), "")
        rows.append(dict(label=row_label(r), setting=r.get("setting", ""), mean=mean, seeds=numbers(r.get("per_seed")),
                         text=f"{r['mean']} ({r.get('spread') or '-'})", quoted=quoted, paper=paper_figure(quoted)))
    return rows


def setting_colors(settings):
    """One colour a setting, in the order the table first shows them."""
    palette = ["#4c72b0", "#dd8452", "#55a868", "#8172b3", "#937860", "#da8bc3", "#8c8c8c", "#ccb974"]
    order = list(dict.fromkeys(settings))
    return {s: palette[i % len(palette)] for i, s in enumerate(order)}


def bar_positions(rows):
    """Each row's centre, top to bottom: a row with the paper's bar beside takes half as much again."""
    y, out = 0.0, []
    for r in rows:
        step = 1.5 if r["paper"] else 1.0
        out.append(y + step / 2)
        y += step
    return out, y


def seed_offsets(count, height):
    """Where a row's seed dots sit across its bar, so that equal rates stay apart."""
    if count < 2:
        return [0.0] * count
    return [height * (j / (count - 1) - 0.5) * 0.6 for j in range(count)]


def draw_row(ax, r, y, color):
    """One row: its bar, its seeds as dots, and the paper's bar with its error below it."""
    h = 0.42 if r["paper"] else 0.62
    y_own = y - 0.23 if r["paper"] else y
    ax.barh(y_own, r["mean"], height=h, color=color, zorder=2)
    ax.scatter(r["seeds"], [y_own + o for o in seed_offsets(len(r["seeds"]), h)], s=12, color="black",
               edgecolor="white", linewidth=0.5, zorder=3)
    if r["paper"]:
        value, err = r["paper"]
        ax.barh(y + 0.23, value, height=h, color=PAPER_COLOR, edgecolor="#444444", hatch="////", linewidth=0.6,
                xerr=err, error_kw=dict(ecolor="black", capsize=2.5, lw=0.9), zorder=2)


def legend_above(ax, handles, columns):
    ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=columns, frameon=False,
              borderaxespad=0.3, handletextpad=0.5, columnspacing=1.5)


def right_labels(ax, positions, labels, bold=()):
    """A column of text right of the axes, one a row (the figures the table prints)."""
    right = ax.twinx()
    right.set_ylim(ax.get_ylim())
    right.set_yticks(positions, labels)
    right.tick_params(axis="y", length=0)
    right.spines[["top", "right", "left", "bottom"]].set_visible(False)
    for i in bold:
        right.get_yticklabels()[i].set_fontweight("bold")


def bars_figure(plt, inputs):
    """Horizontal bars (labels are long): one a row, the paper's beside where the study gives it."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    rows = bar_rows(inputs)
    positions, depth = bar_positions(rows)
    right = [r["text"] + (f"   paper {r['quoted']}" if r["paper"] else "") for r in rows]
    width = figure_width([r["label"] for r in rows], right)
    fig, ax = plt.subplots(figsize=(width, 1.6 + 0.27 * depth), layout="constrained")
    colors = setting_colors(r["setting"] for r in rows)
    for r, y in zip(rows, positions):
        draw_row(ax, r, y, colors[r["setting"]])
    # A line between settings: the table reads as one block a setting.
    for prev, r, y in zip(rows, rows[1:], positions[1:]):
        if r["setting"] != prev["setting"]:
            ax.axhline(y - (1.5 if r["paper"] else 1.0) / 2, color="#bbbbbb", lw=0.6)
    ax.set_ylim(depth, 0)
    ax.set_yticks(positions, [r["label"] for r in rows])
    ax.tick_params(axis="y", length=0)
    ax.set_xlim(0, 100)
    ax.set_xlabel("success (%)")
    ax.grid(axis="x", color="#e5e5e5", lw=0.6)
    ax.set_axisbelow(True)
    right_labels(ax, positions, right)
    handles = [Patch(color=colors[s], label=s) for s in colors]
    handles.append(Line2D([], [], ls="", marker="o", ms=4, color="black", label="one training seed"))
    if any(r["paper"] for r in rows):
        handles.append(Patch(facecolor=PAPER_COLOR, edgecolor="#444444", hatch="////", label="the paper (± its spread)"))
    legend_above(ax, handles, min(len(handles), 8))
    fig.suptitle(wrapped(inputs["title"] + ": mean success over training seeds (right: mean (spread))", width),
                 x=0.01, ha="left", fontsize=10)
    return fig


def figure_width(labels, right_labels):
    """Inches wide enough for the longest label left of the axes and the text right of them, the
    axes PLOT_WIDTH between (constrained layout collapses the axes where labels do not fit)."""
    longest = lambda texts: max((len(t) for t in texts), default=0)
    return max(WIDTH, PLOT_WIDTH + 0.6 + CHAR_WIDTH * (longest(labels) + longest(right_labels)))


def wrapped(text, inches):
    """A title in lines that fit a figure this many inches wide (a 10 pt character: about 0.085 in)."""
    return "\n".join(textwrap.wrap(text, int(inches / 0.085))) or " "


# ---- the forest plot ----------------------------------------------------------------------------


def forest_rows(inputs):
    """Each comparison as drawn: label, pooled difference and interval, seeds, claim."""
    rows = []
    for c in csv_rows(inputs["csv"]):
        diff, ci = number(c.get("diff")), number(c.get("ci95"))
        if diff is None:
            continue
        rows.append(dict(label=f"{c.get('setting', '')}  {c.get('comparison', '')}", diff=diff, ci=ci or 0.0,
                         seeds=numbers(c.get("per_seed")), claim=c.get("claim") == "yes",
                         text=f"{c['diff']} ± {c.get('ci95') or '-'}" + ("   claim" if c.get("claim") == "yes" else "")))
    return rows


def symmetric_limit(rows):
    """Half the x range, alike on both sides of 0, rounded up to 5 points."""
    extent = [abs(r["diff"]) + r["ci"] for r in rows] + [abs(s) for r in rows for s in r["seeds"]]
    return 5.0 * math.ceil((max(extent, default=0.0) * 1.05 + 0.5) / 5.0)


def forest_figure(plt, inputs):
    """One line a comparison: each seed's difference a dot, the pooled one ± 95% a bar, claims bold."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    rows = forest_rows(inputs)
    width = figure_width([r["label"] for r in rows], [r["text"] for r in rows])
    fig, ax = plt.subplots(figsize=(width, 1.6 + 0.27 * len(rows)), layout="constrained")
    for i, r in enumerate(rows):
        color = CLAIM if r["claim"] else OTHER
        ax.barh(i, 2 * r["ci"], left=r["diff"] - r["ci"], height=0.5, color=color, alpha=0.85 if r["claim"] else 0.3,
                edgecolor=color, linewidth=0.8, zorder=2)
        ax.scatter(r["seeds"], [i] * len(r["seeds"]), s=11, color="black", edgecolor="white", linewidth=0.5, zorder=4)
        ax.plot([r["diff"]] * 2, [i - 0.32, i + 0.32], color="black", lw=1.6 if r["claim"] else 1.0, zorder=3)
    ax.axvline(0, color="black", lw=0.8, zorder=1)
    limit = symmetric_limit(rows)
    ax.set_xlim(-limit, limit)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_yticks(range(len(rows)), [r["label"] for r in rows])
    ax.tick_params(axis="y", length=0)
    claims = [i for i, r in enumerate(rows) if r["claim"]]
    for i in claims:
        ax.get_yticklabels()[i].set_fontweight("bold")
    ax.grid(axis="x", color="#e5e5e5", lw=0.6)
    ax.set_axisbelow(True)
    ax.set_xlabel("A - B, success (percentage points), paired on the same games")
    right_labels(ax, range(len(rows)), [r["text"] for r in rows], bold=claims)
    handles = [Patch(color=CLAIM, alpha=0.85, label="claim: pooled difference ± 95%"),
               Patch(color=OTHER, alpha=0.3, label="not a claim"),
               Line2D([], [], color="black", lw=1.2, label="pooled difference"),
               Line2D([], [], ls="", marker="o", ms=4, color="black", label="one training seed")]
    legend_above(ax, handles, 4)
    fig.suptitle(wrapped(inputs["title"] + " (claim: resolved, every seed of the pooled sign, two seeds or more)", width),
                 x=0.01, ha="left", fontsize=10)
    return fig


# ---- the guidance curves ------------------------------------------------------------------------


def label_minutes(label):
    """The minutes a label carries ('10 min'; 'before fine-tuning': 0), or None."""
    if m := MINUTES.search(label):
        return float(m.group(1))
    return 0.0 if BEFORE in label else None


def base_label(label):
    """A label less its minutes: what the rows of one curve share ('pe-t (own frame, 10 min)' -> 'pe-t (own frame)')."""
    text = MINUTES.sub("", label, count=1) if MINUTES.search(label) else label.replace(BEFORE, "", 1)
    text = re.sub(r"\(\s*,?\s*\)", "", text)
    text = re.sub(r"\(\s*,\s*", "(", re.sub(r",\s*\)", ")", text))
    return re.sub(r"\s+", " ", text).strip()


def policy_token(label):
    """The policies a label names, before its parenthesis ('il-long+pe-t (own frame)' -> 'il-long+pe-t')."""
    return re.split(r"[\s(]", label.strip(), maxsplit=1)[0]


def curve_for_plain(groups, r):
    """The curve a row without minutes belongs on: the one its label names exactly, else the one
    curve of its setting and team whose policies are its own; None: no single one."""
    same = [k for k in groups if k[:2] == (r["setting"], r["team"])]
    exact = [k for k in same if k[2] == r["policy"]]
    near = [k for k in same if policy_token(k[2]) == policy_token(r["policy"])]
    return exact[0] if exact else (near[0] if len(near) == 1 else None)


def group_rows(inputs):
    """{(setting, team, base label): [(minutes, row)]} and the rows beside them (no minutes, no curve)."""
    rows = [r for r in csv_rows(inputs["csv"]) if number(r.get("mean")) is not None]
    groups, plain, references = {}, [], []
    for r in rows:
        r = {"setting": "", "policy": "", "team": "", **{k: v or "" for k, v in r.items() if k is not None}}
        minutes = label_minutes(r["policy"])
        if minutes is None:
            plain.append(r)
        else:
            groups.setdefault((r["setting"], r["team"], base_label(r["policy"])), []).append((minutes, r))
    for r in plain:
        key = curve_for_plain(groups, r)
        minutes = inputs["run_minutes"].get(f"{r['setting']} {r['policy']}")
        minutes = inputs["profile_minutes"] if minutes is None else minutes
        if key is None or not minutes:
            references.append(r)
        else:
            groups[key].append((minutes, r))
    return groups, references


def paired_gain(inputs, setting, label, zero_label):
    """The comparison row of label over the curve's 0 minutes, from the comparisons CSV, or None."""
    names = [p[0] for p in inputs["pairs"] if p[1] == setting and p[2] == label and p[3] == zero_label]
    for c in csv_rows(inputs["comparisons_csv"]) if names else []:
        if c.get("comparison") == names[0] and c.get("setting") == setting and number(c.get("ci95")) is not None:
            return dict(ci=number(c["ci95"]), claim=c.get("claim") == "yes")
    return None


def curve_points(inputs, key, points):
    """A curve's points by minutes: mean, spread, seeds, and its paired gain over 0 minutes."""
    zero = next((r["policy"] for m, r in points if m == 0), None)
    out = []
    for minutes, r in sorted(points, key=lambda p: p[0]):
        gain = paired_gain(inputs, key[0], r["policy"], zero) if zero is not None and minutes else None
        out.append(dict(minutes=minutes, mean=number(r["mean"]), spread=number(r.get("spread")),
                        seeds=numbers(r.get("per_seed")), gain=gain))
    return out


def curve_name(key):
    setting, team, base = key
    return f"{setting} {base}".strip() + (f" [{team}]" if "+" in team and team not in base else "")


def guidance_curves(inputs):
    """The table as curves over minutes of guidance, or None where its rows make none: a curve with
    two rows at one amount, or of one point, or more rows beside the curves than MAX_REFERENCES."""
    if "run_minutes" not in inputs:
        return None
    groups, references = group_rows(inputs)
    for points in groups.values():
        amounts = [m for m, _ in points]
        if len(amounts) < 2 or len(set(amounts)) != len(amounts):
            return None
    if not groups or len(references) > MAX_REFERENCES:
        return None
    curves = [dict(name=curve_name(k), points=curve_points(inputs, k, p)) for k, p in groups.items()]
    return dict(curves=curves, references=[dict(name=row_label(r), mean=number(r["mean"])) for r in references])


def draw_curve(ax, curve, color, dodge):
    """One curve: its means joined, ± the spread over seeds as a band, each seed a dot, the paired
    95% interval of the gain over 0 minutes as an error bar about the point, claims named; shifted
    dodge minutes sideways, so that curves at one amount do not hide each other's bars."""
    pts = [dict(p, minutes=p["minutes"] + dodge) for p in curve["points"]]
    xs, means = [p["minutes"] for p in pts], [p["mean"] for p in pts]
    ax.plot(xs, means, marker="o", ms=5, color=color, lw=1.6, label=curve["name"], zorder=3)
    if all(p["spread"] is not None for p in pts):
        ax.fill_between(xs, [p["mean"] - p["spread"] for p in pts], [p["mean"] + p["spread"] for p in pts],
                        color=color, alpha=0.13, lw=0, zorder=1)
    for p in pts:
        ax.scatter([p["minutes"]] * len(p["seeds"]), p["seeds"], s=9, color=color, alpha=0.55, lw=0, zorder=2)
        if p["gain"]:
            ax.errorbar(p["minutes"], p["mean"], yerr=p["gain"]["ci"], fmt="none", ecolor=color, capsize=4, lw=1.1,
                        zorder=3)
        if p["gain"] and p["gain"]["claim"]:
            ax.annotate("claim", (p["minutes"], p["mean"] + p["gain"]["ci"]), xytext=(0, 3), textcoords="offset points",
                        ha="center", fontsize=8, fontweight="bold", color=color)


def curve_limits(found):
    """The y range every point, band, interval and dot fits in, within 0-100."""
    values = [r["mean"] for r in found["references"]]
    for c in found["curves"]:
        for p in c["points"]:
            half = max(p["spread"] or 0.0, p["gain"]["ci"] if p["gain"] else 0.0)
            values += [p["mean"] - half, p["mean"] + half + 2.0, *p["seeds"]]
    return max(0.0, 5 * math.floor(min(values) / 5) - 2), min(102.0, 5 * math.ceil(max(values) / 5) + 2)


def curves_figure(plt, inputs, found):
    """Success over minutes of guidance, one line a setting and team; rows without minutes dashed."""
    fig, ax = plt.subplots(figsize=(WIDTH, 5.2), layout="constrained")
    colors = setting_colors(c["name"] for c in found["curves"])
    amounts = sorted({p["minutes"] for c in found["curves"] for p in c["points"]})
    step = 0.008 * (amounts[-1] - amounts[0])
    for i, c in enumerate(found["curves"]):
        draw_curve(ax, c, colors[c["name"]], step * (i - (len(found["curves"]) - 1) / 2))
    for i, r in enumerate(found["references"]):
        ax.axhline(r["mean"], color="#555555", lw=1.0, ls=(0, (4, 2 + i)), label=f"{r['name']} (no guidance)", zorder=2)
    ax.set_xticks(amounts, [f"{m:g}" for m in amounts])
    ax.set_ylim(*curve_limits(found))
    ax.set_xlabel("minutes of guidance PE-T is fine-tuned on (0: before fine-tuning)")
    ax.set_ylabel("success (%)")
    ax.grid(color="#e5e5e5", lw=0.6)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.set_title("line: mean over training seeds; dots: each seed; band: ± their spread; "
                 "error bar: the paired 95% interval of the gain over 0 minutes, about the point", loc="left", fontsize=8)
    fig.suptitle(wrapped(inputs["title"], WIDTH), x=0.01, ha="left", fontsize=10)
    return fig


# ---- the training curves of a run ---------------------------------------------------------------


def stage_epochs(text):
    """{stage: {epoch: (train loss, val loss)}}, stages in the order they trained; a resumed run's
    repeated epoch keeps its last row."""
    stages = {}
    for r in csv_rows(text):
        epoch = number(r.get("epoch"))
        if r.get("stage") and epoch is not None:
            stages.setdefault(r["stage"], {})[int(epoch)] = (number(r.get("train_loss")), number(r.get("val_loss")))
    return stages


def draw_stage(ax, stage, epochs):
    """One stage's panel: training and validation loss per epoch, the best validation epoch starred."""
    from matplotlib.ticker import MaxNLocator
    xs = sorted(epochs)
    train, val = [epochs[x][0] for x in xs], [epochs[x][1] for x in xs]
    ax.plot(xs, [math.nan if v is None else v for v in train], marker="o", ms=3.5, label="training loss")
    ax.plot(xs, [math.nan if v is None else v for v in val], marker="s", ms=3.5, label="validation loss")
    scored = [(v, x) for x, v in zip(xs, val) if v is not None]
    if scored:
        best, at = min(scored)
        ax.scatter([at], [best], marker="*", s=90, color="black", zorder=3, label=f"best validation (epoch {at})")
    ax.set_title(stage)
    ax.set_xlabel("epoch")
    ax.set_ylabel("loss")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(color="#e5e5e5", lw=0.6)
    ax.legend(frameon=False, fontsize=8)


def training_figure(plt, text, title):
    stages = stage_epochs(text)
    if not stages:
        return None
    cols = min(len(stages), 3)
    rows = math.ceil(len(stages) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.0 * cols, 0.6 + 3.1 * rows), layout="constrained", squeeze=False)
    for ax, (stage, epochs) in zip(axes.flat, stages.items()):
        draw_stage(ax, stage, epochs)
    for ax in list(axes.flat)[len(stages):]:
        ax.set_visible(False)
    fig.suptitle(wrapped(title, 4.0 * cols), x=0.01, ha="left", fontsize=10)
    return fig


def draw_run(run_folder, out=None):
    """RUN_FOLDER/metrics.csv as one panel a stage, to out (default RUN_FOLDER/metrics.png)."""
    folder = pathlib.Path(run_folder)
    metrics = folder / "metrics.csv"
    if not metrics.exists():
        raise FigureError(f"{metrics}: no such file (a run folder of `hns train` holds one)")
    plt = pyplot()
    fig = training_figure(plt, read_text(metrics), f"{folder.resolve().name}: loss per epoch ({metrics.name})")
    if fig is None:
        raise FigureError(f"{metrics}: no epoch rows (stage,epoch,train_loss,val_loss,...)")
    out = pathlib.Path(out) if out else folder / "metrics.png"
    save(plt, fig, out)
    return out


# ---- drawing and checking a study ---------------------------------------------------------------


class FigureError(Exception):
    pass


def pyplot():
    """matplotlib's pyplot on the Agg backend, its default style and ours (imported here: --check
    needs none)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.style.use("default")
    plt.rcParams.update(RC)
    return plt


def save(plt, fig, path):
    """The PNG, the same bytes from the same inputs (no software version, no date), atomically;
    a margin round it, so that the text at an edge does not touch it."""
    fig.get_layout_engine().set(w_pad=0.1, h_pad=0.08)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, buf.getvalue())


def figure_of(plt, inputs):
    """The figure its inputs call for: a forest plot, curves where a guidance table makes them, else bars."""
    if inputs["figure"] == "comparisons":
        return forest_figure(plt, inputs)
    found = guidance_curves(inputs)
    return curves_figure(plt, inputs, found) if found else bars_figure(plt, inputs)


def draw_study(study_path, results_dir, readme_rows=None, force=False):
    """Draws every figure of the study whose inputs changed since figures.json recorded them (all,
    with force), removes the recorded figures whose tables are gone, and returns every figure's path
    (drawn or already current). readme_rows: the readme block's rows, [setting, label, shown as,
    the paper's figure], where the caller has them (default: the study file's)."""
    results_dir = pathlib.Path(results_dir)
    figures = study_figures(load_study(study_path), results_dir, readme_rows)
    record = read_record(results_dir)
    fresh = {png: digest(inputs) for png, inputs in figures.items()}
    plt = None
    for png, inputs in figures.items():
        if force or record.get(png) != fresh[png] or not (results_dir / png).exists():
            plt = plt or pyplot()
            save(plt, figure_of(plt, inputs), results_dir / png)
    # A figure recorded here whose table the study no longer makes: this module drew it, it goes.
    for png in sorted(set(record) - set(fresh)):
        if png.endswith(".png") and "/" not in png:
            (results_dir / png).unlink(missing_ok=True)
    if fresh != record and (fresh or (results_dir / RECORD).exists()):
        write_atomically(results_dir / RECORD, (json.dumps(fresh, indent=1, sort_keys=True) + "\n").encode())
    return [results_dir / png for png in figures]


def shown(path):
    """A path as a problem line names it: relative to here where it can be."""
    try:
        return str(pathlib.Path(path).resolve().relative_to(pathlib.Path.cwd()))
    except ValueError:
        return str(path)


def check_study(study_path, results_dir, readme_rows=None):
    """One line per figure that is missing or was drawn from other inputs than today's CSVs and
    study file, or that figures.json records for a table the study no longer has; [] when current."""
    results_dir = pathlib.Path(results_dir)
    figures = study_figures(load_study(study_path), results_dir, readme_rows)
    record = read_record(results_dir)
    redraw = f"`scripts/study_figures.py {study_path}` draws it"
    problems = []
    for png, inputs in figures.items():
        path = results_dir / png
        if not path.exists():
            problems.append(f"{shown(path)}: missing (drawn from {inputs['source']}); {redraw}")
        elif png not in record:
            problems.append(f"{shown(path)}: not in {RECORD}, so not known to be drawn from today's {inputs['source']}; {redraw}")
        elif record[png] != digest(inputs):
            problems.append(f"{shown(path)}: stale: {inputs['source']} or the study file changed since it was drawn; {redraw}")
    for png in sorted(set(record) - set(figures)):
        problems.append(f"{shown(results_dir / png)}: recorded in {RECORD}, but the study has no table it is drawn from")
    return problems


# ---- command line -------------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study", nargs="*", help="studies/NAME.yaml (its figures: results/NAME/)")
    ap.add_argument("--check", action="store_true", help="fail where a figure is stale (compares inputs, not pixels)")
    ap.add_argument("--force", action="store_true", help="draw every figure, current or not")
    ap.add_argument("--results", help="the results folder of the one study given (default results/NAME)")
    ap.add_argument("--run", help="a run folder: draw its metrics.csv, a panel a stage")
    ap.add_argument("--out", help="--run: the PNG (default RUN_FOLDER/metrics.png)")
    args = ap.parse_args(argv)
    if not args.run and not args.study or args.results and len(args.study) != 1:
        ap.error("give studies/NAME.yaml ... (--results with one study only), or --run RUN_FOLDER")
    try:
        if args.run:
            print(f"study_figures: {draw_run(args.run, args.out)}")
        ok = True
        for study in args.study:
            results = pathlib.Path(args.results) if args.results else ROOT / "results" / pathlib.Path(study).stem
            if args.check:
                problems = check_study(study, results)
                print("\n".join(f"study_figures: {p}" for p in problems), end="\n" if problems else "")
                ok = ok and not problems
            else:
                paths = draw_study(study, results, force=args.force)
                print(f"study_figures: {pathlib.Path(study).stem}: {len(paths)} figures current")
    except (OSError, yaml.YAMLError, FigureError) as e:
        sys.exit(f"study_figures: {e}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
