"""What the generator checks before it writes anything: the acceptance limits of the
benchmark maps and the designed properties of the test maps (the u_trap map is checked
with the greedy passes of TWPS, paper-notes.md). A failed check raises MapCheckError
naming the map and the value."""

import math

import numpy as np

from .testmaps import CORRIDOR_TILES, U_TRAP_GOAL, U_TRAP_START, t_colour_room
from .tiles import components, thin_tiles


# Benchmark acceptance limits, checked for every generated benchmark map.
BENCH_MIN_FREE = 2500
BENCH_MAX_FREE = 3500
BENCH_MAX_UNREACHABLE = 12      # free tiles outside the largest component
BENCH_MAX_POCKET = 4            # size of the largest such pocket
BENCH_MAX_THIN = 12             # free tiles in no 2 x 2 free block (dead-end nooks)


class MapCheckError(Exception):
    """A generated map lacks a property it was designed to have."""


def require(ok, what):
    """Raise MapCheckError(what) unless ok."""
    if not ok:
        raise MapCheckError(what)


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



def check_test_maps(results):
    """Check the designed properties of the test maps; stores the u_trap passes in
    results["test/u_trap"]["passes"] (the README shows them)."""
    r = results["test/empty_room"]
    require(r["n_free"] == 96 and r["n_comp"] == 1,
            "empty_room: %d free tiles in %d components, not 96 in 1" % (r["n_free"], r["n_comp"]))

    r = results["test/u_trap"]
    f = r["free"]
    require(r["n_comp"] == 1, "u_trap: %d components, not 1" % r["n_comp"])
    ok_f, fwd = greedy_pass(f, U_TRAP_START, U_TRAP_GOAL)
    ok_r, rev = greedy_pass(f, U_TRAP_GOAL, U_TRAP_START, stop=set(fwd))
    require(not ok_f and not ok_r, "u_trap: a greedy pass arrives (forward %s %s, reverse %s %s)"
            % (ok_f, fwd, ok_r, rev))
    require(not set(fwd) & set(rev), "u_trap: the greedy passes meet at %s" % (set(fwd) & set(rev)))
    require(r["labels"][U_TRAP_START[1], U_TRAP_START[0]] ==
            r["labels"][U_TRAP_GOAL[1], U_TRAP_GOAL[0]], "u_trap: start and goal not connected")
    results["test/u_trap"]["passes"] = (fwd, rev)

    r = results["test/corridor_1tile"]
    f = r["free"]
    require(r["n_comp"] == 1, "corridor_1tile: %d components, not 1" % r["n_comp"])
    for i, j in CORRIDOR_TILES:
        n4 = sum(bool(f[j + dj, i + di]) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)))
        require(n4 == 2, "corridor_1tile: tile [%d, %d] has %d free 4-neighbours, not 2" % (i, j, n4))

    r = results["test/diagonal_gap"]
    require(r["n_comp"] == 2 and sorted(r["sizes"]) == [30, 40],
            "diagonal_gap: component sizes %s, not [30, 40]" % sorted(r["sizes"]))
    _, sizes8 = components(r["free"], diagonal=True)
    require(len(sizes8) == 2, "diagonal_gap: %d 8-connected components, not 2" % len(sizes8))

    r = results["test/two_rooms_closed"]
    require(r["n_comp"] == 2 and sorted(r["sizes"]) == [48, 80],
            "two_rooms_closed: component sizes %s, not [48, 80]" % sorted(r["sizes"]))

    ref = t_colour_room()
    for name in ("test/rgb_room", "test/grey_alpha_room"):
        require(np.array_equal(results[name]["free"], ref),
                "%s: its free tiles are not those of the colour room's tile grid" % name[5:])


def check_benchmark(name, r):
    """Check one benchmark map's analysis against the acceptance limits; stores its
    count of thin tiles in r["thin"]."""
    unreachable = r["n_free"] - r["largest"]
    pocket = max([s for s in r["sizes"] if s != r["largest"]] or [0])
    require(BENCH_MIN_FREE <= r["n_free"] <= BENCH_MAX_FREE, "%s: %d free tiles, not %d-%d" % (
        name, r["n_free"], BENCH_MIN_FREE, BENCH_MAX_FREE))
    require(unreachable <= BENCH_MAX_UNREACHABLE, "%s: %d free tiles outside the largest "
            "component, more than %d" % (name, unreachable, BENCH_MAX_UNREACHABLE))
    require(pocket <= BENCH_MAX_POCKET, "%s: a pocket of %d free tiles, more than %d" % (
        name, pocket, BENCH_MAX_POCKET))
    require(55 <= r["cols"] <= 65 and 55 <= r["rows"] <= 65,
            "%s: %d x %d tiles, not 55-65 a side" % (name, r["cols"], r["rows"]))
    thin = int(thin_tiles(r["free"]).sum())
    require(thin <= BENCH_MAX_THIN, "%s: %d free tiles in no 2 x 2 free block, more than %d" % (
        name, thin, BENCH_MAX_THIN))
    r["thin"] = thin
