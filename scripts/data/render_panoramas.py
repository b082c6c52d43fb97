#!/usr/bin/env python3
"""Renders equirectangular panoramas of procedural scenes with POV-Ray's spherical camera.

Every scene (room, corridor, hall, courtyard, street) is generated from its seed: photo-textured walls made
of panels, posters, doors and windows, furniture, shelves, lamps, varied lighting. Each scene is rendered
from VIEWS viewpoints (view 0, then nearby viewpoints at most MAX_OFFSET metres from it, for the -T
variant). Deterministic from --seed, resumable (finished panoramas are kept), parallel (--jobs), and cached:
a panorama is re-rendered only when this script, the textures or its scene changes.

    render_panoramas.py OUTPUT --scenes N [--first K] [--views 2] [--width 512] [--jobs J] [--seed S]

Writes OUTPUT/panoramas/<scene>_<view>.png and OUTPUT/panoramas.csv (panorama id, scene id, kind, view,
camera position in metres, file). Sources and licences: scripts/data/README.md.
"""

import argparse
import csv
import hashlib
import math
import os
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "scenes"))
from render_scene import strip_png_metadata  # noqa: E402

CUBE2 = "usr/share/games/cube2/packages"
SURFACE_DIRS = [f"{CUBE2}/gk", f"{CUBE2}/gor", f"{CUBE2}/yo_frankie"]
SKIMAGE = "usr/lib/python3/dist-packages/skimage/data"
# Colour photographs only (skimage's data folder also holds test files such as a truncated JPEG).
SKIMAGE_PHOTOS = ["astronaut.png", "chelsea.png", "coffee.png", "rocket.jpg", "motorcycle_left.png",
                  "hubble_deep_field.jpg", "color.png"]
WALLPAPERS = "usr/share/wallpapers/*/contents/images/800x600.jpg"
KINDS = ["room", "room", "corridor", "hall", "courtyard", "street"]
MAX_OFFSET = 3.0  # metres between view 0 and any other view of a scene
RENDER_FLAGS = ["+A0.3", "+AM1", "+R2", "-J", "-D", "+FN8", "-V", "+WT1"]
# Textures are decoded by POV-Ray for every panorama: at their sizes (up to 2048 x 2048) decoding takes 90 % of
# a render. A 512-pixel panorama shows a wall over at most ~200 pixels, so a copy at most this wide loses
# nothing the crops can see (and aliases less).
TEXTURE_MAX_SIDE = 256


def texture_pool(root):
    surfaces = sorted(str(p.relative_to(root)) for d in SURFACE_DIRS for p in (root / d).rglob("*.jpg")
                      if p.name.endswith(("_cc.jpg", "_col.jpg")))
    posters = sorted(str(p.relative_to(root)) for p in root.glob(WALLPAPERS))
    posters += [f"{SKIMAGE}/{name}" for name in SKIMAGE_PHOTOS if (root / SKIMAGE / name).is_file()]
    if len(surfaces) < 20 or len(posters) < 10:
        raise FileNotFoundError(f"too few texture files under {root} (run scripts/install_deps.sh)")
    return surfaces, posters


def downscaled_texture_root(root, cache, max_side):
    """A mirror of the texture pool's files under `cache`, each at most max_side pixels wide (same format)."""
    try:
        from PIL import Image
    except ImportError as error:
        raise FileNotFoundError("downscaling textures needs Debian's python3-pil: run this script with "
                                "/usr/bin/python3 (scripts/install_deps.sh installs it)") from error

    surfaces, posters = texture_pool(root)
    for path in surfaces + posters:
        target = cache / path
        if target.exists():
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        with Image.open(root / path) as image:
            image = image.convert("RGB")
            image.thumbnail((max_side, max_side), Image.LANCZOS)
            partial = target.with_name(target.name + ".partial")
            image.save(partial, format="PNG" if path.endswith(".png") else "JPEG", quality=92)
            os.replace(partial, target)
    return cache


def vec(v):
    return "<%.4f, %.4f, %.4f>" % tuple(v)


class SceneWriter:
    """Builds the POV-Ray text of one scene from a seeded random generator."""

    def __init__(self, rng, root, surfaces, posters):
        self.rng, self.root, self.surfaces, self.posters = rng, root, surfaces, posters
        self.declared = {}
        self.text = []

    def pigment(self, path):
        if path not in self.declared:
            name = f"P{len(self.declared)}"
            kind = "png" if path.endswith(".png") else "jpeg"
            self.declared[path] = name
            self.text.insert(0, f'#declare {name} = pigment {{ image_map {{ {kind} "{self.root / path}" '
                                f'interpolate 2 }} }}\n')
        return self.declared[path]

    def finish(self):
        return "finish { ambient %.2f diffuse %.2f }" % (self.rng.uniform(0.15, 0.35), self.rng.uniform(0.6, 0.85))

    def quad(self, path, origin, u, v, depth, tiles=(1, 1)):
        """A thin box showing the image over the parallelogram origin + [0,1]u + [0,1]v, `tiles` times."""
        pigment = f"pigment {{ {self.pigment(path)} scale <{1.0 / tiles[0]:.5f}, {1.0 / tiles[1]:.5f}, 1> }}"
        matrix = ",".join("%.5f" % x for x in (*u, *v, *depth, *origin))
        self.text.append(f"box {{ <0,0,0>, <1,1,1> texture {{ {pigment} {self.finish()} }} matrix <{matrix}> }}\n")

    def box(self, path, lo, hi):
        size = [hi[i] - lo[i] for i in range(3)]
        pigment = f"pigment {{ {self.pigment(path)} scale <{size[0]:.4f}, {size[1]:.4f}, 1> translate {vec(lo)} }}"
        self.text.append(f"box {{ {vec(lo)}, {vec(hi)} texture {{ {pigment} {self.finish()} }} }}\n")

    def surface(self):
        return self.rng.choice(self.surfaces)

    def wall(self, start, end, height, inward):
        """A wall from `start` to `end` (x, z on the floor), panels, posters, doors and windows, seen from inside."""
        rng = self.rng
        dx, dz = end[0] - start[0], end[1] - start[1]
        length = math.hypot(dx, dz)
        right = (dx / length, 0.0, dz / length)
        depth = (-inward[0] * 0.02, 0.0, -inward[1] * 0.02)
        panels = rng.randint(1, max(1, min(4, int(length / 2.5))))
        for k in range(panels):
            w = length / panels
            origin = (start[0] + right[0] * k * w, 0.0, start[1] + right[2] * k * w)
            tiles = (max(1, round(w / rng.uniform(2.0, 4.0))), max(1, round(height / rng.uniform(2.0, 3.5))))
            self.quad(self.surface(), origin, tuple(r * w for r in right), (0, height, 0), depth, tiles)
        offset = rng.uniform(0.2, 1.0)
        while offset < length - 1.0:
            kind = rng.random()
            if kind < 0.55:  # poster
                w = rng.uniform(0.5, 1.4)
                h, bottom, path = w * rng.uniform(0.6, 1.2), rng.uniform(0.8, 1.6), rng.choice(self.posters)
            elif kind < 0.75:  # door
                w, h, bottom, path = rng.uniform(0.8, 1.2), rng.uniform(1.9, 2.3), 0.0, self.surface()
            else:  # window: a bright panel
                w, h, bottom, path = rng.uniform(0.8, 2.0), rng.uniform(0.8, 1.4), rng.uniform(0.8, 1.2), None
            if offset + w > length or bottom + h > height - 0.1:
                break
            origin = (start[0] + right[0] * offset + inward[0] * 0.03, bottom, start[1] + right[2] * offset + inward[1] * 0.03)
            u = tuple(r * w for r in right)
            if path is None:
                colour = vec([rng.uniform(0.7, 1.0)] * 2 + [rng.uniform(0.8, 1.0)])
                matrix = ",".join("%.5f" % x for x in (*u, 0, h, 0, *depth, *origin))
                self.text.append(f"box {{ <0,0,0>, <1,1,1> pigment {{ color rgb {colour} }} "
                                 f"finish {{ ambient 0.9 diffuse 0.1 }} matrix <{matrix}> }}\n")
            else:
                self.quad(path, origin, u, (0, h, 0), depth)
            offset += w + rng.uniform(0.3, 2.0)

    def furniture(self, extent, count, keep_clear):
        rng = self.rng
        for _ in range(count):
            w, d, h = rng.uniform(0.4, 2.0), rng.uniform(0.3, 1.2), rng.uniform(0.3, 2.2)
            x, z = rng.uniform(0.3, extent[0] - w - 0.3), rng.uniform(0.3, extent[1] - d - 0.3)
            if any(x - 0.6 < cx < x + w + 0.6 and z - 0.6 < cz < z + d + 0.6 for cx, cz in keep_clear):
                continue
            if rng.random() < 0.3:  # shelf: boards with boxes
                for level in range(rng.randint(2, 5)):
                    y = level * 0.45
                    self.box(self.surface(), (x, y, z), (x + w, y + 0.04, z + d))
                    if rng.random() < 0.7:
                        bw = rng.uniform(0.15, w * 0.6)
                        self.box(self.surface(), (x + 0.05, y + 0.04, z + 0.05), (x + 0.05 + bw, y + 0.35, z + d - 0.05))
            else:
                self.box(self.surface(), (x, 0, z), (x + w, h, z + d))
            if rng.random() < 0.2:  # lamp
                self.text.append(f"cylinder {{ {vec((x + w / 2, 0, z + d / 2))}, {vec((x + w / 2, 1.6, z + d / 2))}, 0.03 "
                                 f"pigment {{ color rgb 0.2 }} }}\n")
                self.text.append(f"sphere {{ {vec((x + w / 2, 1.7, z + d / 2))}, 0.15 pigment {{ color rgb 1 }} "
                                 f"finish {{ ambient 1 diffuse 0 }} }}\n")

    def lights(self, extent, height, count):
        for _ in range(count):
            warm = self.rng.uniform(0.0, 0.25)
            colour = vec((0.5 + warm, 0.5 + warm * 0.6, 0.5 - warm * 0.2))
            position = (self.rng.uniform(0.5, extent[0] - 0.5), height - 0.2, self.rng.uniform(0.5, extent[1] - 0.5))
            self.text.append(f"light_source {{ {vec(position)} color rgb {colour} fade_distance 6 fade_power 1 }}\n")

    def sky(self):
        top = vec((self.rng.uniform(0.2, 0.5), self.rng.uniform(0.4, 0.7), self.rng.uniform(0.8, 1.0)))
        self.text.append("sky_sphere { pigment { bozo turbulence 0.6 octaves 6 scale <0.4, 0.1, 0.4> color_map { "
                         f"[0.0 color rgb {top}] [0.55 color rgb {top}] [0.8 color rgb 0.95] [1.0 color rgb 1] }} }} }}\n")
        self.text.append(f"light_source {{ <300, 500, -200> color rgb {self.rng.uniform(0.8, 1.2):.2f} }}\n")


def generate_scene(scene_id, kind, seed, root, surfaces, posters, views):
    """(POV-Ray text without camera, camera positions) of one scene."""
    rng = random.Random(f"{seed}-{scene_id}")
    dims = {"room": ((4, 10), (2.5, 3.5), (3, 8)), "corridor": ((12, 24), (2.4, 3.2), (2, 3.2)),
            "hall": ((12, 22), (5, 9), (10, 18)), "courtyard": ((10, 20), (6, 12), (10, 20)),
            "street": ((30, 50), (8, 16), (8, 14))}[kind]
    sx, height, sz = (rng.uniform(*d) for d in dims)
    writer = SceneWriter(rng, root, surfaces, posters)
    open_top = kind in ("courtyard", "street")
    corners = [(0, 0), (sx, 0), (sx, sz), (0, sz)]
    for k in range(4):
        if kind == "street" and k % 2 == 1:  # a street is open at both ends
            continue
        start, end = corners[k], corners[(k + 1) % 4]
        inward = [(0, 1), (-1, 0), (0, -1), (1, 0)][k]
        writer.wall(start, end, height, inward)
    floor = writer.surface()
    writer.quad(floor, (0, 0, 0), (sx, 0, 0), (0, 0, sz), (0, -0.02, 0),
                (max(1, round(sx / rng.uniform(2, 4))), max(1, round(sz / rng.uniform(2, 4)))))
    if open_top:
        writer.sky()
    else:
        writer.quad(writer.surface(), (0, height, 0), (sx, 0, 0), (0, 0, sz), (0, 0.02, 0),
                    (max(1, round(sx / 3)), max(1, round(sz / 3))))
        writer.lights((sx, sz), height, rng.randint(1, 3))
    margin = min(0.8, sx / 4, sz / 4)
    first = (rng.uniform(margin, sx - margin), rng.uniform(1.2, 1.8), rng.uniform(margin, sz - margin))
    cameras = [first]
    while len(cameras) < views:
        angle, distance = rng.uniform(0, 2 * math.pi), rng.uniform(0.5, MAX_OFFSET)
        x, z = first[0] + distance * math.cos(angle), first[2] + distance * math.sin(angle)
        if margin <= x <= sx - margin and margin <= z <= sz - margin:
            cameras.append((x, rng.uniform(1.2, 1.8), z))
    writer.furniture((sx, sz), rng.randint(2, 8) if kind != "corridor" else rng.randint(0, 3),
                     [(c[0], c[2]) for c in cameras])
    header = "#version 3.7;\nglobal_settings { assumed_gamma 1.0 max_trace_level 5 }\nbackground { color rgb 0 }\n"
    return header + "".join(writer.text), cameras


def write_panorama_list(manifest, rows):
    """The panorama list (model/panorama_list.h's columns) through a temporary file and a rename."""
    partial = manifest.with_suffix(".csv.tmp")
    with open(partial, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    os.replace(partial, manifest)


def render(scene_text, camera, output, width):
    look_at = (camera[0], camera[1], camera[2] + 1.0)
    text = scene_text + f"camera {{ spherical angle 360, 180 location {vec(camera)} look_at {vec(look_at)} }}\n"
    with tempfile.TemporaryDirectory() as tmp:
        pov = Path(tmp) / "panorama.pov"
        pov.write_text(text)
        partial = output.with_suffix(".partial.png")
        command = ["povray", f"+I{pov}", f"+O{partial}", f"+W{width}", f"+H{width // 2}", *RENDER_FLAGS]
        result = subprocess.run(command, cwd=tmp, capture_output=True, text=True)
        if result.returncode != 0 or not partial.exists():
            raise RuntimeError(f"povray failed for {output}:\n{result.stderr[-2000:]}")
        strip_png_metadata(partial)
        os.replace(partial, output)
    return output


def main():
    cache_default = Path(os.environ.get("COLMAP_EXTENDED_CACHE", "/var/cache/colmap-extended"))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=Path)
    parser.add_argument("--scenes", type=int, required=True)
    parser.add_argument("--first", type=int, default=0, help="id of the first scene")
    parser.add_argument("--views", type=int, default=2)
    parser.add_argument("--width", type=int, default=512)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--texture-root", type=Path, default=cache_default / "texture-packages")
    parser.add_argument("--texture-max-side", type=int, default=TEXTURE_MAX_SIDE,
                        help="textures are rendered from copies at most this wide; 0: the originals")
    args = parser.parse_args()
    try:
        if args.texture_max_side > 0:
            args.texture_root = downscaled_texture_root(
                args.texture_root, args.output / f"textures_{args.texture_max_side}", args.texture_max_side)
        surfaces, posters = texture_pool(args.texture_root)
    except FileNotFoundError as error:
        print(f"render_panoramas.py: {error}", file=sys.stderr)
        return 1
    (args.output / "panoramas").mkdir(parents=True, exist_ok=True)
    script_hash = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:12]
    rows, tasks = [], []
    for scene_id in range(args.first, args.first + args.scenes):
        kind = KINDS[random.Random(f"{args.seed}-kind-{scene_id}").randrange(len(KINDS))]
        text, cameras = generate_scene(scene_id, kind, args.seed, args.texture_root, surfaces, posters, args.views)
        key = hashlib.sha256(f"{script_hash}{args.width}{text}".encode()).hexdigest()[:10]
        for view, camera in enumerate(cameras):
            name = f"s{scene_id:05d}_v{view}_{key}.png"
            rows.append({"panorama_id": f"s{scene_id:05d}_v{view}", "scene_id": f"s{scene_id:05d}", "kind": kind,
                         "view": view, "x_m": "%.4f" % camera[0], "y_m": "%.4f" % camera[1], "z_m": "%.4f" % camera[2],
                         "file": f"panoramas/{name}"})
            if not (args.output / "panoramas" / name).exists():
                tasks.append((text, camera, args.output / "panoramas" / name, args.width))
    print(f"[render_panoramas] {len(rows)} panoramas, {len(rows) - len(tasks)} already rendered", flush=True)
    done = 0
    try:
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            for path in pool.map(lambda task: render(*task), tasks):
                done += 1
                print(f"[render_panoramas] {done}/{len(tasks)} {path.name}", flush=True)
    except RuntimeError as error:
        print(f"render_panoramas.py: {error}", file=sys.stderr)
        return 1
    manifest = args.output / "panoramas.csv"
    write_panorama_list(manifest, rows)
    print(f"[render_panoramas] wrote {manifest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
