#!/usr/bin/python3
"""scripts/check.sh, the static checks .ci/run makes first, on a copy of the source tree: it passes on the tree
as committed and fails, naming the file, on a C++ file that is not formatted and on a stale generated map.
Runs without a roscore (rosunit writes the JUnit file catkin reads)."""

import os
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
# What check.sh reads: the sources it formats, the generator and its outputs, the size limit's src/.
COPIED = [".clang-format", "scripts", "include", "src", "test", "maps"]


class CheckScript(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="oc_check_")
        cls.tree = os.path.join(cls.tmp, "tree")
        os.mkdir(cls.tree)
        for name in COPIED:
            src = os.path.join(ROOT, name)
            dst = os.path.join(cls.tree, name)
            if os.path.isdir(src):
                # No build trees or caches: only what a checkout holds (the copy is not a git tree, so
                # check.sh lists the C++ files with find).
                shutil.copytree(src, dst, ignore=shutil.ignore_patterns(".build", "__pycache__", "*.pyc"))
            else:
                shutil.copy2(src, dst)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_check(self):
        p = subprocess.run(["bash", os.path.join(self.tree, "scripts", "check.sh")], cwd=self.tree,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=600)
        return p.returncode, p.stdout

    def test_1_committed_tree_passes(self):
        rc, out = self.run_check()
        self.assertEqual(rc, 0, out)
        self.assertEqual(out.strip().splitlines()[-1], "3 passed, 0 failed", out)

    def test_2_unformatted_file_and_stale_map_fail_by_name(self):
        cpp = os.path.join(self.tree, "src", "core", "limits.cpp")
        pgm = os.path.join(self.tree, "maps", "map3.pgm")
        keep_cpp = open(cpp).read()
        keep_pgm = open(pgm, "rb").read()
        try:
            with open(cpp, "a") as f:
                f.write("namespace online_coverage { int   badlyFormatted( ) {return 1;} }\n")
            data = bytearray(keep_pgm)
            data[-1] ^= 0xFF
            with open(pgm, "wb") as f:
                f.write(bytes(data))
            rc, out = self.run_check()
        finally:
            with open(cpp, "w") as f:
                f.write(keep_cpp)
            with open(pgm, "wb") as f:
                f.write(keep_pgm)
        self.assertNotEqual(rc, 0, out)
        self.assertIn("[FAIL] format", out)
        self.assertIn("src/core/limits.cpp", out)
        self.assertIn("[FAIL] maps", out)
        self.assertIn("maps/map3.pgm", out)
        self.assertIn("[ OK ] sizes", out)
        self.assertEqual(out.strip().splitlines()[-1], "1 passed, 2 failed", out)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("online_coverage", "check_sh", CheckScript)
