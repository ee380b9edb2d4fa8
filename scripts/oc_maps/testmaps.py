"""Small test maps aligned to the 10-pixel tile grid (maps/test/), and the bad-input
fixtures of the map loader (test/data/).

The tile-aligned maps are built as tile grids, True = free, indexed [j, i] (j = row from
the south), then drawn 10 x 10 pixels per tile.
"""

import numpy as np

from .formats import GENERATED_BY, pgm_bytes, yaml_text
from .tiles import FREE_V, OCC_V, PX_PER_TILE


def tiles_to_image(free):
    """Tile grid [j, i] (j from the south) -> 8-bit image, row 0 = north."""
    img = np.where(np.flipud(free), FREE_V, OCC_V).astype(np.uint8)
    return np.kron(img, np.ones((PX_PER_TILE, PX_PER_TILE), dtype=np.uint8))


def grid(cols, rows):
    return np.zeros((rows, cols), dtype=bool)


def fill(g, i0, i1, j0, j1, value=True):
    """Set tiles i0..i1, j0..j1 (inclusive)."""
    g[j0:j1 + 1, i0:i1 + 1] = value


def t_empty_room():
    g = grid(14, 10)
    fill(g, 1, 12, 1, 8)
    return g, "12 x 8 free tiles inside a 1-tile wall"


U_TRAP_START = (5, 8)
U_TRAP_GOAL = (16, 8)


def t_u_trap():
    g = grid(22, 18)
    fill(g, 1, 20, 1, 16)
    # U1 around the start, open to the west, base at i = 8
    fill(g, 8, 8, 5, 11, False)
    fill(g, 4, 8, 5, 5, False)
    fill(g, 4, 8, 11, 11, False)
    # U2 around the goal, open to the east, base at i = 13
    fill(g, 13, 13, 5, 11, False)
    fill(g, 13, 17, 5, 5, False)
    fill(g, 13, 17, 11, 11, False)
    return g, "20 x 16 room, two U obstacles back to back (openings W and E); " \
              "greedy passes from start %s and goal %s both fail" % (
                  list(U_TRAP_START), list(U_TRAP_GOAL))


CORRIDOR_TILES = ([(i, 3) for i in range(7, 12)] + [(11, j) for j in range(4, 10)]
                  + [(i, 9) for i in range(12, 16)])


def t_corridor_1tile():
    g = grid(24, 14)
    fill(g, 1, 6, 1, 7)        # room A
    fill(g, 16, 22, 5, 12)     # room B
    for i, j in CORRIDOR_TILES:
        g[j, i] = True
    return g, "rooms A (6 x 7) and B (7 x 8) joined by a 1-tile corridor of 15 " \
              "tiles with two bends"


def t_diagonal_gap():
    g = grid(16, 12)
    fill(g, 1, 14, 1, 10)
    fill(g, 1, 6, 6, 10, False)   # block NW
    fill(g, 7, 14, 1, 5, False)   # block SE
    return g, "SW region (6 x 5) and NE region (8 x 5) touching only at the corner " \
              "between tiles [6, 5] and [7, 6]"


def t_two_rooms_closed():
    g = grid(19, 10)
    fill(g, 1, 10, 1, 8)
    fill(g, 12, 17, 1, 8)
    return g, "room A (10 x 8) and room B (6 x 8) separated by a solid wall"


def t_colour_room():
    """Room for the colour tests: free, walls and three pieces of furniture."""
    g = grid(16, 12)
    fill(g, 1, 14, 1, 10)
    fill(g, 4, 5, 3, 4, False)     # pure red block
    fill(g, 10, 12, 7, 8, False)   # pure blue block
    fill(g, 8, 8, 5, 5, False)     # green pillar
    return g


# Colours of rgb_room.png: chosen so that only averaging the three channels
# gives the intended map (see maps/README.md).
RGB_FREE = (255, 255, 255)
RGB_RUG = (255, 150, 255)      # free (mean 220 -> occ 0.137); luminance (193) or min channel would block it
RGB_WALL = (140, 0, 0)         # dark red: mean 46.7 -> occupied
RGB_RED = (255, 0, 0)          # mean 85 -> occ 0.667 occupied; first/max channel would say free
RGB_BLUE = (0, 0, 255)         # mean 85 -> occupied; a BGR-swapped first channel would say free
RGB_GREEN = (0, 200, 0)        # mean 66.7 -> occupied


def colour_room_rgb():
    g = t_colour_room()
    rows, cols = g.shape
    img = np.zeros((rows * 10, cols * 10, 3), dtype=np.uint8)

    def paint(i0, i1, j0, j1, colour):
        # tiles i0..i1, j0..j1 (j from the south) -> pixel rows from the top
        r0 = (rows - 1 - j1) * 10
        r1 = (rows - j0) * 10
        img[r0:r1, i0 * 10:(i1 + 1) * 10] = colour

    paint(0, cols - 1, 0, rows - 1, RGB_WALL)
    paint(1, 14, 1, 10, RGB_FREE)
    paint(2, 7, 6, 9, RGB_RUG)
    paint(4, 5, 3, 4, RGB_RED)
    paint(10, 12, 7, 8, RGB_BLUE)
    paint(8, 8, 5, 5, RGB_GREEN)
    return img


def colour_room_grey_alpha():
    rgb = colour_room_rgb().astype(np.float64)
    grey = np.round(rgb.mean(axis=2)).astype(np.uint8)
    alpha = np.full_like(grey, 255)
    return np.dstack([grey, alpha])


TEST_MAPS = [("empty_room", t_empty_room), ("u_trap", t_u_trap),
             ("corridor_1tile", t_corridor_1tile), ("diagonal_gap", t_diagonal_gap),
             ("two_rooms_closed", t_two_rooms_closed)]

RGB_ROOM_DESC = "14 x 10 room as 8-bit RGB: dark red walls, pure red, " \
                "pure blue and green furniture, a pink rug (free)"
GREY_ALPHA_ROOM_DESC = "the rgb_room as grey + alpha (grey = mean of the " \
                       "RGB channels, alpha 255)"


def bad_input_files():
    """The loader's bad-input fixtures: {path relative to the package root: bytes}."""
    files = {}
    small = tiles_to_image(t_empty_room()[0])
    files["test/data/valid_small.pgm"] = pgm_bytes(small)
    files["test/data/valid_small.yaml"] = yaml_text(
        "valid_small.pgm", comment=GENERATED_BY + "a valid control map")
    files["test/data/malformed.yaml"] = (
        b"# generated by scripts/make_maps.py: invalid YAML (unclosed flow sequence)\n"
        b"image: valid_small.pgm\n"
        b"resolution: 0.02\n"
        b"origin: [0.0, 0.0, 0.0\n"
        b"negate: 0\n"
        b"occupied_thresh: 0.65\n"
        b"free_thresh: 0.196\n")
    files["test/data/missing_image.yaml"] = yaml_text(
        "does_not_exist.pgm", comment=GENERATED_BY + "valid YAML, the image does not exist")
    files["test/data/not_an_image.png"] = (
        b"This is a text file named .png, not an image.\n"
        b"A map loader must reject it with a clear error.\n")
    files["test/data/not_an_image.yaml"] = yaml_text(
        "not_an_image.png", comment=GENERATED_BY + "the image is a text file")
    files["test/data/missing_key.yaml"] = b"".join(
        line + b"\n" for line in yaml_text(
            "valid_small.pgm", comment=GENERATED_BY + "no resolution key").splitlines()
        if not line.startswith(b"resolution"))
    return files
