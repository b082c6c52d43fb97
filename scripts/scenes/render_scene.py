#!/usr/bin/env python3
"""Renders a ground-truth test scene with POV-Ray as a COLMAP-style workspace.

    render_scene.py {room_turn,room_turn_90,room_uturn,room_turn_with_frames,tripod} OUTPUT_DIR [--texture-root DIR] [--cache DIR] [--jobs N]

OUTPUT_DIR receives
    images/NNN_G.png        the frames (G = group letter), PNG metadata stripped so renders are byte-identical
    ground_truth/           cameras.txt, images.txt, points3D.txt (COLMAP text model, world->camera poses)
    markers/NNN_G.png       for a few frames: only emissive spheres at known scene points, linear intensity
    markers/points.txt      the spheres' world coordinates: X Y Z RADIUS, one per line
    scene.json              parameters, the cache key and the texture sources

Rendering is deterministic (no jittered area lights, no radiosity) and cached by a content hash of this
script, its parameters and the texture files, so a second call copies the cached result.

Frames: POV-Ray is left-handed (x east, y up, z north here). The right-handed ground-truth world is
W = (x_pov, z_pov, y_pov): X east, Y north, Z up. COLMAP camera axes: x right, y down, z forward.
"""

import argparse
import hashlib
import json
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import room  # noqa: E402  (the room's geometry and textures)

WIDTH, HEIGHT, HFOV_DEG = 640, 480, 65.0
CAMERA_HEIGHT = 1.5
RENDER_FLAGS = ["+A0.3", "+AM1", "+R3", "-J", "-D", "+FN8", "-V", "+WT1"]


# ----------------------------------------------------------------------------------------------------
# Camera paths
# ----------------------------------------------------------------------------------------------------
def heading_direction(heading_deg, pitch_deg):
    """Unit view direction in POV coordinates; heading clockwise from north seen from above."""
    h, p = math.radians(heading_deg), math.radians(pitch_deg)
    return (math.sin(h) * math.cos(p), math.sin(p), math.cos(h) * math.cos(p))


def room_turn_frames(seed, turn_deg=120.0, frames_per_group=13, headings_in_turn=()):
    """Group A walks east facing north; a sharp turn (with frames T at `headings_in_turn` taken on the spot
    during it); group B steps along its right vector."""
    rng = random.Random(seed)
    jitter = lambda: rng.uniform(-1.0, 1.0)  # noqa: E731
    frames = []
    for k in range(frames_per_group):
        centre = (1.2 + 0.35 * k, CAMERA_HEIGHT, 3.2)
        frames.append(("A", centre, heading_direction(0.0 + jitter(), jitter())))
    turn_point = frames[-1][1]
    for heading in headings_in_turn:
        frames.append(("T", turn_point, heading_direction(heading, 0.0)))
    h = math.radians(turn_deg)
    right = (math.cos(h), 0.0, -math.sin(h))
    for k in range(frames_per_group):
        centre = tuple(turn_point[i] + 0.2 * k * right[i] for i in range(3))
        frames.append(("B", centre, heading_direction(turn_deg + jitter(), jitter())))
    return frames


def tripod_frames(groups=(0.0, 120.0, 240.0), frames_per_group=12, step_deg=4.5):
    """Pure rotation about the room centre; 65 deg FoV groups 4.5 deg apart never overlap."""
    centre = (4.0, CAMERA_HEIGHT, 3.0)
    frames = []
    for g, heading in enumerate(groups):
        for k in range(frames_per_group):
            offset = (k - (frames_per_group - 1) / 2.0) * step_deg
            frames.append(("ABC"[g], centre, heading_direction(heading + offset, 0.0)))
    return frames


SCENES = {
    "room_turn": dict(frames=lambda: room_turn_frames(seed=1), marker_frames=(0, 6, 12, 13, 19, 25)),
    # No-overlap turns of other angles: facing the east wall after the turn, and facing back (south).
    "room_turn_90": dict(frames=lambda: room_turn_frames(seed=2, turn_deg=90.0), marker_frames=(0, 13, 25)),
    "room_uturn": dict(frames=lambda: room_turn_frames(seed=3, turn_deg=180.0), marker_frames=(0, 13, 25)),
    # The 120 deg turn with two frames inside it: stock mapping still keeps two models (a pure rotation
    # cannot be triangulated), but verified two-view geometries link them.
    "room_turn_with_frames": dict(frames=lambda: room_turn_frames(seed=1, headings_in_turn=(40.0, 80.0)),
                                  marker_frames=(0, 13, 27)),
    "tripod": dict(frames=tripod_frames, marker_frames=(0, 17, 30)),
}


# ----------------------------------------------------------------------------------------------------
# Ground truth
# ----------------------------------------------------------------------------------------------------
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(v):
    n = math.sqrt(sum(x * x for x in v))
    return tuple(x / n for x in v)


def pov_to_world(v):
    return (v[0], v[2], v[1])


def world_from_camera_pose(centre, direction):
    """COLMAP world->camera (R, t) of a POV-Ray camera with sky +y (POV builds r = sky x d, u = d x r)."""
    d = normalize(direction)
    r = normalize(cross((0.0, 1.0, 0.0), d))
    u = cross(d, r)
    rows = [pov_to_world(r), tuple(-x for x in pov_to_world(u)), pov_to_world(d)]
    c = pov_to_world(centre)
    t = tuple(-sum(rows[i][j] * c[j] for j in range(3)) for i in range(3))
    return rows, t


def quaternion_wxyz(R):
    """Hamilton quaternion (w, x, y, z) of a rotation matrix, w >= 0."""
    tr = R[0][0] + R[1][1] + R[2][2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = (0.25 * s, (R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s)
    elif R[0][0] > R[1][1] and R[0][0] > R[2][2]:
        s = 2.0 * math.sqrt(1.0 + R[0][0] - R[1][1] - R[2][2])
        q = ((R[2][1] - R[1][2]) / s, 0.25 * s, (R[0][1] + R[1][0]) / s, (R[0][2] + R[2][0]) / s)
    elif R[1][1] > R[2][2]:
        s = 2.0 * math.sqrt(1.0 + R[1][1] - R[0][0] - R[2][2])
        q = ((R[0][2] - R[2][0]) / s, (R[0][1] + R[1][0]) / s, 0.25 * s, (R[1][2] + R[2][1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + R[2][2] - R[0][0] - R[1][1])
        q = ((R[1][0] - R[0][1]) / s, (R[0][2] + R[2][0]) / s, (R[1][2] + R[2][1]) / s, 0.25 * s)
    return tuple(-x for x in q) if q[0] < 0 else q


def focal_length_px():
    return (WIDTH / 2.0) / math.tan(math.radians(HFOV_DEG) / 2.0)


def write_ground_truth(directory, names, frames):
    directory.mkdir(parents=True, exist_ok=True)
    f = focal_length_px()
    # POV-Ray traces pixel centres at (i + 0.5) / W, which is COLMAP's convention: principal point W/2, H/2.
    (directory / "cameras.txt").write_text(
        "# Camera list with one line of data per camera:\n"
        "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
        f"1 PINHOLE {WIDTH} {HEIGHT} {f:.10f} {f:.10f} {WIDTH / 2.0} {HEIGHT / 2.0}\n")
    lines = ["# Image list with two lines of data per image:",
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
             "#   POINTS2D[] as (X, Y, POINT3D_ID)"]
    for image_id, (name, (_, centre, direction)) in enumerate(zip(names, frames), start=1):
        R, t = world_from_camera_pose(centre, direction)
        q = quaternion_wxyz(R)
        values = " ".join(f"{x:.12f}" for x in (*q, *t))
        lines += [f"{image_id} {values} 1 {name}", ""]
    (directory / "images.txt").write_text("\n".join(lines) + "\n")
    (directory / "points3D.txt").write_text(
        "# 3D point list with one line of data per point:\n"
        "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n")


# ----------------------------------------------------------------------------------------------------
# Rendering
# ----------------------------------------------------------------------------------------------------
def camera_block(centre, direction):
    look_at = tuple(centre[i] + direction[i] for i in range(3))
    fmt = lambda v: "<%.9f, %.9f, %.9f>" % v  # noqa: E731
    return (f"camera {{ perspective location {fmt(centre)} right x*{WIDTH}/{HEIGHT} up y "
            f"angle {HFOV_DEG} look_at {fmt(look_at)} }}\n")


def strip_png_metadata(path):
    """Drops tIME/tEXt/zTXt/iTXt chunks: POV-Ray stamps the render date, which breaks byte-identity."""
    data = path.read_bytes()
    out, pos = [data[:8]], 8
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        end = pos + 12 + length
        if kind not in (b"tIME", b"tEXt", b"zTXt", b"iTXt"):
            out.append(data[pos:end])
        pos = end
    path.write_bytes(b"".join(out))


def render(scene_text, output_png, extra_flags=()):
    with tempfile.TemporaryDirectory() as tmp:
        pov = Path(tmp) / "frame.pov"
        pov.write_text(scene_text)
        command = ["povray", f"+I{pov}", f"+O{output_png}", f"+W{WIDTH}", f"+H{HEIGHT}",
                   *RENDER_FLAGS, *extra_flags]
        result = subprocess.run(command, cwd=tmp, capture_output=True, text=True)
        if result.returncode != 0 or not output_png.exists():
            raise RuntimeError(f"povray failed for {output_png}:\n{result.stderr[-2000:]}")
    strip_png_metadata(output_png)


def cache_key(scene_name, frames, textures):
    h = hashlib.sha256()
    for source in (Path(__file__), Path(room.__file__)):
        h.update(source.read_bytes())
    h.update(json.dumps([scene_name, frames, WIDTH, HEIGHT, HFOV_DEG, RENDER_FLAGS]).encode())
    for path in textures:
        h.update(str(path.name).encode())
        h.update(hashlib.sha256(path.read_bytes()).digest())
    return h.hexdigest()[:16]


def build(scene_name, output, texture_root, cache_root, jobs):
    spec = SCENES[scene_name]
    frames = spec["frames"]()
    textures = room.Textures(texture_root)
    key = cache_key(scene_name, frames, textures.files())
    cached = cache_root / f"{scene_name}-{key}"
    if not (cached / ".complete").exists():
        tmp = Path(tempfile.mkdtemp(prefix=f"{scene_name}-", dir=cache_root))
        names = [f"{i:03d}_{group}.png" for i, (group, _, _) in enumerate(frames)]
        (tmp / "images").mkdir()
        (tmp / "markers").mkdir()
        room_text = room.scene(textures)
        markers = room.marker_points()
        marker_text = room.marker_scene(markers)
        tasks = [(room_text + camera_block(c, d), tmp / "images" / n, ())
                 for n, (_, c, d) in zip(names, frames)]
        tasks += [(marker_text + camera_block(frames[i][1], frames[i][2]), tmp / "markers" / names[i],
                   ("+A0.0", "File_Gamma=1.0")) for i in spec["marker_frames"]]
        done = 0
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            for _ in pool.map(lambda task: render(*task), tasks):
                done += 1
                print(f"[render_scene] {scene_name}: {done}/{len(tasks)} frames", flush=True)
        write_ground_truth(tmp / "ground_truth", names, frames)
        (tmp / "markers" / "points.txt").write_text(
            "# X Y Z RADIUS (ground-truth world frame, metres)\n" +
            "".join("%.9f %.9f %.9f %.6f\n" % (*pov_to_world(p), r) for p, r in markers))
        (tmp / "scene.json").write_text(json.dumps({
            "scene": scene_name, "cache_key": key, "width": WIDTH, "height": HEIGHT,
            "horizontal_fov_deg": HFOV_DEG, "focal_length_px": focal_length_px(),
            "camera_params": f"{focal_length_px():.4f},{focal_length_px():.4f},{WIDTH / 2.0},{HEIGHT / 2.0}",
            "num_images": len(frames), "groups": sorted({g for g, _, _ in frames}),
            "textures": textures.sources(),
        }, indent=2) + "\n")
        (tmp / ".complete").touch()
        if cached.exists():
            shutil.rmtree(cached)
        tmp.rename(cached)
    else:
        print(f"[render_scene] {scene_name}: cached {cached}", flush=True)
    if output.exists():
        shutil.rmtree(output)
    shutil.copytree(cached, output, ignore=shutil.ignore_patterns(".complete"))
    return output


def main():
    cache_default = Path(os.environ.get("COLMAP_EXTENDED_CACHE", "/var/cache/colmap-extended"))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", choices=sorted(SCENES))
    parser.add_argument("output", type=Path)
    parser.add_argument("--texture-root", type=Path, default=cache_default / "texture-packages")
    parser.add_argument("--cache", type=Path, default=cache_default / "scenes")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    args.cache.mkdir(parents=True, exist_ok=True)
    try:
        build(args.scene, args.output, args.texture_root, args.cache, args.jobs)
    except (RuntimeError, FileNotFoundError) as error:
        print(f"render_scene.py: {error}", file=sys.stderr)
        return 1
    print(f"[render_scene] {args.scene} written to {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
