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
fixed seed, drawing is done with Pillow, nothing is read from the network. The code
is the package oc_maps beside this script (its __init__.py lists the modules); the
text of maps/README.md is oc_maps/maps_readme.md.in.

The tiling rule (the package's and shared/tools/validate_run.py's) is written out in
oc_maps/tiles.py.

Usage:
  scripts/make_maps.py            generate and write every file, print a summary
  scripts/make_maps.py --check    generate in memory, compare with the files on
                                  disk (PNG by pixels, the rest by bytes), exit 1
                                  when anything differs or is missing
  scripts/make_maps.py --out DIR  write under DIR instead of the package root

Exit status 2 (nothing written) when a generated map fails one of the checks of
oc_maps/checks.py (a benchmark map's limits, a test map's designed properties).
"""

import argparse
import os
import sys

from oc_maps.checks import MapCheckError
from oc_maps.generate import build, stale_files, summary_rows, write_files

def main(argv=None):
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.dirname(here),
                    help="package root to write under (default: this script's package)")
    ap.add_argument("--check", action="store_true",
                    help="compare with the files on disk instead of writing")
    args = ap.parse_args(argv)
    try:
        files, results, _ = build()
    except MapCheckError as e:
        print("make_maps.py: a generated map fails its check: %s" % e, file=sys.stderr)
        return 2

    hdr = ("map", "pixels", "tiles", "free", "comps", "largest", "start tile", "start m")
    rows = summary_rows(results)
    widths = [max(len(str(x)) for x in col) for col in zip(hdr, *rows)]
    for row in [hdr] + rows:
        print("  ".join(str(x).ljust(wd) for x, wd in zip(row, widths)))

    if args.check:
        bad = stale_files(files, args.out)
        for p in bad:
            print("differs or missing: %s" % p, file=sys.stderr)
        print("%d files checked, %d differ" % (len(files), len(bad)))
        return 1 if bad else 0
    write_files(files, args.out)
    print("wrote %d files under %s" % (len(files), args.out))
    return 0

if __name__ == "__main__":
    sys.exit(main())
