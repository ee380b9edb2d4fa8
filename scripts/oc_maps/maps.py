"""The eight benchmark maps, 0.02 m/pixel, 55-65 tiles of 0.2 m a side, in the spirit of
the eight maps of Khan et al. 2017 (whose figures are lost): 1-3 rooms with furniture,
4-5 complex corridors, 6 an apartment, 7 a hall with pillars and L-shaped obstacles,
8 a cave-like environment.

Each mapN() returns (Plan, description); every random choice comes from its own
random.Random with a fixed seed, so the maps are the same on every run.
"""

import math
import random

import numpy as np

from .maze import maze_office
from .shapes import (FURNITURE, Plan, blob, box, disc, lshape, mk_cabinet, mk_desk_chair,
                     mk_round_table, mk_small_round, mk_table, rect, render, union_hull)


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
    p.add(union_hull(disc(300, 200, 28),                # dining table with chairs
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

