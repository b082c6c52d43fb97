"""The photo-textured test room: an 8 m x 3 m x 6 m box in POV-Ray coordinates (x east 0-8, y up 0-3,
z north 0-6) with a distinct photo on every wall panel, 14 posters and some furniture.

Every photo is used once and stretched once over its surface (no tiling): repeated texture makes COLMAP
match views that do not overlap. The files come from Debian packages; SOURCES.md lists them with their
licences. The set avoids re-coloured copies of one photo inside cube2-data, which also make false pairs.
"""

from pathlib import Path

CUBE2 = "usr/share/games/cube2/packages"
SKIMAGE = "usr/lib/python3/dist-packages/skimage/data"
WALLPAPERS = "usr/share/wallpapers"

# name -> (path below the texture root, Debian package, licence)
TEXTURES = {
    "north_1": (f"{CUBE2}/gk/fantasy/castell_wall_gk_v02/castell_wall_gk_v02_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "north_2": (f"{CUBE2}/gk/fantasy/rock_formation_gk_v01/rock_formation_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "north_3": (f"{CUBE2}/gk/fantasy/castell_wall_gk_v01/castell_wall_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "east_1": (f"{CUBE2}/gk/fantasy/stone_ground_gk_v01/stone_ground_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "east_2": (f"{CUBE2}/gor/cr_env_tex_005_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "south_1": (f"{CUBE2}/gor/cr_env_tex_007_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "south_2": (f"{CUBE2}/gk/dds/gk_ground_m_03_cc_1024.jpg", "cube2-data", "CC-BY-3.0"),
    "south_3": (f"{CUBE2}/gor/cr_env_tex_006_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "west_1": (f"{CUBE2}/gor/cr_env_tex_003_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "west_2": (f"{CUBE2}/gk/fantasy/castell_plaster_gk_v01/castell_plaster_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "floor": (f"{CUBE2}/gk/fantasy/stone_ground_tiles_gk_v01/stone_ground_tiles_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "ceiling": (f"{CUBE2}/gor/cr_env_tex_002_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "wood_dark": (f"{CUBE2}/yo_frankie/trees_bark_002_col.jpg", "cube2-data", "CC-BY-3.0"),
    "wood_light": (f"{CUBE2}/yo_frankie/trees_bark_001_col.jpg", "cube2-data", "CC-BY-3.0"),
    "door": (f"{CUBE2}/gor/cr_env_tex_001_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "iron_plates": (f"{CUBE2}/gk/fantasy/iron_plates_gk_v01/iron_plates_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "ground_m02": (f"{CUBE2}/gk/dds/gk_ground_m_02_cc_1024.jpg", "cube2-data", "CC-BY-3.0"),
    "roof_tiles": (f"{CUBE2}/gk/fantasy/wooden_roof_tiles_gk_v01/wooden_roof_tiles_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "cliff": (f"{CUBE2}/yo_frankie/stone_cliff_tile_001_col.jpg", "cube2-data", "CC-BY-3.0"),
    "iron_cross": (f"{CUBE2}/gk/fantasy/iron_intersection_gk_v01/iron_intersection_gk_v01_cc.jpg", "cube2-data", "CC-BY-3.0"),
    "rock": (f"{CUBE2}/yo_frankie/prop_rocks_rock_002_col.jpg", "cube2-data", "CC-BY-3.0"),
    "poster_astronaut": (f"{SKIMAGE}/astronaut.png", "python3-skimage", "public domain / CC0 (docstring); BSD-3-Clause (Debian copyright)"),
    "poster_chelsea": (f"{SKIMAGE}/chelsea.png", "python3-skimage", "public domain / CC0 (docstring); BSD-3-Clause (Debian copyright)"),
    "poster_coffee": (f"{SKIMAGE}/coffee.png", "python3-skimage", "public domain / CC0 (docstring); BSD-3-Clause (Debian copyright)"),
    "poster_rocket": (f"{SKIMAGE}/rocket.jpg", "python3-skimage", "public domain / CC0 (docstring); BSD-3-Clause (Debian copyright)"),
    "poster_motorcycle": (f"{SKIMAGE}/motorcycle_left.png", "python3-skimage", "Middlebury 2014 stereo data; BSD-3-Clause (Debian copyright)"),
}
for _wallpaper, _size in (("EveningGlow", "800x600"), ("FallenLeaf", "800x600"), ("Path", "800x600"),
                          ("OneStandsOut", "800x600"), ("ColorfulCups", "2560x1600"), ("BytheWater", "800x600"),
                          ("Autumn", "800x600"), ("Kite", "800x600"), ("summer_1am", "800x600")):
    TEXTURES[f"poster_{_wallpaper}"] = (f"{WALLPAPERS}/{_wallpaper}/contents/images/{_size}.jpg",
                                        "plasma-workspace-wallpapers", "GPL-2+")

FINISH = "finish { ambient 0.28 diffuse 0.72 }"
THIN = 0.01  # thickness of wall panels and posters, metres


class Textures:
    def __init__(self, root):
        self.root = Path(root)
        missing = [str(self.root / p) for p, _, _ in TEXTURES.values() if not (self.root / p).is_file()]
        if missing:
            raise FileNotFoundError("texture files missing (run scripts/install_deps.sh): " + ", ".join(missing[:3]))

    def files(self):
        return [self.root / p for p, _, _ in TEXTURES.values()]

    def sources(self):
        return {name: {"file": p, "package": pkg, "licence": lic} for name, (p, pkg, lic) in TEXTURES.items()}

    def declarations(self):
        """Each image_map is declared once and reused: one image_map per object made parsing 4x slower."""
        kind = lambda p: "png" if p.endswith(".png") else "jpeg"  # noqa: E731
        return "".join(
            f'#declare T_{name} = pigment {{ image_map {{ {kind(p)} "{self.root / p}" once interpolate 2 }} }}\n'
            for name, (p, _, _) in TEXTURES.items())


def vec(v):
    return "<%.6f, %.6f, %.6f>" % tuple(v)


def quad(texture, origin, u, v, normal_depth):
    """A thin box whose visible face shows the whole image: image (0,0) at `origin`, its right edge along `u`,
    its top edge along `v`; `normal_depth` points away from the viewer (into the wall)."""
    return (f"box {{ <0,0,0>, <1,1,1> texture {{ pigment {{ T_{texture} }} {FINISH} }} "
            f"matrix <{','.join('%.6f' % x for x in (*u, *v, *normal_depth, *origin))}> }}\n")


def textured_box(texture, lo, hi, axis="z"):
    """A solid box with the image projected along `axis` over its extent (the side faces get streaks)."""
    size = [hi[i] - lo[i] for i in range(3)]
    if axis == "z":
        transform = f"scale <{size[0]:.6f},{size[1]:.6f},1> translate {vec(lo)}"
    else:  # project along x: image u runs along z
        transform = f"scale <{size[2]:.6f},{size[1]:.6f},1> rotate y*-90 translate {vec(lo)}"
    return (f"box {{ {vec(lo)}, {vec(hi)} texture {{ pigment {{ T_{texture} {transform} }} {FINISH} }} }}\n")


# Walls: (wall, origin of the leftmost panel as seen from inside, right vector, into-wall normal, width)
WALLS = {
    "north": ((0.0, 0.0, 6.0), (1, 0, 0), (0, 0, 1), 8.0),
    "east": ((8.0, 0.0, 6.0), (0, 0, -1), (1, 0, 0), 6.0),
    "south": ((8.0, 0.0, 0.0), (-1, 0, 0), (0, 0, -1), 8.0),
    "west": ((0.0, 0.0, 0.0), (0, 0, 1), (-1, 0, 0), 6.0),
}
PANELS = {"north": ["north_1", "north_2", "north_3"], "east": ["east_1", "east_2"],
          "south": ["south_1", "south_2", "south_3"], "west": ["west_1", "west_2"]}
# Posters: wall -> list of (texture, offset along the wall from its left end, bottom height, width, height)
POSTERS = {
    "north": [("poster_astronaut", 0.6, 1.1, 0.8, 0.8), ("poster_EveningGlow", 2.3, 1.3, 0.9, 0.675),
              ("poster_chelsea", 4.4, 1.0, 0.9, 0.6), ("poster_FallenLeaf", 6.2, 1.4, 0.9, 0.675)],
    "east": [("poster_Path", 0.3, 1.2, 0.9, 0.675), ("poster_coffee", 2.2, 1.0, 0.9, 0.6),
             ("poster_OneStandsOut", 4.3, 1.3, 0.9, 0.675)],
    "south": [("poster_ColorfulCups", 0.7, 1.2, 0.9, 0.5625), ("poster_rocket", 2.6, 0.9, 0.6, 0.9),
              ("poster_BytheWater", 4.4, 1.3, 0.9, 0.675), ("poster_motorcycle", 6.2, 1.1, 0.9, 0.6)],
    "west": [("poster_Autumn", 0.6, 1.2, 0.9, 0.675), ("poster_Kite", 2.6, 1.4, 0.9, 0.675),
             ("poster_summer_1am", 4.4, 1.0, 0.9, 0.675)],
}


def _along(wall, offset, height, depth=0.0):
    origin, right, normal, _ = WALLS[wall]
    return tuple(origin[i] + right[i] * offset + (0, height, 0)[i] - normal[i] * depth for i in range(3))


def poster_corners(wall, offset, bottom, width, height):
    """The visible face's corners, 1 cm in front of the wall."""
    return [_along(wall, offset + du, bottom + dv, THIN) for du in (0.0, width) for dv in (0.0, height)]


def walls():
    text = ""
    for wall, panels in PANELS.items():
        _, right, normal, length = WALLS[wall]
        width = length / len(panels)
        for k, texture in enumerate(panels):
            origin = _along(wall, k * width, 0.0)
            u = tuple(r * width for r in right)
            text += quad(texture, origin, u, (0, 3.0, 0), tuple(n * THIN for n in normal))
        for texture, offset, bottom, w, h in POSTERS[wall]:
            origin = _along(wall, offset, bottom, THIN)
            text += quad(texture, origin, tuple(r * w for r in right), (0, h, 0), tuple(n * THIN for n in normal))
    text += quad("floor", (0, 0, 0), (8, 0, 0), (0, 0, 6), (0, -THIN, 0))
    text += quad("ceiling", (0, 3, 0), (8, 0, 0), (0, 0, 6), (0, THIN, 0))
    return text


FURNITURE = [  # (texture, lo, hi, projection axis)
    ("wood_dark", (0.5, 0.0, 5.3), (1.7, 1.0, 5.95), "z"),        # cabinet, north-west
    ("iron_plates", (0.8, 1.0, 5.45), (1.3, 1.35, 5.85), "z"),    # box on the cabinet
    ("wood_light", (3.0, 0.75, 4.9), (4.6, 0.8, 5.7), "z"),       # table top
    ("wood_light", (3.05, 0.0, 4.95), (3.12, 0.75, 5.02), "z"),   # table legs
    ("wood_light", (4.48, 0.0, 4.95), (4.55, 0.75, 5.02), "z"),
    ("wood_light", (3.05, 0.0, 5.58), (3.12, 0.75, 5.65), "z"),
    ("wood_light", (4.48, 0.0, 5.58), (4.55, 0.75, 5.65), "z"),
    ("ground_m02", (3.3, 0.8, 5.1), (3.8, 1.15, 5.5), "z"),       # boxes on the table
    ("roof_tiles", (4.0, 0.8, 5.2), (4.4, 1.3, 5.55), "z"),
    ("cliff", (6.4, 0.0, 4.6), (6.8, 3.0, 5.0), "z"),             # pillar
    ("rock", (7.1, 0.0, 1.2), (7.8, 0.7, 1.9), "x"),              # crate by the east wall
    ("iron_cross", (7.2, 0.7, 1.35), (7.6, 1.05, 1.75), "x"),     # box on the crate
    ("door", (7.96, 0.0, 4.2), (8.0, 2.1, 5.1), "x"),             # door on the east wall
    ("wood_dark", (4.0, 0.0, 0.3), (6.0, 0.45, 0.7), "z"),        # bench by the south wall
]


def furniture():
    return "".join(textured_box(t, lo, hi, axis) for t, lo, hi, axis in FURNITURE)


HEADER = """#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 5 }
background { color rgb 0 }
"""
LIGHTS = """light_source { <2.5, 2.8, 3.0> color rgb 0.55 }
light_source { <5.5, 2.8, 3.0> color rgb 0.55 }
"""


def scene(textures):
    return HEADER + textures.declarations() + walls() + furniture() + LIGHTS


MARKER_RADIUS = 0.012


def marker_points():
    """Check points for the ground truth: every poster corner and the top corners of the furniture."""
    points = []
    for wall, posters in POSTERS.items():
        for _, offset, bottom, w, h in posters:
            points += poster_corners(wall, offset, bottom, w, h)
    for _, lo, hi, _ in FURNITURE[:2] + FURNITURE[7:12]:
        points += [(x, hi[1], z) for x in (lo[0], hi[0]) for z in (lo[2], hi[2])]
    return [(p, MARKER_RADIUS) for p in points]


def marker_scene(markers):
    """Only emissive spheres on black: their image centroids must be the points' projections."""
    spheres = "".join(f"sphere {{ {vec(p)}, {r} pigment {{ color rgb 1 }} finish {{ ambient 1 diffuse 0 }} }}\n"
                      for p, r in markers)
    return HEADER + spheres
