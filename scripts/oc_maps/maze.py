"""Maze-like offices (maps 4 and 5): a lattice of corridor cells, a random spanning tree
of open walls, extra openings, rooms of merged cells entered by doors, and solid blocks."""

from .shapes import DOOR_MIN, Plan, mk_round_table, mk_table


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

