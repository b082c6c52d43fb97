#!/usr/bin/env python3
"""Panoramas of random coloured blobs on dark noise: a correspondence-only probe for the rotation networks.

They have no horizon, no floor and no ceiling, so a single crop says nothing about its pitch or yaw: a
network can lower its loss on their pairs only by matching the two crops (docs/training.md, "A probe
without a horizon"). Writes OUTPUT/panoramas/blob_<k>.png and OUTPUT/panoramas.csv (the columns of
render_panoramas.py, with an explicit split: the first TRAIN panoramas train, the rest validate).

  make_blob_panoramas.py OUTPUT [--count 200] [--train 180] [--width 512] [--seed 1]
"""
import argparse
import os
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from render_panoramas import write_panorama_list


def blob_panorama(rng: np.random.Generator, width: int) -> Image.Image:
    height = width // 2
    background = rng.integers(0, 60, size=(height, width, 3), dtype=np.uint8)
    image = Image.fromarray(background, "RGB")
    draw = ImageDraw.Draw(image)
    for _ in range(400 * width // 512):
        x, y = rng.uniform(0, width), rng.uniform(0, height)
        r = rng.uniform(2, 14) * width / 512
        colour = tuple(int(c) for c in rng.integers(0, 256, size=3))
        for shift in (-width, 0, width):  # drawn across the seam so that the panorama wraps around
            draw.ellipse([x + shift - r, y - r, x + shift + r, y + r], fill=colour)
    return image


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", type=Path)
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--train", type=int, default=180, help="panoramas of the train split; the rest: val")
    parser.add_argument("--width", type=int, default=512)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.count < 2 or not 0 < args.train < args.count or args.width < 64 or args.width % 2:
        parser.error("need 0 < --train < --count and an even --width >= 64")

    folder = args.output / "panoramas"
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    rows = []
    for k in range(args.count):
        name = f"blob_{k:04d}"
        path = folder / f"{name}.png"
        image = blob_panorama(rng, args.width)  # drawn even when the file exists: the sequence stays the same
        if not path.exists():
            image.save(path.with_suffix(".tmp.png"))
            os.replace(path.with_suffix(".tmp.png"), path)
        rows.append({"panorama_id": name, "scene_id": name, "kind": "indoor", "view": 0,
                     "file": f"panoramas/{name}.png", "split": "train" if k < args.train else "val"})
    write_panorama_list(args.output / "panoramas.csv", rows)
    print(f"[make_blob_panoramas] {args.count} panoramas ({args.train} train) in {folder}")


if __name__ == "__main__":
    main()
