"""The map format and the tiling rule, and the analysis of a map image into tiles.

Tiling rule (the package's and shared/tools/validate_run.py's): a pixel is free
iff (255 - v) / 255 < free_thresh, with v the mean of the colour channels (an
alpha channel is not averaged in); tile (i, j) covers x in [ox + i*s, ox + (i+1)*s),
y in [oy + j*s, oy + (j+1)*s), s = 0.2 m; it is free iff every pixel whose centre
lies in it is free; tiles reaching past the image are obstacles. Image row 0 is
north (largest y).
"""

import math
from collections import deque

import numpy as np

RES = 0.02            # [m/pixel] resolution of every map written here
TILE = 0.2            # [m] tile side = 2 x default robot radius 0.1 m
PX_PER_TILE = 10      # TILE / RES
FREE_V = 254          # pixel value of free space
OCC_V = 0             # pixel value of obstacles
FREE_THRESH = 0.196
OCC_THRESH = 0.65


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
    """True where a pixel is free under the map_server thresholds."""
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
    """Tiles, components and default start of an image of pixel values (see pixel_values)."""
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



def fmt_start(r):
    """The default start of an analysis as (tile "[i, j]", centre "(x, y)" in metres)."""
    if r["start"] is None:
        return "-", "-"
    return "[%d, %d]" % r["start"], "(%.2f, %.2f)" % r["start_m"]
