#!/usr/bin/python3
"""scripts/make_maps.py and its package scripts/oc_maps: shapes rasterise to the pixels
they describe, the tiling rule, the checks reject a map that lacks its designed
property, the README template fills, and --check exits 1 naming a stale file (0 on a
fresh copy). Runs with Debian's python3, without a roscore (rosunit writes the JUnit
file catkin reads)."""

import importlib.util
import io
import os
import shutil
import string
import subprocess
import sys
import tempfile
import unittest
import unittest.mock

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "scripts")
SCRIPT = os.path.join(SCRIPTS, "make_maps.py")
sys.path.insert(0, SCRIPTS)

from oc_maps import checks, generate, readme, shapes, testmaps, tiles  # noqa: E402


def load_entry_point():
    spec = importlib.util.spec_from_file_location("make_maps", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_script(*args):
    p = subprocess.run(["/usr/bin/python3", SCRIPT] + list(args), capture_output=True,
                       text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


class Shapes(unittest.TestCase):
    def test_a_box_covers_exactly_its_pixels(self):
        p = shapes.Plan(20, 12)
        p.add(shapes.box(3, 2, 9, 7))
        expected = np.zeros((12, 20), dtype=bool)
        expected[2:7, 3:9] = True
        np.testing.assert_array_equal(p.furn, expected)
        self.assertFalse(p.walls.any())
        img = p.image()
        self.assertEqual(int((img == tiles.OCC_V).sum()), 30)
        self.assertEqual(int((img == tiles.FREE_V).sum()), 20 * 12 - 30)

    def test_a_disc_is_round_and_centred(self):
        x0, y0, m = shapes.render(shapes.disc(50.0, 40.0, 10.0))
        self.assertEqual((x0, y0), (40, 30))
        area = int(m.sum())
        self.assertLess(abs(area - np.pi * 100), 0.1 * np.pi * 100, area)
        ys, xs = np.nonzero(m)
        self.assertEqual((xs.min() + x0, xs.max() + x0), (40, 60))   # x 50 - 10 .. 50 + 10
        self.assertEqual((ys.min() + y0, ys.max() + y0), (30, 50))
        self.assertTrue(m[10, 10])                                   # the centre (50, 40)
        self.assertFalse(m[0, 0] or m[0, 20] or m[20, 0] or m[20, 20])   # the corners

    def test_a_rect_turned_a_quarter_swaps_its_sides(self):
        _, _, flat = shapes.render(shapes.rect(30, 30, 20, 8))
        _, _, turned = shapes.render(shapes.rect(30, 30, 20, 8, 90.0))
        self.assertEqual(flat.shape[::-1], turned.shape)
        self.assertEqual(int(flat.sum()), int(turned.sum()))

    def test_shapes_are_clipped_to_the_image(self):
        p = shapes.Plan(10, 10)
        p.add(shapes.box(-5, -5, 3, 4))
        self.assertEqual(int(p.furn.sum()), 12)
        p.add(shapes.box(20, 20, 30, 30))       # wholly outside: nothing drawn
        self.assertEqual(int(p.furn.sum()), 12)

    def test_dilate_is_the_chebyshev_neighbourhood(self):
        m = np.zeros((9, 11), dtype=bool)
        m[4, 5] = True
        m[0, 10] = True
        d = shapes.dilate(m, 2)
        expected = np.zeros_like(m)
        expected[2:7, 3:8] = True
        expected[0:3, 8:11] = True
        np.testing.assert_array_equal(d, expected)

    def test_fits_keeps_the_clearance(self):
        p = shapes.Plan(100, 60)
        p.add(shapes.box(10, 10, 20, 20))
        self.assertFalse(p.fits(shapes.box(25, 10, 35, 20), clearance=8))   # 5 px away
        self.assertTrue(p.fits(shapes.box(30, 10, 40, 20), clearance=8))    # 10 px away
        self.assertFalse(p.fits(shapes.box(95, 10, 105, 20), clearance=0))  # past the edge


class Tiling(unittest.TestCase):
    def test_a_tile_grid_survives_the_round_trip_through_pixels(self):
        g = testmaps.grid(5, 4)
        testmaps.fill(g, 1, 3, 1, 2)
        g[1, 2] = False
        img = testmaps.tiles_to_image(g)
        self.assertEqual(img.shape, (40, 50))
        self.assertEqual(img[0, 0], tiles.OCC_V)
        self.assertEqual(img[39 - 10, 10], tiles.FREE_V)   # tile [1, 1], row 0 = north
        r = tiles.analyse(img)
        np.testing.assert_array_equal(r["free"], g)
        self.assertEqual((r["cols"], r["rows"], r["n_free"], r["n_comp"]), (5, 4, 5, 1))

    def test_one_dark_pixel_blocks_its_tile_and_partial_tiles_are_obstacles(self):
        img = np.full((25, 25), tiles.FREE_V, dtype=np.uint8)   # 2.5 x 2.5 tiles
        img[24, 0] = 200   # (255 - 200) / 255 = 0.216 >= free_thresh: not free
        free = tiles.analyse(img)["free"]
        self.assertEqual(free.shape, (3, 3))
        expected = np.zeros((3, 3), dtype=bool)
        expected[0:2, 0:2] = True
        expected[0, 0] = False     # tile [0, 0] (south-west) holds the dark pixel
        np.testing.assert_array_equal(free, expected)

    def test_the_colour_channels_are_averaged_and_alpha_is_not(self):
        rgba = np.zeros((1, 2, 4), dtype=np.uint8)
        rgba[0, 0] = (255, 0, 0, 255)
        rgba[0, 1] = (90, 90, 90, 0)
        np.testing.assert_array_equal(tiles.pixel_values(rgba), [[85.0, 90.0]])

    def test_the_default_start_is_nearest_the_centre_of_the_largest_component(self):
        g = testmaps.grid(9, 3)
        testmaps.fill(g, 0, 1, 0, 2)    # 6 tiles in the west
        testmaps.fill(g, 5, 8, 0, 2)    # 12 tiles in the east: the largest
        self.assertEqual(tiles.default_start(g), (5, 1))


class Checks(unittest.TestCase):
    def results_of_the_test_maps(self):
        out = {}
        for name, fn in testmaps.TEST_MAPS:
            out["test/" + name] = tiles.analyse(testmaps.tiles_to_image(fn()[0]))
        for name, arr in (("rgb_room", testmaps.colour_room_rgb()),
                          ("grey_alpha_room", testmaps.colour_room_grey_alpha())):
            out["test/" + name] = tiles.analyse(tiles.pixel_values(arr))
        return out

    def test_the_test_maps_have_their_designed_properties(self):
        results = self.results_of_the_test_maps()
        checks.check_test_maps(results)
        fwd, rev = results["test/u_trap"]["passes"]
        self.assertEqual(fwd[0], testmaps.U_TRAP_START)
        self.assertEqual(rev[0], testmaps.U_TRAP_GOAL)

    def test_a_u_trap_that_a_greedy_pass_escapes_is_rejected(self):
        results = self.results_of_the_test_maps()
        g = testmaps.t_u_trap()[0]
        testmaps.fill(g, 8, 8, 5, 11)          # remove the base of U1
        testmaps.fill(g, 13, 13, 5, 11)        # and of U2
        results["test/u_trap"] = tiles.analyse(testmaps.tiles_to_image(g))
        with self.assertRaisesRegex(checks.MapCheckError, "u_trap: a greedy pass arrives"):
            checks.check_test_maps(results)

    def test_a_benchmark_map_with_too_few_free_tiles_is_rejected(self):
        g = testmaps.grid(60, 60)
        testmaps.fill(g, 1, 50, 1, 50)         # 2,500 free tiles: the lower limit
        r = tiles.analyse(testmaps.tiles_to_image(g))
        checks.check_benchmark("mapX", r)
        self.assertEqual(r["thin"], 0)
        g[1, 1:51] = False                     # 2,450
        r = tiles.analyse(testmaps.tiles_to_image(g))
        with self.assertRaisesRegex(checks.MapCheckError, "mapX: 2450 free tiles, not 2500-3500"):
            checks.check_benchmark("mapX", r)


def fake_results():
    """Analyses of small grids under the names the README lists, with known numbers."""
    results, desc = {}, {}
    names = [n for n, _ in readme.BENCHMARKS] + ["test/" + n for n, _ in testmaps.TEST_MAPS] \
        + ["test/rgb_room", "test/grey_alpha_room"]
    for k, name in enumerate(names):
        g = testmaps.grid(6 + k, 4)
        testmaps.fill(g, 1, 4 + k, 1, 2)
        r = tiles.analyse(testmaps.tiles_to_image(g))
        r["px"] = (10 * (6 + k) + (3 if name == "map2" else 0), 40)
        results[name] = r
        desc[name] = "description of %s" % name
    results["test/u_trap"]["passes"] = ([(5, 8), (6, 8)], [(16, 8), (15, 8), (14, 8)])
    return results, desc


class Readme(unittest.TestCase):
    def test_the_template_names_exactly_the_fields_filled_in(self):
        with open(readme.TEMPLATE, encoding="utf-8") as f:
            t = string.Template(f.read())
        self.assertTrue(t.is_valid())
        self.assertEqual(set(t.get_identifiers()), set(readme.fields(*fake_results())))

    def test_the_template_fills_with_the_maps_numbers(self):
        results, desc = fake_results()
        text = readme.readme(results, desc)
        self.assertNotIn("$", text)
        self.assertTrue(text.startswith("# Maps\n") and text.endswith("`resolution` key.\n"))
        self.assertIn("| `map1.pgm` (+ .yaml) | 60 x 40 | 6 x 4 | description of map1 | 8 | "
                      "1 (8) | [2, 1] | (0.50, 0.30) |", text)
        self.assertIn("| `test/rgb_room.png` (+ .yaml) |", text)
        self.assertIn("| `test/u_trap.pgm` (+ .yaml) |", text)
        rows = [line for line in text.splitlines() if line.startswith("| `")]
        self.assertEqual([r.split("`")[1] for r in rows][:2], ["map1.pgm", "map2.pgm"])
        self.assertEqual(len(rows), len(results))
        self.assertIn("image are obstacles (map2 have a side", text)
        self.assertIn("goes [5, 8] -> [6, 8] and is stuck against U1's base", text)
        self.assertIn("Expected tiles: %d free, one component." %
                      results["test/rgb_room"]["n_free"], text)

    def test_a_field_the_template_lacks_is_an_error_not_a_blank(self):
        with tempfile.NamedTemporaryFile("w", suffix=".md.in") as f:
            f.write("# Maps\n$table_rows\n$no_such_field\n")
            f.flush()
            with self.assertRaises(KeyError):
                readme.readme(*fake_results(), template=f.name)


class Check(unittest.TestCase):
    """--check against a generated copy of the package's files under a temporary root."""

    @classmethod
    def setUpClass(cls):
        cls.files = generate.build()[0]

    def setUp(self):
        self.root = tempfile.mkdtemp(prefix="test_make_maps_")
        generate.write_files(self.files, self.root)

    def tearDown(self):
        shutil.rmtree(self.root)

    def test_every_generated_file_is_the_one_in_the_package(self):
        pkg = os.path.join(HERE, "..")
        self.assertEqual(generate.stale_files(self.files, pkg), [])
        self.assertIn("maps/README.md", self.files)
        self.assertEqual(len([p for p in self.files if p.startswith("maps/map")]), 16)

    def test_check_exits_0_on_a_fresh_copy_and_1_naming_a_stale_map(self):
        rc, out, err = run_script("--check", "--out", self.root)
        self.assertEqual(rc, 0, err)
        self.assertIn("%d files checked, 0 differ" % len(self.files), out)
        path = os.path.join(self.root, "maps", "map3.pgm")
        with open(path, "r+b") as f:
            f.seek(-1000, os.SEEK_END)
            b = f.read(1)
            f.seek(-1, os.SEEK_CUR)
            f.write(bytes([b[0] ^ 0xFF]))
        rc, out, err = run_script("--check", "--out", self.root)
        self.assertEqual(rc, 1, out + err)
        self.assertEqual(err.strip().splitlines(), ["differs or missing: maps/map3.pgm"])
        self.assertIn("%d files checked, 1 differ" % len(self.files), out)

    def test_a_missing_file_and_an_edited_readme_are_stale(self):
        os.remove(os.path.join(self.root, "test", "data", "malformed.yaml"))
        with open(os.path.join(self.root, "maps", "README.md"), "ab") as f:
            f.write(b"\n")
        self.assertEqual(generate.stale_files(self.files, self.root),
                         ["maps/README.md", "test/data/malformed.yaml"])

    def test_a_png_compressed_otherwise_is_not_stale_but_other_pixels_are(self):
        path = os.path.join(self.root, "maps", "test", "rgb_room.png")
        with open(path, "rb") as f:
            im = Image.open(io.BytesIO(f.read()))
            im.load()
        im.save(path, format="PNG", compress_level=0)
        with open(path, "rb") as f:
            self.assertNotEqual(f.read(), self.files["maps/test/rgb_room.png"])
        self.assertEqual(generate.stale_files(self.files, self.root), [])
        a = np.asarray(im).copy()
        a[0, 0] = (1, 2, 3)
        Image.fromarray(a, "RGB").save(path, format="PNG")
        self.assertEqual(generate.stale_files(self.files, self.root), ["maps/test/rgb_room.png"])

    def test_a_failed_map_check_exits_2_and_writes_nothing(self):
        entry = load_entry_point()

        def failing_build():
            raise checks.MapCheckError("mapX: 12 free tiles, not 2500-3500")

        entry.build = failing_build
        out = os.path.join(self.root, "empty")
        err = io.StringIO()
        with unittest.mock.patch("sys.stderr", err), unittest.mock.patch("sys.stdout"):
            rc = entry.main(["--out", out])
        self.assertEqual(rc, 2)
        self.assertIn("mapX: 12 free tiles", err.getvalue())
        self.assertFalse(os.path.exists(out))


def suite():
    """Every test case of this file (rosunit runs one name)."""
    return unittest.TestLoader().loadTestsFromModule(sys.modules[__name__])


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("online_coverage", "make_maps", "__main__.suite")
