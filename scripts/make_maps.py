#!/usr/bin/python3
"""Generate the map files of the online_coverage package.

Writes, relative to the package root (the parent of this script's folder):

  maps/map1.{yaml,pgm} ... maps/map8.{yaml,pgm}
      benchmark maps, 0.02 m/pixel, 55-65 tiles of 0.2 m a side, in the spirit
      of the eight maps of Khan et al. 2017 (whose figures are lost):
      1-3 rooms with furniture, 4-5 complex corridors, 6 an apartment,
      7 a hall with pillars and L-shaped obstacles, 8 a cave-like environment.
  maps/test/*.{yaml,pgm,png}
      small maps aligned to the 10-pixel tile grid, for unit tests.
  test/data/*
      bad-input fixtures for the map loader.
  maps/README.md
      the table of every map, with its free tile count and default start.

The output is deterministic: every random choice comes from random.Random with a
fixed seed, drawing is done with Pillow, nothing is read from the network.

Tiling rule (the package's and shared/tools/validate_run.py's): a pixel is free
iff (255 - v) / 255 < free_thresh, with v the mean of the colour channels (an
alpha channel is not averaged in); tile (i, j) covers x in [ox + i*s, ox + (i+1)*s),
y in [oy + j*s, oy + (j+1)*s), s = 0.2 m; it is free iff every pixel whose centre
lies in it is free; tiles reaching past the image are obstacles. Image row 0 is
north (largest y).

Usage:
  scripts/make_maps.py            generate and write every file, print a summary
  scripts/make_maps.py --check    generate in memory, compare with the files on
                                  disk (PNG by pixels, the rest by bytes), exit 1
                                  when anything differs or is missing
  scripts/make_maps.py --out DIR  write under DIR instead of the package root
"""

import argparse
import io
import math
import os
import random
import sys
from collections import deque

import numpy as np
from PIL import Image, ImageDraw

RES = 0.02            # [m/pixel] resolution of every map written here
TILE = 0.2            # [m] tile side = 2 x default robot radius 0.1 m
PX_PER_TILE = 10      # TILE / RES
FREE_V = 254          # pixel value of free space
OCC_V = 0             # pixel value of obstacles
FREE_THRESH = 0.196
OCC_THRESH = 0.65

# Benchmark acceptance limits, checked for every generated benchmark map.
BENCH_MIN_FREE = 2500
BENCH_MAX_FREE = 3500
BENCH_MAX_UNREACHABLE = 12      # free tiles outside the largest component
BENCH_MAX_POCKET = 4            # size of the largest such pocket
BENCH_MAX_THIN = 12             # free tiles in no 2 x 2 free block (dead-end nooks)

# Door and passage widths [px]; 25 px guarantees one full tile, 30 px usually two.
DOOR_MIN = 32
CLEARANCE = 32                  # gap kept between randomly placed obstacles [px]


# ----------------------------------------------------------------------------
# Tiling and analysis
# ----------------------------------------------------------------------------

def pixel_values(arr):
    """Mean of the colour channels (alpha not counted), as float, row 0 = top."""
    a = np.asarray(arr)
    if a.ndim == 3:
        ch = a.shape[2]
        if ch in (2, 4):
            a = a[:, :, :ch - 1]
        a = a.mean(axis=2)
    return a.astype(np.float64)


def free_pixels(values, negate=0, free_thresh=FREE_THRESH):
    occ = values / 255.0 if negate else (255.0 - values) / 255.0
    return occ < free_thresh


def tile_grid(free_px, res=RES, origin=(0.0, 0.0), tile=TILE):
    """Free tiles, indexed [j, i] (j = row from the south, i = column from the west)."""
    h, w = free_px.shape
    cols = int(math.ceil(w * res / tile - 1e-9))
    rows = int(math.ceil(h * res / tile - 1e-9))
    # pixel centres relative to the grid origin (= map origin)
    xs = (np.arange(w) + 0.5) * res
    ys = (h - np.arange(h) - 0.5) * res
    ti = np.floor(xs / tile + 1e-9).astype(np.int64)
    tj = np.floor(ys / tile + 1e-9).astype(np.int64)
    idx = (tj[:, None] * cols + ti[None, :]).ravel()
    n = rows * cols
    count = np.bincount(idx, minlength=n)
    nfree = np.bincount(idx, weights=free_px.ravel().astype(np.float64), minlength=n)
    free = (count > 0) & (nfree == count)
    free = free.reshape(rows, cols)
    past_i = (np.arange(cols) + 1) * tile > w * res + 1e-9
    past_j = (np.arange(rows) + 1) * tile > h * res + 1e-9
    free[:, past_i] = False
    free[past_j, :] = False
    return free


def components(free, diagonal=False):
    """Label connected free tiles (4-connected, or 8-connected without corner
    cutting when diagonal). Labels are numbered in scan order (j, then i)."""
    rows, cols = free.shape
    labels = -np.ones((rows, cols), dtype=np.int64)
    sizes = []
    steps4 = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    steps8 = steps4 + [(1, 1), (1, -1), (-1, 1), (-1, -1)]
    steps = steps8 if diagonal else steps4
    for j in range(rows):
        for i in range(cols):
            if not free[j, i] or labels[j, i] >= 0:
                continue
            lab = len(sizes)
            labels[j, i] = lab
            q = deque([(i, j)])
            size = 0
            while q:
                ci, cj = q.popleft()
                size += 1
                for di, dj in steps:
                    ni, nj = ci + di, cj + dj
                    if not (0 <= ni < cols and 0 <= nj < rows):
                        continue
                    if not free[nj, ni] or labels[nj, ni] >= 0:
                        continue
                    if di and dj and not (free[cj, ni] and free[nj, ci]):
                        continue
                    labels[nj, ni] = lab
                    q.append((ni, nj))
            sizes.append(size)
    return labels, sizes


def default_start(free):
    """Tile of the largest 4-connected component nearest the grid centre.

    Distance: Euclidean between tile centres (i+0.5, j+0.5) and (cols/2, rows/2),
    compared exactly as the integer (2i+1-cols)^2 + (2j+1-rows)^2; ties by the
    smallest row j, then the smallest column i. Equal-sized largest components:
    the one whose first tile in scan order (j, then i) comes first.
    """
    labels, sizes = components(free)
    if not sizes:
        return None
    best = max(range(len(sizes)), key=lambda k: (sizes[k], -k))
    rows, cols = free.shape
    js, is_ = np.nonzero(labels == best)
    d2 = (2 * is_ + 1 - cols) ** 2 + (2 * js + 1 - rows) ** 2
    k = np.lexsort((is_, js, d2))[0]
    return int(is_[k]), int(js[k])


def thin_tiles(free):
    """Free tiles that belong to no 2 x 2 block of free tiles."""
    f = free
    blk = f[:-1, :-1] & f[1:, :-1] & f[:-1, 1:] & f[1:, 1:]
    inblk = np.zeros_like(f)
    inblk[:-1, :-1] |= blk
    inblk[1:, :-1] |= blk
    inblk[:-1, 1:] |= blk
    inblk[1:, 1:] |= blk
    return f & ~inblk


def analyse(values, res=RES, origin=(0.0, 0.0)):
    fp = free_pixels(values)
    free = tile_grid(fp, res, origin)
    labels, sizes = components(free)
    start = default_start(free)
    rows, cols = free.shape
    return {
        "free": free, "labels": labels, "sizes": sizes, "cols": cols, "rows": rows,
        "n_free": int(free.sum()), "n_comp": len(sizes),
        "largest": max(sizes) if sizes else 0, "start": start,
        "start_m": None if start is None else (origin[0] + (start[0] + 0.5) * TILE,
                                               origin[1] + (start[1] + 0.5) * TILE),
    }


# ----------------------------------------------------------------------------
# Greedy pass of TWPS (paper-notes.md), used to check the u_trap map
# ----------------------------------------------------------------------------

# v1..v8 counter-clockwise from east; the first neighbour of smallest distance wins.
NEIGH8 = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]


def greedy_pass(free, src, dst, stop=None):
    """Greedy 8-neighbour descent of the Euclidean distance to dst, no corner cutting.
    Returns (reached, visited list). Stops when dst is reached, when a tile of
    `stop` is entered, or fails on a local minimum / revisit."""
    rows, cols = free.shape
    cur = src
    seen = [cur]
    seen_set = {cur}
    stop = stop or set()

    def dist(t):
        return math.hypot(t[0] - dst[0], t[1] - dst[1])

    while cur != dst:
        if cur in stop and cur != src:
            return True, seen
        best, best_d = None, dist(cur)
        for di, dj in NEIGH8:
            ni, nj = cur[0] + di, cur[1] + dj
            if not (0 <= ni < cols and 0 <= nj < rows) or not free[nj, ni]:
                continue
            if di and dj and not (free[cur[1], ni] and free[nj, cur[0]]):
                continue
            d = dist((ni, nj))
            if d < best_d:
                best, best_d = (ni, nj), d
        if best is None or best in seen_set:
            return False, seen
        cur = best
        seen.append(cur)
        seen_set.add(cur)
    return True, seen


# ----------------------------------------------------------------------------
# Drawing
# ----------------------------------------------------------------------------

def rect(cx, cy, w, h, angle=0.0):
    """Rectangle centred at (cx, cy) [px], rotated by angle [deg], as a polygon."""
    a = math.radians(angle)
    c, s = math.cos(a), math.sin(a)
    pts = []
    for dx, dy in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)):
        pts.append((cx + c * dx - s * dy, cy + s * dx + c * dy))
    return pts


def box(x0, y0, x1, y1):
    """Axis-aligned box covering pixels x0..x1-1, y0..y1-1."""
    return [(x0, y0), (x1 - 1, y0), (x1 - 1, y1 - 1), (x0, y1 - 1)]


def disc(cx, cy, r, n=40):
    return [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n))
            for k in range(n)]


def lshape(cx, cy, a, b, t, angle=0.0):
    """L of legs a (along x) and b (along y), thickness t, corner near (cx, cy)."""
    local = [(0, 0), (a, 0), (a, t), (t, t), (t, b), (0, b)]
    # centre the bounding box on (cx, cy)
    local = [(x - a / 2, y - b / 2) for x, y in local]
    r = math.radians(angle)
    c, s = math.cos(r), math.sin(r)
    return [(cx + c * x - s * y, cy + s * x + c * y) for x, y in local]


def blob(rng, cx, cy, r0, sx=1.0, sy=1.0, angle=0.0, rough=0.18, n=72):
    """Smooth organic blob: a radius with a few random low harmonics."""
    harm = [(k, rng.uniform(0.0, rough / math.sqrt(k - 1)), rng.uniform(0, 2 * math.pi))
            for k in range(2, 6)]
    a = math.radians(angle)
    c, s = math.cos(a), math.sin(a)
    pts = []
    for m in range(n):
        t = 2 * math.pi * m / n
        r = r0 * (1.0 + sum(amp * math.cos(k * t + ph) for k, amp, ph in harm))
        r = max(r, 0.45 * r0)
        dx, dy = sx * r * math.cos(t), sy * r * math.sin(t)
        pts.append((cx + c * dx - s * dy, cy + s * dx + c * dy))
    return pts


def render(poly):
    """Rasterise a polygon: returns (x0, y0, mask) with mask[y - y0, x - x0]."""
    xs = [p[0] for p in poly]
    ys = [p[1] for p in poly]
    x0, y0 = int(math.floor(min(xs))), int(math.floor(min(ys)))
    x1, y1 = int(math.ceil(max(xs))) + 1, int(math.ceil(max(ys))) + 1
    im = Image.new("L", (x1 - x0, y1 - y0), 0)
    ImageDraw.Draw(im).polygon([(x - x0, y - y0) for x, y in poly], fill=1, outline=1)
    return x0, y0, np.asarray(im, dtype=bool)


def dilate(mask, r):
    """Binary dilation by a (2r+1) square (Chebyshev distance r)."""
    if r <= 0:
        return mask.copy()

    def along(a, axis):
        n = a.shape[axis]
        c = np.cumsum(a.astype(np.int32), axis=axis)
        pad = [(0, 0), (0, 0)]
        pad[axis] = (1, 0)
        c = np.pad(c, pad)
        hi = np.minimum(np.arange(n) + r + 1, n)
        lo = np.maximum(np.arange(n) - r, 0)
        return (np.take(c, hi, axis=axis) - np.take(c, lo, axis=axis)) > 0

    return along(along(mask, 0), 1)


class Plan:
    """A map under construction: wall, furniture and keep-out layers [row, col]."""

    def __init__(self, w, h):
        self.w, self.h = w, h
        self.walls = np.zeros((h, w), dtype=bool)
        self.furn = np.zeros((h, w), dtype=bool)
        self.keep = np.zeros((h, w), dtype=bool)

    # -- walls
    def wall(self, x0, y0, x1, y1):
        """Solid wall over pixels x0..x1-1, y0..y1-1 (clipped to the image)."""
        x0, y0 = max(0, int(x0)), max(0, int(y0))
        x1, y1 = min(self.w, int(x1)), min(self.h, int(y1))
        if x1 > x0 and y1 > y0:
            self.walls[y0:y1, x0:x1] = True

    def outer(self, left, top, right, bottom):
        self.wall(0, 0, left, self.h)
        self.wall(0, 0, self.w, top)
        self.wall(self.w - right, 0, self.w, self.h)
        self.wall(0, self.h - bottom, self.w, self.h)

    def keepout(self, x0, y0, x1, y1):
        x0, y0 = max(0, int(x0)), max(0, int(y0))
        x1, y1 = min(self.w, int(x1)), min(self.h, int(y1))
        self.keep[y0:y1, x0:x1] = True

    def hwall(self, y, t, x0, x1, doors=(), margin=40):
        """Horizontal wall rows y..y+t-1 from x0 to x1-1, with door gaps
        (start, width); each door gets a keep-out `margin` px either side."""
        cuts = sorted(doors)
        x = x0
        for ds, dw in cuts:
            assert dw >= DOOR_MIN, dw
            self.wall(x, y, ds, y + t)
            self.keepout(ds - 4, y - margin, ds + dw + 4, y + t + margin)
            x = ds + dw
        self.wall(x, y, x1, y + t)

    def vwall(self, x, t, y0, y1, doors=(), margin=40):
        cuts = sorted(doors)
        y = y0
        for ds, dw in cuts:
            assert dw >= DOOR_MIN, dw
            self.wall(x, y, x + t, ds)
            self.keepout(x - margin, ds - 4, x + t + margin, ds + dw + 4)
            y = ds + dw
        self.wall(x, y, x + t, y1)

    # -- shapes
    def add(self, poly, layer="furn"):
        x0, y0, m = render(poly)
        h, w = m.shape
        ax0, ay0 = max(0, x0), max(0, y0)
        ax1, ay1 = min(self.w, x0 + w), min(self.h, y0 + h)
        if ax1 <= ax0 or ay1 <= ay0:
            return
        sub = m[ay0 - y0:ay1 - y0, ax0 - x0:ax1 - x0]
        target = self.walls if layer == "walls" else self.furn
        target[ay0:ay1, ax0:ax1] |= sub

    def fits(self, poly, clearance=CLEARANCE, ignore_walls=False):
        """True when poly lies inside the image, off the keep-out zones, and at
        least `clearance` px (Chebyshev) from every obstacle drawn so far."""
        x0, y0, m = render(poly)
        h, w = m.shape
        if x0 < 0 or y0 < 0 or x0 + w > self.w or y0 + h > self.h:
            return False
        c = clearance
        wx0, wy0 = max(0, x0 - c), max(0, y0 - c)
        wx1, wy1 = min(self.w, x0 + w + c), min(self.h, y0 + h + c)
        big = np.zeros((wy1 - wy0, wx1 - wx0), dtype=bool)
        big[y0 - wy0:y0 - wy0 + h, x0 - wx0:x0 - wx0 + w] = m
        if (big & self.keep[wy0:wy1, wx0:wx1]).any():
            return False
        occ = self.furn[wy0:wy1, wx0:wx1]
        if not ignore_walls:
            occ = occ | self.walls[wy0:wy1, wx0:wx1]
        return not (dilate(big, c) & occ).any()

    def scatter(self, rng, region, count, makers, clearance=CLEARANCE, tries=4000):
        """Place up to `count` obstacles from weighted makers [(weight, f(rng, x, y))]
        at random centres in region (x0, y0, x1, y1), each only where it fits."""
        total = sum(wt for wt, _ in makers)
        placed = 0
        for _ in range(tries):
            if placed >= count:
                break
            x = rng.uniform(region[0], region[2])
            y = rng.uniform(region[1], region[3])
            pick = rng.uniform(0, total)
            for wt, f in makers:
                pick -= wt
                if pick <= 0:
                    break
            poly = f(rng, x, y)
            if self.fits(poly, clearance):
                self.add(poly)
                placed += 1
        return placed

    def image(self):
        img = np.full((self.h, self.w), FREE_V, dtype=np.uint8)
        img[self.walls | self.furn] = OCC_V
        return img


# Furniture makers: f(rng, cx, cy) -> polygon [px]
def _angle(rng, tilted=0.5, spread=35.0):
    if rng.random() < tilted:
        return rng.uniform(-spread, spread)
    return rng.choice([0.0, 90.0])


def mk_table(rng, x, y):
    return rect(x, y, rng.uniform(40, 90), rng.uniform(24, 48), _angle(rng))


def mk_round_table(rng, x, y):
    return disc(x, y, rng.uniform(12, 26))


def mk_small_round(rng, x, y):
    return disc(x, y, rng.uniform(6, 11), n=24)


def mk_cabinet(rng, x, y):
    return rect(x, y, rng.uniform(20, 30), rng.uniform(50, 80), _angle(rng, 0.3, 20))


def mk_desk_chair(rng, x, y):
    """A desk with a chair touching it (one obstacle)."""
    a = _angle(rng, 0.4, 30)
    w, h = rng.uniform(50, 70), rng.uniform(26, 34)
    d = rect(x, y, w, h, a)
    r = math.radians(a)
    off = h / 2 + 8
    cx, cy = x - math.sin(r) * off, y + math.cos(r) * off
    return _union_hull(d, rect(cx, cy, 18, 18, a))


def _union_hull(p, q):
    """Convex hull of two polygons (keeps furniture groups a single convex piece,
    so no narrow pockets appear between them)."""
    pts = sorted(set((round(x, 3), round(y, 3)) for x, y in p + q))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for pt in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], pt) <= 0:
            lower.pop()
        lower.append(pt)
    for pt in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], pt) <= 0:
            upper.pop()
        upper.append(pt)
    return lower[:-1] + upper[:-1]


FURNITURE = [(4, mk_table), (2, mk_round_table), (2, mk_small_round), (1, mk_cabinet),
             (1, mk_desk_chair)]


# ----------------------------------------------------------------------------
# Benchmark maps
# ----------------------------------------------------------------------------

def map1():
    """One large room with furniture; a closed utility block in the NE corner."""
    rng = random.Random(101)
    W, H = 611, 617
    p = Plan(W, H)
    p.outer(14, 14, 13, 16)
    p.wall(W - 128, 0, W, 113)               # utility block (NE corner)
    p.wall(232, 0, 291, 47)                  # chimney breast on the north wall
    p.wall(0, 284, 43, 372)                  # column bulge on the west wall
    # furniture against walls
    p.add(box(120, H - 52, 262, H - 16))     # sofa on the south wall
    p.add(box(W - 44, 240, W - 13, 377))     # sideboard on the east wall
    p.add(box(291, 14, 420, 38))             # low shelf beside the chimney breast
    p.keepout(44, 20, 120, 100)              # leave a free corner near the entrance
    makers = [(5, mk_table), (2, mk_round_table), (1, mk_small_round), (2, mk_cabinet),
              (2, mk_desk_chair)]
    p.scatter(rng, (40, 40, W - 40, H - 40), 17, makers)
    return p, "one large room with scattered tables, desks, round tables and cabinets; " \
              "a closed utility block in the NE corner, wall bulges"


def map2():
    """Two rooms side by side joined by two doorways."""
    rng = random.Random(202)
    W, H = 641, 603
    p = Plan(W, H)
    p.outer(15, 13, 14, 15)
    xw = 351
    p.vwall(xw, 11, 0, H, doors=[(117, 41), (406, 37)])
    # west room (living room)
    p.add(box(15, 180, 47, 330))              # bookshelf on the west wall
    p.add(lshape(128, H - 15 - 46, 150, 92, 34, 0))   # L sofa against the south wall
    # east room (office)
    p.add(box(xw + 100, 13, W - 14, 41))      # shelves in the NE corner
    p.add(box(W - 48, 230, W - 14, 460))      # counter on the east wall
    p.scatter(rng, (35, 35, xw - 10, H - 30), 9, FURNITURE)
    p.scatter(rng, (xw + 30, 50, W - 50, H - 25), 9, FURNITURE)
    return p, "two rooms side by side (living room, office) joined by two doorways; " \
              "wall furniture, tables, round obstacles"


def map3():
    """A few rooms: two rooms in the north, a big room and a store room in the south."""
    rng = random.Random(303)
    W, H = 617, 633
    p = Plan(W, H)
    p.outer(13, 14, 13, 13)
    yh, xv = 311, 301
    p.hwall(yh, 11, 0, W, doors=[(92, 37), (421, 41)])
    p.vwall(xv, 10, 0, yh, doors=[(148, 36)])
    # store room in the SE corner
    xs, ys = W - 136, H - 148
    p.vwall(xs, 10, ys, H, doors=[(ys + 46, 36)])
    p.hwall(ys, 10, xs, W)
    # furniture
    p.add(box(13, 14, 120, 44))              # NW room: shelf
    p.add(box(W - 43, 14, W - 13, 180))      # NE room: cabinet in the corner
    p.add(box(xs + 40, H - 71, W - 13, H - 13))   # store room: boxes
    p.add(box(13, 390, 44, 530))             # south room: sideboard
    p.scatter(rng, (30, 30, xv - 5, yh - 10), 6, FURNITURE)
    p.scatter(rng, (xv + 15, 30, W - 20, yh - 10), 6, FURNITURE)
    p.scatter(rng, (30, yh + 20, xs - 10, H - 20), 10, FURNITURE)
    return p, "four rooms (two north, a large south room, a store room) " \
              "with doorways, furniture and round obstacles"


def _lattice(rng, inner0, inner1, classes, tmin, tmax):
    """Cell spans [(a, b)] of clear space and wall spans between them.
    classes: list of (lo, hi) clear widths, one per cell."""
    n = len(classes)
    walls = [rng.randint(tmin, tmax) for _ in range(n - 1)]
    total = inner1 - inner0 - sum(walls)
    lo = sum(c[0] for c in classes)
    hi = sum(c[1] for c in classes)
    assert lo <= total <= hi, (total, lo, hi)
    widths = [c[0] for c in classes]
    extra = total - lo
    while extra > 0:
        k = rng.randrange(n)
        if widths[k] < classes[k][1]:
            widths[k] += 1
            extra -= 1
    cells, wspans = [], []
    x = inner0
    for k in range(n):
        cells.append((x, x + widths[k]))
        x += widths[k]
        if k < n - 1:
            wspans.append((x, x + walls[k]))
            x += walls[k]
    assert x == inner1
    return cells, wspans


def maze_office(rng, w, h, outer, xclasses, yclasses, tmin, tmax, loops, rooms,
                solid, door_p, furnish=0):
    """Maze-like office: a lattice of cells, a random spanning tree of open
    walls, a few extra openings (loops), some rooms (merged cell blocks entered
    by doors) and some solid blocks (dead-end cells filled in)."""
    p = Plan(w, h)
    p.outer(*outer)
    xc, xw = _lattice(rng, outer[0], w - outer[2], xclasses, tmin, tmax)
    yc, yw = _lattice(rng, outer[1], h - outer[3], yclasses, tmin, tmax)
    nx, ny = len(xc), len(yc)
    # edges: ('v', a, b) between (a, b) and (a+1, b); ('h', a, b) between (a, b) and (a, b+1)
    state = {}
    for a in range(nx - 1):
        for b in range(ny):
            state[("v", a, b)] = "wall"
    for a in range(nx):
        for b in range(ny - 1):
            state[("h", a, b)] = "wall"

    def edge(c1, c2):
        (a1, b1), (a2, b2) = sorted([c1, c2])
        return ("v", a1, b1) if b1 == b2 else ("h", a1, b1)

    def nbrs(c):
        a, b = c
        out = []
        for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            if 0 <= a + da < nx and 0 <= b + db < ny:
                out.append((a + da, b + db))
        return out

    # spanning tree by randomized depth-first search
    start = (rng.randrange(nx), rng.randrange(ny))
    seen = {start}
    stack = [start]
    while stack:
        c = stack[-1]
        cand = [n for n in nbrs(c) if n not in seen]
        if not cand:
            stack.pop()
            continue
        n = rng.choice(cand)
        state[edge(c, n)] = "door" if rng.random() < door_p else "open"
        seen.add(n)
        stack.append(n)
    # loops
    walls_left = sorted(k for k, v in state.items() if v == "wall")
    rng.shuffle(walls_left)
    for k in walls_left[:int(loops * len(walls_left))]:
        state[k] = "door" if rng.random() < door_p else "open"
    # rooms: blocks of cells whose inner walls vanish and whose outer openings are doors
    in_room = set()
    room_list = []
    for rw, rh in rooms:
        for _ in range(200):
            a0, b0 = rng.randrange(nx - rw + 1), rng.randrange(ny - rh + 1)
            cells = {(a0 + i, b0 + j) for i in range(rw) for j in range(rh)}
            ring = {(a0 + i, b0 + j) for i in range(-1, rw + 1) for j in range(-1, rh + 1)}
            if ring & in_room:
                continue
            in_room |= cells
            room_list.append((a0, b0, rw, rh))
            for c in cells:
                for n in nbrs(c):
                    e = edge(c, n)
                    if n in cells:
                        state[e] = "open"
                    elif state[e] == "open":
                        state[e] = "door"
            break
    # solid blocks: cells with a single opening, filled in (the rest stays connected)
    filled = set()
    for _ in range(solid):
        cand = []
        for a in range(nx):
            for b in range(ny):
                c = (a, b)
                if c in in_room or c in filled:
                    continue
                deg = [n for n in nbrs(c) if state[edge(c, n)] != "wall"]
                if len(deg) == 1:
                    cand.append(c)
        if not cand:
            break
        c = rng.choice(cand)
        filled.add(c)
        for n in nbrs(c):
            state[edge(c, n)] = "wall"
        (x0, x1), (y0, y1) = xc[c[0]], yc[c[1]]
        p.wall(x0, y0, x1, y1)

    def span(key):
        kind, a, b = key
        if kind == "v":
            return xw[a], yc[b], False
        return xc[a], yw[b], True

    # resolve doors: a segment too short for a door with jambs is opened whole
    doors = {}
    for key in sorted(state):
        if state[key] != "door":
            continue
        (x0, x1), (y0, y1), horizontal = span(key)
        length = (x1 - x0) if horizontal else (y1 - y0)
        dw = rng.randint(DOOR_MIN, DOOR_MIN + 8)
        if length < dw + 8:
            state[key] = "open"
        else:
            doors[key] = (rng.randint(4, length - dw - 4), dw)
    for key, st in sorted(state.items()):
        if st == "open":
            continue
        (x0, x1), (y0, y1), horizontal = span(key)
        if st == "wall":
            p.wall(x0, y0, x1, y1)
        elif horizontal:
            s, dw = doors[key]
            p.wall(x0, y0, x0 + s, y1)
            p.wall(x0 + s + dw, y0, x1, y1)
        else:
            s, dw = doors[key]
            p.wall(x0, y0, x1, y0 + s)
            p.wall(x0, y0 + s + dw, x1, y1)
    # junction posts wherever a wall or door segment meets the junction
    for a in range(nx - 1):
        for b in range(ny - 1):
            around = [state[("v", a, b)], state[("v", a, b + 1)],
                      state[("h", a, b)], state[("h", a + 1, b)]]
            if any(s != "open" for s in around):
                (x0, x1), (y0, y1) = xw[a], yw[b]
                p.wall(x0, y0, x1, y1)
    # a little furniture in the rooms
    for (a0, b0, rw, rh) in room_list[:furnish]:
        x0, x1 = xc[a0][0], xc[a0 + rw - 1][1]
        y0, y1 = yc[b0][0], yc[b0 + rh - 1][1]
        p.scatter(rng, (x0 + 20, y0 + 20, x1 - 20, y1 - 20), 2,
                  [(2, mk_table), (1, mk_round_table)], tries=300)
    return p


def map4():
    rng = random.Random(404)
    narrow = (32, 46)
    p = maze_office(rng, 650, 637, (14, 15, 13, 14), [narrow] * 12, [narrow] * 12,
                    7, 10, loops=0.12, rooms=[(2, 2), (3, 2), (2, 3)], solid=0,
                    door_p=0.15, furnish=3)
    return p, "maze-like office: corridors 32-46 px (2-4 tiles) between thin walls, " \
              "many dead ends, a few loops, three rooms entered by doors"


def map5():
    rng = random.Random(505)
    c, r = (32, 44), (58, 84)     # corridor and room widths [px]
    xcl = [c, r, c, r, c, c, r, c, r, c]
    ycl = [r, c, r, c, c, r, c, r, c, r]
    p = maze_office(rng, 643, 650, (13, 14, 14, 13), xcl, ycl, 7, 10,
                    loops=0.18, rooms=[(2, 2), (2, 2)], solid=3, door_p=0.55, furnish=4)
    return p, "office floor: corridors 32-44 px wide between offices of 58-84 px, " \
              "doors, dead ends, three solid blocks (closed cores), two larger rooms"


def map6():
    """Apartment: hallway, living room, kitchen, two bedrooms, bathroom."""
    rng = random.Random(606)
    W, H = 650, 644
    p = Plan(W, H)
    p.outer(14, 14, 15, 15)
    # hallway between y 290 and 351
    p.hwall(280, 10, 0, W, doors=[(160, 88), (478, 48)])
    p.hwall(352, 10, 0, W, doors=[(168, 48), (300, 42), (450, 48)])
    p.vwall(398, 10, 0, 280, doors=[(104, 60)])         # living | kitchen
    p.vwall(248, 10, 362, H)                             # bedroom 1 | bathroom
    p.vwall(398, 10, 362, H)                             # bathroom | bedroom 2
    # living room (x 14..398, y 14..280)
    p.add(lshape(62, 82, 96, 136, 34, 0))                # L sofa in the NW corner
    p.add(rect(160, 110, 60, 34, 0))                     # coffee table
    p.add(box(210, 14, 330, 38))                         # TV cabinet on the north wall
    p.add(_union_hull(disc(300, 200, 28),                # dining table with chairs
                      rect(300, 164, 16, 14) + rect(300, 236, 16, 14)))
    # kitchen (x 408..635, y 14..280)
    p.add(box(445, 14, 635, 44))                         # counter, north wall
    p.add(box(603, 44, 635, 215))                        # counter, east wall
    p.add(rect(505, 160, 92, 34, 8))                     # island
    # bedroom 1 (x 14..248, y 362..629)
    p.add(box(14, 470, 120, 556))                        # bed on the west wall
    p.add(box(14, 440, 42, 470))                         # night stand
    p.add(box(134, 597, 248, 629))                       # wardrobe in the SE corner
    # bathroom (x 258..398, y 362..629)
    p.add(box(258, 580, 398, 629))                       # bath tub
    p.add(box(356, 410, 398, 444))                       # toilet
    p.add(box(258, 470, 288, 514))                       # wash basin
    # bedroom 2 (x 408..635, y 362..629)
    p.add(box(529, 450, 635, 536))                       # bed on the east wall
    p.add(box(408, 597, 492, 629))                       # desk in the SW corner
    p.add(disc(450, 584, 13))                            # its chair, touching it
    p.add(box(408, 410, 434, 482))                       # chest of drawers
    # a few loose things (plants, stools, small tables)
    small = [(2, mk_small_round), (1, mk_round_table), (1, mk_table)]
    p.scatter(rng, (20, 20, 390, 272), 3, small)
    p.scatter(rng, (414, 50, 630, 272), 1, small)
    p.scatter(rng, (20, 368, 242, 624), 2, small)
    p.scatter(rng, (414, 368, 630, 624), 2, small)
    return p, "apartment: hallway with living room and kitchen to the north, two " \
              "bedrooms and a bathroom to the south, doorways 42-88 px, furniture"


def map7():
    """A hall with pillars and L-shaped obstacles, an office room in the NE corner."""
    rng = random.Random(707)
    p = Plan(597, 603)
    p.outer(13, 15, 14, 13)
    # office room in the NE corner
    p.vwall(431, 10, 0, 172, doors=[(62, 38)])
    p.hwall(162, 10, 431, 597, doors=[(488, 42)])
    p.add(box(520, 15, 583, 45))                 # its desk on the north wall
    # pillars on a jittered grid
    k = 0
    for gy in (128, 248, 368, 488):
        for gx in (112, 230, 348, 466):
            if gx > 400 and gy < 200:
                continue
            x, y = gx + rng.uniform(-7, 7), gy + rng.uniform(-7, 7)
            if k % 2 == 0:
                p.add(disc(x, y, rng.uniform(10, 13)))
            else:
                p.add(rect(x, y, 22, 22, rng.choice([0.0, 45.0])))
            k += 1
    # L-shaped counters and shelves, crates
    def mk_l(rng, x, y):
        a = rng.uniform(50, 90)
        b = rng.uniform(40, 80)
        t = rng.uniform(18, 26)
        return lshape(x, y, a, b, t, rng.choice([0, 90, 180, 270]) + rng.uniform(-12, 12))

    def mk_crate(rng, x, y):
        return rect(x, y, rng.uniform(24, 40), rng.uniform(24, 40), rng.uniform(-20, 20))

    p.scatter(rng, (40, 40, 560, 565), 9, [(1, mk_l)], clearance=34)
    p.scatter(rng, (40, 40, 560, 565), 6, [(1, mk_crate), (1, mk_cabinet)], clearance=34)
    return p, "hall with a jittered grid of round and square pillars, L-shaped " \
              "counters, crates; an office room in the NE corner with two doors"


def map8():
    """Cave-like, less structured: irregular outer boundary, organic blobs."""
    rng = random.Random(808)
    W = H = 648
    p = Plan(W, H)
    cx, cy, R = W / 2, H / 2, 310.0

    def squircle(t):
        c, s = math.cos(t), math.sin(t)
        return R / (abs(c) ** 5 + abs(s) ** 5) ** 0.2

    harm = [(k, rng.uniform(0.01, 0.06), rng.uniform(0, 2 * math.pi)) for k in range(2, 10)]
    pts = []
    n = 360
    for m in range(n):
        t = 2 * math.pi * m / n
        d = sum(a * math.cos(k * t + ph) for k, a, ph in harm)
        f = 0.96 + d
        f = f if f < 0.98 else 1.0 - 0.02 * math.exp(-(f - 0.98) / 0.02)  # soft cap at 1
        r = squircle(t) * f
        pts.append((cx + r * math.cos(t), cy + r * math.sin(t)))
    x0, y0, inside = render(pts)
    outside = np.ones((H, W), dtype=bool)
    outside[y0:y0 + inside.shape[0], x0:x0 + inside.shape[1]] &= ~inside
    p.walls |= outside
    # peninsulas: elongated blobs reaching in from the boundary
    for k in range(6):
        t = 2 * math.pi * (k + rng.uniform(-0.2, 0.2)) / 6 + 0.3
        r0 = rng.uniform(28, 40)
        sx = rng.uniform(1.3, 1.8)
        rr = squircle(t) * 0.94 - 0.45 * sx * r0
        p.add(blob(rng, cx + rr * math.cos(t), cy + rr * math.sin(t), r0, sx,
                   rng.uniform(0.6, 0.85), math.degrees(t) + rng.uniform(-25, 25)),
              layer="walls")
    # free-standing blobs and ridges
    def mk_blob(rng, x, y):
        return blob(rng, x, y, rng.uniform(18, 40), rng.uniform(1.0, 1.8),
                    rng.uniform(0.5, 0.9), rng.uniform(0, 180), rough=0.22)

    def mk_rock(rng, x, y):
        return blob(rng, x, y, rng.uniform(8, 14), 1.0, rng.uniform(0.7, 1.0),
                    rng.uniform(0, 180), rough=0.1, n=36)

    p.scatter(rng, (40, 40, W - 40, H - 40), 9, [(1, mk_blob)], clearance=36)
    p.scatter(rng, (40, 40, W - 40, H - 40), 6, [(1, mk_rock)], clearance=34)
    return p, "cave-like, less structured: irregular smooth outer boundary with " \
              "peninsulas, organic blobs and small rocks"


BENCHMARKS = [("map1", map1), ("map2", map2), ("map3", map3), ("map4", map4),
              ("map5", map5), ("map6", map6), ("map7", map7), ("map8", map8)]


# ----------------------------------------------------------------------------
# Test maps (tile-aligned): built as tile grids, True = free, indexed [j, i]
# ----------------------------------------------------------------------------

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


# ----------------------------------------------------------------------------
# Output
# ----------------------------------------------------------------------------

def yaml_text(image, resolution=RES, origin=(0.0, 0.0, 0.0), comment=None):
    lines = []
    if comment:
        lines.append("# " + comment)
    lines += [
        "image: %s" % image,
        "resolution: %s" % repr(resolution),
        "origin: [%s, %s, %s]" % tuple(repr(float(v)) for v in origin),
        "negate: 0",
        "occupied_thresh: %s" % repr(OCC_THRESH),
        "free_thresh: %s" % repr(FREE_THRESH),
        "mode: trinary",
    ]
    return ("\n".join(lines) + "\n").encode()


def pgm_bytes(img):
    h, w = img.shape
    return b"P5\n%d %d\n255\n" % (w, h) + img.astype(np.uint8).tobytes()


def png_bytes(arr, mode):
    buf = io.BytesIO()
    Image.fromarray(arr, mode).save(buf, format="PNG", optimize=False)
    return buf.getvalue()


def check_test_maps(results):
    """Assertions on the designed properties of the test maps."""
    r = results["test/empty_room"]
    assert r["n_free"] == 96 and r["n_comp"] == 1, r["n_free"]

    r = results["test/u_trap"]
    f = r["free"]
    assert r["n_comp"] == 1
    ok_f, fwd = greedy_pass(f, U_TRAP_START, U_TRAP_GOAL)
    ok_r, rev = greedy_pass(f, U_TRAP_GOAL, U_TRAP_START, stop=set(fwd))
    assert not ok_f and not ok_r, (ok_f, fwd, ok_r, rev)
    assert not set(fwd) & set(rev)
    assert r["labels"][U_TRAP_START[1], U_TRAP_START[0]] == \
        r["labels"][U_TRAP_GOAL[1], U_TRAP_GOAL[0]]
    results["test/u_trap"]["passes"] = (fwd, rev)

    r = results["test/corridor_1tile"]
    f = r["free"]
    assert r["n_comp"] == 1
    for i, j in CORRIDOR_TILES:
        n4 = sum(bool(f[j + dj, i + di]) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)))
        assert n4 == 2, (i, j, n4)

    r = results["test/diagonal_gap"]
    assert r["n_comp"] == 2 and sorted(r["sizes"]) == [30, 40], r["sizes"]
    _, sizes8 = components(r["free"], diagonal=True)
    assert len(sizes8) == 2

    r = results["test/two_rooms_closed"]
    assert r["n_comp"] == 2 and sorted(r["sizes"]) == [48, 80]

    ref = t_colour_room()
    for name in ("test/rgb_room", "test/grey_alpha_room"):
        assert np.array_equal(results[name]["free"], ref), name


def build(root):
    """Return ({relative path: bytes}, {map name: analysis}, {name: description})."""
    files = {}
    results = {}
    desc = {}
    # benchmark maps
    for name, fn in BENCHMARKS:
        plan, what = fn()
        img = plan.image()
        files["maps/%s.pgm" % name] = pgm_bytes(img)
        files["maps/%s.yaml" % name] = yaml_text(
            "%s.pgm" % name, comment="generated by scripts/make_maps.py: " + name)
        r = analyse(img)
        r["px"] = img.shape[::-1]
        results[name] = r
        desc[name] = what
    # test maps
    for name, fn in TEST_MAPS:
        g, what = fn()
        img = tiles_to_image(g)
        files["maps/test/%s.pgm" % name] = pgm_bytes(img)
        files["maps/test/%s.yaml" % name] = yaml_text(
            "%s.pgm" % name, comment="generated by scripts/make_maps.py: " + name)
        r = analyse(img)
        r["px"] = img.shape[::-1]
        results["test/" + name] = r
        desc["test/" + name] = what
    rgb = colour_room_rgb()
    files["maps/test/rgb_room.png"] = png_bytes(rgb, "RGB")
    files["maps/test/rgb_room.yaml"] = yaml_text(
        "rgb_room.png", comment="generated by scripts/make_maps.py: rgb_room (8-bit RGB PNG)")
    r = analyse(pixel_values(rgb))
    r["px"] = rgb.shape[1::-1]
    results["test/rgb_room"] = r
    desc["test/rgb_room"] = "14 x 10 room as 8-bit RGB: dark red walls, pure red, " \
                            "pure blue and green furniture, a pink rug (free)"
    la = colour_room_grey_alpha()
    files["maps/test/grey_alpha_room.png"] = png_bytes(la, "LA")
    files["maps/test/grey_alpha_room.yaml"] = yaml_text(
        "grey_alpha_room.png",
        comment="generated by scripts/make_maps.py: grey_alpha_room (8-bit grey + alpha PNG)")
    r = analyse(pixel_values(la))
    r["px"] = la.shape[1::-1]
    results["test/grey_alpha_room"] = r
    desc["test/grey_alpha_room"] = "the rgb_room as grey + alpha (grey = mean of the " \
                                   "RGB channels, alpha 255)"
    # bad-input fixtures
    small = tiles_to_image(t_empty_room()[0])
    files["test/data/valid_small.pgm"] = pgm_bytes(small)
    files["test/data/valid_small.yaml"] = yaml_text(
        "valid_small.pgm", comment="generated by scripts/make_maps.py: a valid control map")
    files["test/data/malformed.yaml"] = (
        b"# generated by scripts/make_maps.py: invalid YAML (unclosed flow sequence)\n"
        b"image: valid_small.pgm\n"
        b"resolution: 0.02\n"
        b"origin: [0.0, 0.0, 0.0\n"
        b"negate: 0\n"
        b"occupied_thresh: 0.65\n"
        b"free_thresh: 0.196\n")
    files["test/data/missing_image.yaml"] = yaml_text(
        "does_not_exist.pgm",
        comment="generated by scripts/make_maps.py: valid YAML, the image does not exist")
    files["test/data/not_an_image.png"] = (
        b"This is a text file named .png, not an image.\n"
        b"A map loader must reject it with a clear error.\n")
    files["test/data/not_an_image.yaml"] = yaml_text(
        "not_an_image.png",
        comment="generated by scripts/make_maps.py: the image is a text file")
    files["test/data/missing_key.yaml"] = b"".join(
        line + b"\n" for line in yaml_text(
            "valid_small.pgm",
            comment="generated by scripts/make_maps.py: no resolution key").splitlines()
        if not line.startswith(b"resolution"))
    check_test_maps(results)
    for name, _ in BENCHMARKS:
        r = results[name]
        unreachable = r["n_free"] - r["largest"]
        pocket = max([s for s in r["sizes"] if s != r["largest"]] or [0])
        assert BENCH_MIN_FREE <= r["n_free"] <= BENCH_MAX_FREE, (name, r["n_free"])
        assert unreachable <= BENCH_MAX_UNREACHABLE, (name, unreachable)
        assert pocket <= BENCH_MAX_POCKET, (name, pocket)
        assert 55 <= r["cols"] <= 65 and 55 <= r["rows"] <= 65, name
        thin = int(thin_tiles(r["free"]).sum())
        assert thin <= BENCH_MAX_THIN, (name, thin)
        r["thin"] = thin
    files["maps/README.md"] = readme(results, desc).encode()
    return files, results, desc


def fmt_start(r):
    if r["start"] is None:
        return "-", "-"
    return "[%d, %d]" % r["start"], "(%.2f, %.2f)" % r["start_m"]


def summary_rows(results):
    rows = []
    for name, r in results.items():
        st, sm = fmt_start(r)
        rows.append((name, "%dx%d" % tuple(r["px"]), "%dx%d" % (r["cols"], r["rows"]),
                     r["n_free"], r["n_comp"], r["largest"], st, sm))
    return rows


def readme(results, desc):
    out = []
    w = out.append
    w("# Maps")
    w("")
    w("Every file in this folder, in `maps/test/` and in `test/data/` is generated by")
    w("`scripts/make_maps.py` (deterministic: fixed seeds, Pillow drawing, no network).")
    w("Regenerate with `scripts/make_maps.py`; `scripts/make_maps.py --check` exits 1 when")
    w("the files on disk differ from what the script makes. Do not edit them by hand.")
    w("")
    w("## Format and tiling")
    w("")
    w("ROS map_server format: a YAML (`image`, `resolution`, `origin: [x, y, 0.0]`,")
    w("`negate: 0`, `occupied_thresh: 0.65`, `free_thresh: 0.196`, `mode: trinary`) and an")
    w("8-bit image, binary PGM (P5) unless said otherwise. Free is 254, obstacle 0; image")
    w("row 0 is north (largest y). All maps: resolution 0.02 m/px, origin [0, 0, 0].")
    w("")
    w("Tiles are 0.2 m (2 x the default robot radius 0.1 m), so 10 x 10 pixels. Tile")
    w("(i, j) covers x in [i*0.2, (i+1)*0.2), y in [j*0.2, (j+1)*0.2); j = 0 is the")
    w("southern row. A pixel is free iff (255 - v)/255 < free_thresh, v the mean of the")
    w("colour channels; a tile is free iff every pixel whose centre lies in it is free;")
    w("cols = ceil(width_px * res / 0.2), rows likewise, and tiles reaching past the")
    odd = [n for n, _ in BENCHMARKS
           if results[n]["px"][0] % PX_PER_TILE or results[n]["px"][1] % PX_PER_TILE]
    w("image are obstacles (%s have a side that is not a multiple of 10 px, so" % ", ".join(odd))
    w("their last column or row of tiles is such a tile).")
    w("")
    w("Default start: the tile of the largest 4-connected free component nearest the")
    w("grid centre (cols/2, rows/2), Euclidean on tile centres (i+0.5, j+0.5), ties by the")
    w("smallest row j, then the smallest column i. Shown as tile [i, j] and as the tile")
    w("centre in metres.")
    w("")
    w("## Table")
    w("")
    w("| file | pixels | tiles (cols x rows) | what it is | free tiles | components (largest) | default start [i, j] | start (m) |")
    w("|---|---|---|---|---|---|---|---|")
    for name, r in results.items():
        st, sm = fmt_start(r)
        if name.startswith("test/"):
            fname = "test/%s.%s" % (name[5:], "png" if name[5:] in ("rgb_room", "grey_alpha_room") else "pgm")
        else:
            fname = name + ".pgm"
        w("| `%s` (+ .yaml) | %d x %d | %d x %d | %s | %d | %d (%d) | %s | %s |" % (
            fname, r["px"][0], r["px"][1], r["cols"], r["rows"], desc[name], r["n_free"],
            r["n_comp"], r["largest"], st, sm))
    w("")
    w("## Benchmark maps (map1 ... map8)")
    w("")
    w("In the spirit of the eight maps of Khan et al. 2017, whose figures are not in the")
    w("text (see the project's paper notes): maps 1-3 rooms with scattered obstacles, 4-5")
    w("complex corridor environments, 6-7 indoor layouts chosen here, 8 a less structured")
    w("environment. Each is 55-65 tiles a side with 2,500-3,500 free tiles; the script")
    w("asserts that, and that at most %d free tiles (in pockets of at most %d tiles) lie" % (
        BENCH_MAX_UNREACHABLE, BENCH_MAX_POCKET))
    w("outside the largest 4-connected component. Obstacles and walls sit at arbitrary")
    w("pixel positions, not on the 10-px tile grid; doorways and passages are at least")
    w("%d px (3.2 tiles) wide, randomly placed obstacles keep at least %d px from each" % (
        DOOR_MIN, CLEARANCE))
    w("other and from the walls, outer walls are at least 13 px thick. The script also")
    w("asserts that every free tile of the largest component lies in a 2 x 2 block of")
    w("free tiles (no passage is a single tile wide), except at most %d tiles in" % BENCH_MAX_THIN)
    w("dead-end nooks.")
    w("")
    w("- map1: one large room, furniture against the walls and scattered tables,")
    w("  round tables, stools and cabinets (some rotated).")
    w("- map2: two rooms joined by two doorways in the partition wall.")
    w("- map3: four rooms (two in the north, a large southern room, a store room).")
    w("- map4: complex corridors, a maze-like office: a random spanning tree over a")
    w("  lattice of corridor cells, thin walls (7-10 px), some extra openings, three")
    w("  rooms entered by doors; many dead ends.")
    w("- map5: complex corridors, an office floor: corridors between offices on an")
    w("  irregular lattice, walls 7-10 px, most openings are doors, three closed cores,")
    w("  dead ends.")
    w("- map6 (chosen here): a multi-room apartment: hallway, living room, kitchen, two")
    w("  bedrooms, bathroom, doorways 42-88 px, furniture against the walls.")
    w("- map7 (chosen here): a hall with a jittered grid of round and square pillars,")
    w("  L-shaped counters and crates, an office room in the NE corner.")
    w("- map8: less structured, cave-like: a smooth irregular outer boundary with")
    w("  peninsulas, organic blobs and small rocks.")
    w("")
    w("## Test maps (maps/test/)")
    w("")
    w("Aligned to the tile grid: every tile is 10 x 10 pixels of one value.")
    w("")
    w("- `empty_room`: 12 x 8 free tiles inside a 1-tile wall (14 x 10 tile image).")
    w("- `u_trap`: a 20 x 16 room with two U obstacles back to back. U1 (base column")
    w("  i = 8, arms rows j = 5 and 11 from i = 4 to 8) is open to the west; U2 (base")
    w("  i = 13, arms j = 5 and 11 from i = 13 to 17) is open to the east.")
    fwd, rev = results["test/u_trap"]["passes"]
    w("  **Start tile [%d, %d], goal tile [%d, %d]** (column i, row j, row 0 = south)." % (
        U_TRAP_START + U_TRAP_GOAL))
    w("  The greedy forward pass (8-neighbour, smallest Euclidean distance to the goal,")
    w("  no corner cutting) goes %s and is stuck against U1's base;" % (
        " -> ".join("[%d, %d]" % t for t in fwd)))
    w("  the greedy reverse pass from the goal goes %s and is stuck" % (
        " -> ".join("[%d, %d]" % t for t in rev)))
    w("  against U2's base without meeting the forward pass, so TWPS must fall back to")
    w("  breadth-first search. Both tiles are in the one component (a path exists).")
    w("- `corridor_1tile`: room A (tiles i 1-6, j 1-7) and room B (i 16-22, j 5-12)")
    w("  joined by a corridor exactly one tile wide: [7..11, 3], [11, 4..9],")
    w("  [12..15, 9] (15 tiles, two bends).")
    w("- `diagonal_gap`: the SW region (i 1-6, j 1-5, 30 tiles) and the NE region")
    w("  (i 7-14, j 6-10, 40 tiles) touch only at the corner between tiles [6, 5] and")
    w("  [7, 6]: two components with 4-connected moves and with 8-connected moves that")
    w("  do not cut a blocked corner. E.g. no path from [3, 3] to [11, 8].")
    w("- `two_rooms_closed`: room A (i 1-10, j 1-8, 80 tiles) and room B (i 12-17,")
    w("  j 1-8, 48 tiles) with a solid wall (i = 11) between: B is unreachable from A.")
    w("- `rgb_room.png`: 16 x 12 tiles, 8-bit RGB. Walls dark red %s; furniture pure" % (RGB_WALL,))
    w("  red %s (tiles i 4-5, j 3-4), pure blue %s (i 10-12, j 7-8), green %s" % (
        RGB_RED, RGB_BLUE, RGB_GREEN))
    w("  (tile [8, 5]); a pink rug %s (i 2-7, j 6-9) that is free; free white." % (RGB_RUG,))
    w("  Averaging the three channels makes the walls and furniture occupied (mean <= 85,")
    w("  occ >= 0.667 > 0.65) and the rug free (mean 220, occ 0.137 < 0.196). Any other")
    w("  reading gives other tiles: the first or the largest channel frees the red block,")
    w("  the last channel (BGR mix-up) frees the blue block, luminance (0.299 R + 0.587 G")
    w("  + 0.114 B = 193) or the smallest channel blocks the rug.")
    w("  Expected tiles: %d free, one component." % results["test/rgb_room"]["n_free"])
    w("- `grey_alpha_room.png`: the same room as 8-bit grey + alpha, grey = the rounded")
    w("  mean of the RGB colours, alpha 255 everywhere; same tile grid as rgb_room.")
    w("  Note: ROS 1 map_server in trinary mode averages the alpha channel in with the")
    w("  colour (its own comment says so); this project, like shared/tools/validate_run.py,")
    w("  does not. With alpha 255 that turns the walls and furniture (grey 47-85) into")
    w("  'unknown' rather than 'occupied' under map_server, but the tiles are the same")
    w("  either way, since only free pixels make free tiles.")
    w("")
    w("## Bad-input fixtures (test/data/)")
    w("")
    w("- `valid_small.yaml` + `.pgm`: a valid control map (the empty_room image).")
    w("- `malformed.yaml`: invalid YAML syntax (an unclosed `[` in `origin`).")
    w("- `missing_image.yaml`: valid YAML whose `image` (`does_not_exist.pgm`) does not exist.")
    w("- `not_an_image.yaml` + `not_an_image.png`: the .png is a text file.")
    w("- `missing_key.yaml`: valid YAML and image, no `resolution` key.")
    w("")
    return "\n".join(out)


def same_content(path, data):
    if not os.path.exists(path):
        return False
    with open(path, "rb") as f:
        disk = f.read()
    if disk == data:
        return True
    if path.endswith(".png"):
        try:
            a = Image.open(io.BytesIO(disk))
            b = Image.open(io.BytesIO(data))
            return a.mode == b.mode and np.array_equal(np.asarray(a), np.asarray(b))
        except Exception:
            return False
    return False


def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.dirname(here),
                    help="package root to write under (default: this script's package)")
    ap.add_argument("--check", action="store_true",
                    help="compare with the files on disk instead of writing")
    args = ap.parse_args(argv)
    files, results, _ = build(args.out)

    hdr = ("map", "pixels", "tiles", "free", "comps", "largest", "start tile", "start m")
    rows = summary_rows(results)
    widths = [max(len(str(x)) for x in col) for col in zip(hdr, *rows)]
    for row in [hdr] + rows:
        print("  ".join(str(x).ljust(wd) for x, wd in zip(row, widths)))

    if args.check:
        bad = [p for p, d in sorted(files.items())
               if not same_content(os.path.join(args.out, p), d)]
        for p in bad:
            print("differs or missing: %s" % p, file=sys.stderr)
        print("%d files checked, %d differ" % (len(files), len(bad)))
        return 1 if bad else 0
    for p, d in sorted(files.items()):
        full = os.path.join(args.out, p)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "wb") as f:
            f.write(d)
    print("wrote %d files under %s" % (len(files), args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
