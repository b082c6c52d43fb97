#!/usr/bin/env python3
"""Classifiers of a no-overlap pair's relative yaw (yaw2 - yaw1 of the crops' views, 72 bins of 5 degrees)
trained on what pair_feature_dump wrote for the training pairs, measured on the validation pairs: from the
network's output quaternions alone, from the refined query its head reads, and from both with the head's
hidden layer. If the richer inputs do no better than the output, the network's weights hold no more about
the yaw than it says, and a new head on them cannot help; the class prior (the most frequent bin) is the floor.
  none_yaw_probe.py TRAIN_MANIFEST TRAIN.npy VAL_MANIFEST VAL.npy   (prints a Markdown table)"""
import csv
import sys

import numpy as np
import torch

BINS = 72
WIDTH = 360.0 / BINS
PER_ORDER = {"features": 96, "hidden": 96, "output": 4}  # pair_feature_dump's row, per pair order
EPOCHS = 60


def read(manifest, matrix_path):
    rows = {r["pair_id"]: r for r in csv.DictReader(l for l in open(manifest) if not l.startswith("#"))}
    ids = open(matrix_path + ".ids").read().split()
    matrix = np.load(matrix_path)
    if matrix.shape[0] != len(ids):
        sys.exit(f"{matrix_path}: {matrix.shape[0]} rows for {len(ids)} ids")
    missing = [i for i in ids if i not in rows]
    if missing:
        sys.exit(f"{manifest}: no pair {missing[0]} of {matrix_path}.ids")
    yaw = np.array([(float(rows[i]["yaw2_deg"]) - float(rows[i]["yaw1_deg"]) + 180) % 360 - 180 for i in ids])
    scenes = np.array([rows[i]["panorama_id"].rsplit("_v", 1)[0] for i in ids])
    return matrix, yaw, scenes


def label(yaw):
    return np.floor((yaw + 180) / WIDTH).astype(int) % BINS


def centre(bins):
    return -180 + (bins + 0.5) * WIDTH


def scores(predicted, truth):
    error = np.abs((predicted - truth + 180) % 360 - 180)
    return 100 * np.mean(error <= 45), np.median(error), 100 * np.mean(error <= 10)


def columns(groups):
    width = sum(PER_ORDER.values())
    offsets, start = {}, 0
    for name, size in PER_ORDER.items():
        offsets[name] = range(start, start + size)
        start += size
    return [order * width + c for order in (0, 1) for g in groups for c in offsets[g]]


def probe(train, train_yaw, holdout, val, cols):
    mean, std = train[:, cols].mean(0), train[:, cols].std(0) + 1e-6
    tensor = lambda x: torch.tensor((x[:, cols] - mean) / std, dtype=torch.float32)
    fit = ~holdout
    x, y = tensor(train[fit]), torch.tensor(label(train_yaw[fit]))
    x_hold, x_val = tensor(train[holdout]), tensor(val)
    model = torch.nn.Sequential(torch.nn.Linear(len(cols), 256), torch.nn.ReLU(), torch.nn.Dropout(0.2),
                                torch.nn.Linear(256, BINS))
    optimizer = torch.optim.AdamW(model.parameters(), 1e-3, weight_decay=1e-2)
    best = (-1.0, None)
    for _ in range(EPOCHS):
        model.train()
        order = torch.randperm(len(x))
        for i in range(0, len(x), 128):
            batch = order[i:i + 128]
            loss = torch.nn.functional.cross_entropy(model(x[batch]), y[batch], label_smoothing=0.1)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        model.eval()
        with torch.no_grad():
            held = scores(centre(model(x_hold).argmax(1).numpy()), train_yaw[holdout])[0]
        if held > best[0]:
            best = (held, {k: v.clone() for k, v in model.state_dict().items()})
    model.load_state_dict(best[1])
    model.eval()
    with torch.no_grad():
        return best[0], centre(model(x_val).argmax(1).numpy())


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    torch.set_num_threads(1)
    torch.manual_seed(0)
    train, train_yaw, train_scenes = read(sys.argv[1], sys.argv[2])
    val, val_yaw, _ = read(sys.argv[3], sys.argv[4])
    rng = np.random.default_rng(0)
    scenes = np.unique(train_scenes)
    held_scenes = set(rng.choice(scenes, len(scenes) // 8, replace=False))  # epochs chosen on these
    holdout = np.array([s in held_scenes for s in train_scenes])
    print(f"Training pairs {len(train)} ({len(scenes)} scenes, {len(held_scenes)} held out to pick the epoch); "
          f"validation pairs {len(val)}. Yaw error of the classifier's bin centre (5° bins).\n")
    print("| classifier input | held-out train % ≤ 45° | val % ≤ 45° | val Med° | val % ≤ 10° |")
    print("|---|---:|---:|---:|---:|")
    prior = centre(np.bincount(label(train_yaw), minlength=BINS).argmax())
    held_prior = scores(np.full(holdout.sum(), prior), train_yaw[holdout])[0]
    print("| none: the most frequent bin (%.1f°) | %.1f | %.1f | %.1f | %.1f |"
          % (prior, held_prior, *scores(np.full(len(val), prior), val_yaw)))
    for name, groups in (("the network's output quaternions, both orders (8)", ["output"]),
                         ("the refined query the head reads, both orders (192)", ["features"]),
                         ("refined query + head hidden layer + output, both orders (392)", ["features", "hidden", "output"])):
        held, predicted = probe(train, train_yaw, holdout, val, columns(groups))
        print("| %s | %.1f | %.1f | %.1f | %.1f |" % (name, held, *scores(predicted, val_yaw)))


if __name__ == "__main__":
    main()
