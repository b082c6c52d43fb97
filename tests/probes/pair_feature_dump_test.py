#!/usr/bin/env python3
"""pair_feature_dump against the estimator: on the None pairs of a generated manifest, the mean of the
dumped outputs f(I1, I2) and f(I2, I1)^-1 is rotation_model_evaluator's estimate with the same weights (one
network, no mirror ensemble); a row per pair of the class and 392 columns; a bad class is refused with
nothing written.
  pair_feature_dump_test.py PAIR_FEATURE_DUMP COLMAP_EXTENDED WEIGHTS SCRATCH"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
from PIL import Image

dump, colmapx, shipped, scratch = sys.argv[1:5]
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(os.path.join(scratch, "panoramas"))
rng = np.random.default_rng(3)
Image.fromarray(rng.integers(0, 255, (256, 512, 3), dtype=np.uint8)).save(os.path.join(scratch, "panoramas/noise.png"))


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True)


generated = run(colmapx, "panorama_pair_generator", "--input_path", os.path.join(scratch, "panoramas"),
                "--output_path", os.path.join(scratch, "pairs"), "--num_large", "3", "--num_small", "3", "--num_none", "6")
assert generated.returncode == 0, generated.stderr
manifest = os.path.join(scratch, "pairs/pairs.csv")
weights = os.path.join(scratch, "weights.pt")  # one network, no mirror ensemble: a copy, never the shipped file
shutil.copyfile(shipped, weights)
sidecar = json.load(open(shipped + ".json"))
sidecar.pop("overlap_specialist", None)
sidecar["mirror_ensemble"] = False
json.dump(sidecar, open(weights + ".json", "w"))

output = os.path.join(scratch, "none.npy")
dumped = run(dump, weights, manifest, "None", output)
assert dumped.returncode == 0, dumped.stderr
matrix = np.load(output)
ids = open(output + ".ids").read().split()
none_ids = [r["pair_id"] for r in csv.DictReader(l for l in open(manifest) if not l.startswith("#")) if r["overlap"] == "None"]
assert ids == none_ids, (ids, none_ids)
assert matrix.shape == (6, 392), matrix.shape

evaluated = run(colmapx, "rotation_model_evaluator", "--manifest", manifest, "--weights", weights,
                "--num_threads", "1", "--output_path", os.path.join(scratch, "evaluation"))
assert evaluated.returncode == 0, evaluated.stderr
estimates = {r["pair_id"]: np.array([float(r[k]) for k in ("qw", "qx", "qy", "qz")])
             for r in csv.DictReader(open(os.path.join(scratch, "evaluation/predictions.csv")))
             if r["method"].startswith("network")}
for row, pair_id in zip(matrix, ids):
    forward, backward = row[192:196], row[196 + 192:392]
    assert abs(np.linalg.norm(forward) - 1) < 1e-4 and abs(np.linalg.norm(backward) - 1) < 1e-4
    inverse = backward * np.array([1, -1, -1, -1])
    mean = forward + (inverse if np.dot(inverse, forward) >= 0 else -inverse)
    mean /= np.linalg.norm(mean)
    angle = math.degrees(2 * math.acos(min(1.0, abs(float(np.dot(mean, estimates[pair_id]))))))
    assert angle < 0.05, f"{pair_id}: the dump's mean is {angle:.3f} deg from the estimator's"

refused = run(dump, weights, manifest, "Bogus", os.path.join(scratch, "bogus.npy"))
assert refused.returncode != 0 and "Bogus" in refused.stderr, refused.stderr
assert not os.path.exists(os.path.join(scratch, "bogus.npy")), "a refused run wrote its output"
print("pair_feature_dump agrees with rotation_model_evaluator on", len(ids), "pairs")
