#!/usr/bin/python3
"""The reliability of the network's sigma as a picture (scripts/accuracy_report.sh): for each split, its
pairs binned by the sigma their estimate carries (equal counts), each bin's predicted median error (the
Maxwell median 1.5382 times its mean sigma, model/rotation_calibration.h) against the median error it has.
On the diagonal sigma is right; below it sigma is too small (overconfident).

    reliability_plot.py OUT.png LABEL=PREDICTIONS.csv ...   (rotation_model_evaluator's predictions.csv;
                                                           the rows of its network method)
"""
import csv
import statistics
import sys

from training_curve import pyplot, save

MAXWELL_MEDIAN = 1.5382
NUM_BINS = 10


def network_rows(predictions_path):
    with open(predictions_path, newline="") as f:
        rows = [r for r in csv.DictReader(f)
                if r["method"].startswith("network ") and not r["method"].endswith(" + Manhattan snap")
                and r["has_estimate"] == "1"]
    if not rows:
        sys.exit(f"{predictions_path}: no network rows with an estimate")
    return [(float(r["sigma_deg"]), float(r["error_deg"])) for r in rows]


def bins(pairs):
    pairs = sorted(pairs)
    points = []
    for b in range(NUM_BINS):
        chunk = pairs[len(pairs) * b // NUM_BINS:len(pairs) * (b + 1) // NUM_BINS]
        if chunk:
            points.append((MAXWELL_MEDIAN * statistics.fmean(s for s, _ in chunk),
                           statistics.median(e for _, e in chunk)))
    return points


def main(argv):
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        sys.exit(__doc__)
    plt = pyplot()
    figure, axes = plt.subplots(figsize=(5.5, 5))
    lowest, highest = 0.5, 180.0
    for argument in argv[1:]:
        label, path = argument.split("=", 1)
        points = bins(network_rows(path))
        axes.plot([p for p, _ in points], [o for _, o in points], "o-", label=label)
        lowest = min(lowest, *(min(p, o) for p, o in points))
    axes.plot([lowest, highest], [lowest, highest], "k--", linewidth=1, label="sigma right")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("predicted median error (1.5382 sigma), degrees")
    axes.set_ylabel("observed median error, degrees")
    axes.set_title(f"Reliability of sigma ({NUM_BINS} equal-count bins a split)")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    save(figure, argv[0])
    print(f"[reliability_plot] {argv[0]}")


if __name__ == "__main__":
    main(sys.argv[1:])
