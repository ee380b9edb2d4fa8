"""maps/README.md: the template maps_readme.md.in (string.Template) filled with the
generated maps' table and the numbers the text quotes (limits, the u_trap passes,
the colours of the colour rooms)."""

import os
from string import Template

from .checks import BENCH_MAX_POCKET, BENCH_MAX_THIN, BENCH_MAX_UNREACHABLE
from .maps import BENCHMARKS
from .shapes import CLEARANCE, DOOR_MIN
from .testmaps import (RGB_BLUE, RGB_GREEN, RGB_RED, RGB_RUG, RGB_WALL, U_TRAP_GOAL,
                       U_TRAP_START)
from .tiles import PX_PER_TILE, fmt_start

TEMPLATE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "maps_readme.md.in")

# Test maps written as PNG (the others are PGM).
PNG_MAPS = ("rgb_room", "grey_alpha_room")

def table_row(name, r, what):
    """The README table's row of one map (name "mapN" or "test/NAME")."""
    st, sm = fmt_start(r)
    if name.startswith("test/"):
        fname = "test/%s.%s" % (name[5:], "png" if name[5:] in PNG_MAPS else "pgm")
    else:
        fname = name + ".pgm"
    return "| `%s` (+ .yaml) | %d x %d | %d x %d | %s | %d | %d (%d) | %s | %s |" % (
        fname, r["px"][0], r["px"][1], r["cols"], r["rows"], what, r["n_free"],
        r["n_comp"], r["largest"], st, sm)

def tiles_text(tiles):
    """Tiles [(i, j)] as "[i, j] -> [i, j] -> ..."."""
    return " -> ".join("[%d, %d]" % t for t in tiles)

def fields(results, desc):
    """The template's fields, from the analyses and descriptions of every map (the
    table lists them in the order of results)."""
    odd = [n for n, _ in BENCHMARKS
           if results[n]["px"][0] % PX_PER_TILE or results[n]["px"][1] % PX_PER_TILE]
    fwd, rev = results["test/u_trap"]["passes"]
    return {
        "table_rows": "\n".join(table_row(n, r, desc[n]) for n, r in results.items()),
        "odd_maps": ", ".join(odd),
        "bench_max_unreachable": BENCH_MAX_UNREACHABLE,
        "bench_max_pocket": BENCH_MAX_POCKET,
        "bench_max_thin": BENCH_MAX_THIN,
        "door_min": DOOR_MIN,
        "clearance": CLEARANCE,
        "u_trap_start": "[%d, %d]" % U_TRAP_START,
        "u_trap_goal": "[%d, %d]" % U_TRAP_GOAL,
        "u_trap_forward": tiles_text(fwd),
        "u_trap_reverse": tiles_text(rev),
        "rgb_wall": str(RGB_WALL),
        "rgb_red": str(RGB_RED),
        "rgb_blue": str(RGB_BLUE),
        "rgb_green": str(RGB_GREEN),
        "rgb_rug": str(RGB_RUG),
        "rgb_room_free": results["test/rgb_room"]["n_free"],
    }

def readme(results, desc, template=TEMPLATE):
    """The text of maps/README.md. A field the template names but fields() lacks raises
    KeyError, a misspelt "$" raises ValueError: the README is never written half-filled."""
    with open(template, encoding="utf-8") as f:
        return Template(f.read()).substitute(fields(results, desc))
