#!/usr/bin/python3
"""Learning curves of the training campaign (scripts/train_campaign.sh).

    training_curve.py append LOG.csv CURVE.csv --stage K --batch B   the stage's validation rows, replacing
                                                                    earlier rows of stage K
    training_curve.py plot CURVE.csv OUT.png                         median, % <= 10 and % <= 30 per class
    training_curve.py compare OUT.png --batch B LABEL=LOG.csv ...    variants of one stage side by side:
                                                                    Large and Small medians, None % <= 30

LOG.csv is a trainer checkpoint folder's log.csv; CURVE.csv has one row per validation: the stage, the step
in it, the pair-steps of the whole campaign (every earlier stage's steps times its batch), and the metrics.
"""

import argparse
import csv
import os
import sys

CLASSES = ["large", "small", "none"]
METRICS = ["val_loss"] + [f"val_{m}_{c}_{u}" for c in CLASSES
                          for m, u in (("median", "deg"), ("within10", "percent"), ("within30", "percent"))]
FIELDS = ["stage", "step", "pair_steps"] + METRICS + ["ms_per_pair"]


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def append(log_path, curve_path, stage, batch):
    log = read_rows(log_path)
    missing = [f for f in METRICS if log and f not in log[0]]
    if not log or missing:
        sys.exit(f"{log_path}: no validation rows with {', '.join(missing or METRICS)}")
    earlier = [r for r in read_rows(curve_path) if int(r["stage"]) < stage]
    start = max((int(r["pair_steps"]) for r in earlier), default=0)
    rows = earlier + [{"stage": stage, "step": r["step"], "pair_steps": start + int(r["step"]) * batch,
                       **{f: r[f] for f in METRICS}, "ms_per_pair": r.get("ms_per_pair", "")} for r in log]
    partial = curve_path + ".tmp"
    with open(partial, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(partial, curve_path)
    print(f"[training_curve] {curve_path}: {len(rows)} rows, {rows[-1]['pair_steps']} pair-steps")


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(figure, png_path):  # through a temporary file, so that a failed write leaves the old picture
    figure.tight_layout()
    partial = png_path + ".tmp.png"
    figure.savefig(partial, dpi=90)
    os.replace(partial, png_path)


def plot(curve_path, png_path):
    plt = pyplot()
    rows = read_rows(curve_path)
    if not rows:
        sys.exit(f"{curve_path}: no rows")
    x = [int(r["pair_steps"]) / 1000 for r in rows]
    figure, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    colours = {"large": "tab:green", "small": "tab:orange", "none": "tab:red"}
    for axis, (metric, unit, title) in zip(axes, [("median", "deg", "validation median error, deg"),
                                                  ("within10", "percent", "% of pairs within 10 deg"),
                                                  ("within30", "percent", "% of pairs within 30 deg")]):
        for c in CLASSES:
            y = [float(r[f"val_{metric}_{c}_{unit}"]) for r in rows]
            axis.plot(x, y, marker=".", color=colours[c], label=c.capitalize())
        for r, xi in zip(rows, x):  # stage boundaries
            if r["step"] == "0":
                axis.axvline(xi, color="0.8", linewidth=0.8, zorder=0)
        axis.set_title(title, fontsize=10)
        axis.set_xlabel("thousand pair-steps")
        axis.grid(alpha=0.3)
    axes[0].set_yscale("log")
    axes[0].legend(title="overlap")
    name = os.path.splitext(os.path.basename(curve_path))[0]
    stages = int(rows[-1]["stage"])
    figure.suptitle(f"{name}: {x[-1]:.0f}k pair-steps in {stages} stage{'s' if stages > 1 else ''}", fontsize=11)
    save(figure, png_path)
    print(f"[training_curve] {png_path}")


def compare(png_path, variants, batch):
    plt = pyplot()
    curves = []
    for variant in variants:
        label, sep, path = variant.partition("=")
        rows = [r for r in read_rows(path) if r.get("val_loss")]
        if not sep or not rows:
            sys.exit(f"{variant}: expected LABEL=LOG.csv with validation rows")
        curves.append((label, rows))
    panels = [("val_median_large_deg", "Large: validation median, deg"),
              ("val_median_small_deg", "Small: validation median, deg"),
              ("val_within30_none_percent", "None: % of pairs within 30 deg")]
    figure, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for axis, (field, title) in zip(axes, panels):
        for label, rows in curves:
            axis.plot([int(r["step"]) * batch / 1000 for r in rows], [float(r[field]) for r in rows], marker=".",
                      label=label)
        axis.set_title(title, fontsize=10)
        axis.set_xlabel("thousand pair-steps in the stage")
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    save(figure, png_path)
    print(f"[training_curve] {png_path}: {len(curves)} variants")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    a = sub.add_parser("append")
    a.add_argument("log")
    a.add_argument("curve")
    a.add_argument("--stage", type=int, required=True)
    a.add_argument("--batch", type=int, required=True)
    p = sub.add_parser("plot")
    p.add_argument("curve")
    p.add_argument("png")
    c = sub.add_parser("compare")
    c.add_argument("png")
    c.add_argument("variants", nargs="+", metavar="LABEL=LOG.csv")
    c.add_argument("--batch", type=int, required=True)
    args = parser.parse_args()
    if args.command == "append":
        append(args.log, args.curve, args.stage, args.batch)
    elif args.command == "compare":
        compare(args.png, args.variants, args.batch)
    else:
        plot(args.curve, args.png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
