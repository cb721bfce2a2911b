#!/usr/bin/python3
"""Figures of a `trifuse bench` run, drawn from its predictions.csv and metrics.json.

Usage: bench_figures.py RUN_DIR  -> RUN_DIR/figures/*.png, one file name per line on stdout.

Per protocol: the (x, y) scatter of the estimates coloured by location (the paper's figure), the
violin plot of d per action, the confusion matrices of the direction, and the position error
against the true range. Needs matplotlib (Debian: python3-matplotlib; run with /usr/bin/python3).
"""
import csv
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ACTIONS = ["L", "S", "R"]


def read_predictions(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            for k in ("truth_x_m", "truth_y_m", "x_m", "y_m", "d", "latency_ms", "in_view"):
                r[k] = float(r[k]) if r[k] not in ("", "nan") else math.nan
            r["valid"] = r["valid"] == "1"
            rows.append(r)
    return rows


def grid(n):
    cols = min(n, 3)
    return (n + cols - 1) // cols, cols


def save(fig, out, title=None, axes=None, used=0):
    """Hides the unused cells of a subplot grid, titles, saves at 110 dpi and closes `fig`."""
    if axes is not None:
        for ax in list(axes.flat)[used:]:
            ax.axis("off")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def scatter(rows, estimators, protocol, out):
    nr, nc = grid(len(estimators))
    fig, axes = plt.subplots(nr, nc, figsize=(4.2 * nc, 5.0 * nr), squeeze=False)
    for ax, est in zip(axes.flat, estimators):
        mine = [r for r in rows if r["estimator"] == est and r["valid"]]
        locs = sorted({(r["truth_x_m"], r["truth_y_m"]) for r in rows if r["estimator"] == est})
        cmap = plt.get_cmap("tab20", max(1, len(locs)))
        colour = {loc: cmap(i % 20) for i, loc in enumerate(locs)}
        ax.scatter([r["x_m"] for r in mine], [r["y_m"] for r in mine], s=6, alpha=0.5,
                   c=[colour[(r["truth_x_m"], r["truth_y_m"])] for r in mine])
        ax.scatter([l[0] for l in locs], [l[1] for l in locs], marker="+", c="k", s=30, linewidths=0.8)
        n = sum(1 for r in rows if r["estimator"] == est)
        ax.set_title(f"{est}\nvalid {len(mine)}/{n}", fontsize=9)
        ax.set_xlim(0, 2)
        ax.set_ylim(0, 4)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    save(fig, out, f"Estimates by location ({protocol}); + marks the truth", axes, len(estimators))


def violin(rows, estimators, protocol, out):
    fig, ax = plt.subplots(figsize=(max(6, 1.8 * len(estimators)), 4))
    data, pos, labels = [], [], []
    for i, est in enumerate(estimators):
        for j, a in enumerate(ACTIONS):
            d = [r["d"] for r in rows if r["estimator"] == est and r["valid"] and r["truth_direction"] == a]
            if d:
                data.append(d)
                pos.append(i * 4 + j)
        labels.append((i * 4 + 1, est))
    if data:
        parts = ax.violinplot(data, positions=pos, showmeans=True, widths=0.9)
        for b in parts["bodies"]:
            b.set_alpha(0.5)
    for y in (0.0, 0.5, 1.0):
        ax.axhline(y, color="grey", lw=0.5, ls=":")
    ax.set_xticks([p for p, _ in labels])
    ax.set_xticklabels([e for _, e in labels], fontsize=8)
    ax.set_ylabel("estimated d (L 0, S 0.5, R 1)")
    ax.set_title(f"d per true action L / S / R ({protocol}, valid estimates)")
    save(fig, out)


def confusion(metrics, estimators, protocol, out):
    nr, nc = grid(len(estimators))
    fig, axes = plt.subplots(nr, nc, figsize=(3.3 * nc, 3.2 * nr), squeeze=False)
    for ax, est in zip(axes.flat, estimators):
        row = next((r for r in metrics["results"] if r["estimator"] == est and r["protocol"] == protocol
                    and r["condition"] == "all"), None)
        counts = row["direction"]["confusion_counts"] if row else [[0] * 3] * 3
        tot = [max(1, sum(c)) for c in counts]
        m = [[counts[i][j] / tot[i] for j in range(3)] for i in range(3)]
        ax.imshow(m, vmin=0, vmax=1, cmap="Blues")
        for i in range(3):
            for j in range(3):
                ax.text(j, i, f"{m[i][j]:.2f}\n({counts[i][j]})", ha="center", va="center", fontsize=7,
                        color="white" if m[i][j] > 0.6 else "black")
        ax.set_xticks(range(3))
        ax.set_yticks(range(3))
        ax.set_xticklabels(ACTIONS)
        ax.set_yticklabels(ACTIONS)
        ax.set_xlabel("estimated")
        ax.set_ylabel("true")
        ax.set_title(est, fontsize=9)
    save(fig, out, f"Direction confusion ({protocol}, valid estimates)", axes, len(estimators))


def error_vs_range(rows, estimators, protocol, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    for est in estimators:
        by_y = defaultdict(list)
        for r in rows:
            if r["estimator"] == est and r["valid"]:
                by_y[round(r["truth_y_m"], 2)].append(math.hypot(r["x_m"] - r["truth_x_m"], r["y_m"] - r["truth_y_m"]))
        ys = sorted(by_y)
        if not ys:
            continue
        rmse = [math.sqrt(sum(e * e for e in by_y[y]) / len(by_y[y])) for y in ys]
        ax.plot([y - 0.5 for y in ys], rmse, marker="o", label=est)
    ax.set_yscale("log")
    ax.set_xlabel("true range ahead of the head, y - 0.5 [m]")
    ax.set_ylabel("position RMSE [m] (valid estimates)")
    ax.set_title(f"Error against range ({protocol})")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    save(fig, out)


def main():
    run = sys.argv[1]
    rows = read_predictions(os.path.join(run, "predictions.csv"))
    with open(os.path.join(run, "metrics.json")) as f:
        metrics = json.load(f)
    os.makedirs(os.path.join(run, "figures"), exist_ok=True)
    protocols = list(dict.fromkeys(r["protocol"] for r in rows))
    estimators = list(dict.fromkeys(r["estimator"] for r in rows))
    for p in protocols:
        mine = [r for r in rows if r["protocol"] == p]
        for name, draw in (("scatter", lambda o: scatter(mine, estimators, p, o)),
                           ("violin_d", lambda o: violin(mine, estimators, p, o)),
                           ("confusion", lambda o: confusion(metrics, estimators, p, o)),
                           ("error_vs_range", lambda o: error_vs_range(mine, estimators, p, o))):
            fname = f"{name}_{p}.png"
            draw(os.path.join(run, "figures", fname))
            print(fname)


if __name__ == "__main__":
    main()
