"""Drawing: polygons in pixels, their rasterisation, and Plan, a map under construction.

A Plan holds three boolean layers [row, col]: walls, furniture and keep-out zones (where
randomly placed obstacles may not go, e.g. in front of doors). The furniture makers
f(rng, cx, cy) -> polygon are the random obstacles the benchmark maps scatter.
"""

import math

import numpy as np
from PIL import Image, ImageDraw

from .tiles import FREE_V, OCC_V

# Door and passage widths [px]; 25 px guarantees one full tile, 30 px usually two.
DOOR_MIN = 32
CLEARANCE = 32                  # gap kept between randomly placed obstacles [px]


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
    """Disc of radius r [px] centred at (cx, cy), as a regular n-gon."""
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
    return union_hull(d, rect(cx, cy, 18, 18, a))


def union_hull(p, q):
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

