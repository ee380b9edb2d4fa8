"""Every generated file, built in memory and checked; then written, or compared with the
files under a package root (scripts/make_maps.py --check)."""

import os

from .checks import check_benchmark, check_test_maps
from .formats import GENERATED_BY, pgm_bytes, png_bytes, same_content, yaml_text
from .maps import BENCHMARKS
from .readme import readme
from .testmaps import (GREY_ALPHA_ROOM_DESC, RGB_ROOM_DESC, TEST_MAPS, bad_input_files,
                       colour_room_grey_alpha, colour_room_rgb, tiles_to_image)
from .tiles import analyse, fmt_start, pixel_values


class Output:
    """The files being generated and the analysis and description of each map."""

    def __init__(self):
        self.files = {}      # path relative to the package root -> bytes
        self.results = {}    # map name ("mapN", "test/NAME") -> analyse() + "px"
        self.desc = {}       # map name -> one line for the README table

    def add_map(self, name, image_path, data, values, comment, what):
        """A map: its image file (data), its YAML beside it, and the analysis of its
        pixel values [row, col]."""
        self.files[image_path] = data
        self.files[os.path.splitext(image_path)[0] + ".yaml"] = yaml_text(
            os.path.basename(image_path), comment=GENERATED_BY + comment)
        r = analyse(values)
        r["px"] = values.shape[1::-1]
        self.results[name] = r
        self.desc[name] = what


def build():
    """Return ({relative path: bytes}, {map name: analysis}, {name: description}).
    Raises checks.MapCheckError when a map lacks a property it was designed to have."""
    out = Output()
    for name, fn in BENCHMARKS:
        plan, what = fn()
        img = plan.image()
        out.add_map(name, "maps/%s.pgm" % name, pgm_bytes(img), img, name, what)
    for name, fn in TEST_MAPS:
        g, what = fn()
        img = tiles_to_image(g)
        out.add_map("test/" + name, "maps/test/%s.pgm" % name, pgm_bytes(img), img, name, what)
    rgb = colour_room_rgb()
    out.add_map("test/rgb_room", "maps/test/rgb_room.png", png_bytes(rgb, "RGB"),
                pixel_values(rgb), "rgb_room (8-bit RGB PNG)", RGB_ROOM_DESC)
    la = colour_room_grey_alpha()
    out.add_map("test/grey_alpha_room", "maps/test/grey_alpha_room.png", png_bytes(la, "LA"),
                pixel_values(la), "grey_alpha_room (8-bit grey + alpha PNG)",
                GREY_ALPHA_ROOM_DESC)
    out.files.update(bad_input_files())
    check_test_maps(out.results)
    for name, _ in BENCHMARKS:
        check_benchmark(name, out.results[name])
    out.files["maps/README.md"] = readme(out.results, out.desc).encode()
    return out.files, out.results, out.desc


def summary_rows(results):
    """One row per map for the summary the script prints."""
    rows = []
    for name, r in results.items():
        st, sm = fmt_start(r)
        rows.append((name, "%dx%d" % tuple(r["px"]), "%dx%d" % (r["cols"], r["rows"]),
                     r["n_free"], r["n_comp"], r["largest"], st, sm))
    return rows


def stale_files(files, root):
    """The paths (sorted) whose file under root is missing or differs from files[path]."""
    return [p for p, d in sorted(files.items()) if not same_content(os.path.join(root, p), d)]


def write_files(files, root):
    """Write every file under root, creating folders as needed."""
    for p, d in sorted(files.items()):
        full = os.path.join(root, p)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "wb") as f:
            f.write(d)
