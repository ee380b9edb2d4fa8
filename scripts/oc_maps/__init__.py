"""oc_maps: the map generator behind scripts/make_maps.py (run that script, not this package).

Modules, in the order they depend on each other:
  tiles      the map format and tiling rule; the analysis of an image into tiles
  shapes     polygons, their rasterisation, Plan (a map under construction), furniture
  formats    map_server YAML, PGM and PNG bytes; comparing a file on disk
  maze       maze-like offices (maps 4 and 5)
  maps       the eight benchmark maps
  testmaps   tile-aligned test maps (maps/test/) and the loader's bad-input fixtures
  checks     the acceptance limits and designed properties checked before writing
  readme     maps/README.md from the template maps_readme.md.in
  generate   every file in memory; writing them, or listing the stale ones
"""
