#!/usr/bin/env python3
"""check_claims.py --update on a small made-up repository: a page, its claims and
the docs/data table they read. Plain unittest (ctest DocsClaims.Update*)."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import check_claims  # noqa: E402

PAGE = """# A page

The ensemble jams at ρ_J = 0.811 with
2000 disks; the shift is +0.0017 on the base
and the spread 4e-9. Again: the shift is +0.0017 on the base.
"""

CLAIMS = """# made up
[docs/page.md]
jams at ρ_J = {0.811} with {2000} disks  =>  tr('ens','rho_J'), tr('ens','particles')
the shift is {+0.0017} on the base  =>  tr('ens','shift')
the shift is {+0.0017} on the base and the spread {4e-9}  =>  tr('ens','shift'), tr('ens','spread')
"""


def make_root(table):
    root = tempfile.mkdtemp(prefix="claims-")
    os.makedirs(os.path.join(root, "docs/data/ens/tables"))
    os.makedirs(os.path.join(root, "tests/report"))
    with open(os.path.join(root, "docs/page.md"), "w") as f:
        f.write(PAGE)
    with open(os.path.join(root, "tests/report/claims.txt"), "w") as f:
        f.write(CLAIMS)
    with open(os.path.join(root, "docs/data/ens/tables/transitions.csv"), "w") as f:
        f.write("rho_J,particles,shift,spread\n" + table + "\n")
    return root


def run(root, *args):
    p = subprocess.run([sys.executable, os.path.join(HERE, "check_claims.py"), root, *args],
                       capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def read(root, path):
    with open(os.path.join(root, path)) as f:
        return f.read()


class TypedLike(unittest.TestCase):
    def test_decimals_signs_and_exponents_follow_the_typed_number(self):
        t = check_claims.typed_like
        self.assertEqual(t("0.811", 0.81249), "0.812")
        self.assertEqual(t("2000", 4000.2), "4000")
        self.assertEqual(t("+0.0017", -0.00204), "−0.0020")
        self.assertEqual(t("−0.0295", 0.0011), "+0.0011")
        self.assertEqual(t("+0.0017", 0.00004), "0.0000")  # a zero has no sign
        self.assertEqual(t("0.0000", -0.0012), "−0.0012")  # unsigned, but negative now
        self.assertEqual(t("4e-9", 7.2e-8), "7e-8")
        self.assertEqual(t("1.5e5", 2.04e5), "2.0e5")


class Update(unittest.TestCase):
    def test_the_numbers_follow_the_data_in_the_page_and_the_claims(self):
        root = make_root("0.8112,4000,-0.002,7.1e-8")
        self.assertEqual(run(root)[0], 1)  # the old numbers fail the check
        code, out = run(root, "--update")
        self.assertEqual(code, 0, out)
        page = read(root, "docs/page.md")
        # The line breaks stay where they were; every occurrence is typed anew.
        self.assertIn("ρ_J = 0.811 with\n4000 disks", page)
        self.assertEqual(page.count("the shift is −0.0020 on the base"), 2)
        self.assertIn("the spread 7e-8", page)
        claims = read(root, "tests/report/claims.txt")
        self.assertIn("jams at ρ_J = {0.811} with {4000} disks  =>", claims)
        self.assertIn("the shift is {−0.0020} on the base and the spread {7e-8}  =>", claims)
        self.assertIn("4000  (tests/report/claims.txt:3)", out)
        self.assertEqual(run(root)[0], 0)
        self.assertFalse([f for f in os.listdir(os.path.join(root, "docs")) if f.endswith(".tmp")])

    def test_nothing_is_written_when_the_data_agree(self):
        root = make_root("0.8108,2000,0.0017,4.2e-9")
        before = os.stat(os.path.join(root, "docs/page.md")).st_mtime_ns
        code, out = run(root, "--update")
        self.assertEqual(code, 0, out)
        self.assertIn("0 numbers typed anew on 0 pages", out)
        self.assertEqual(os.stat(os.path.join(root, "docs/page.md")).st_mtime_ns, before)

    def test_a_reworded_page_is_left_for_a_person(self):
        root = make_root("0.8112,4000,0.0017,4.2e-9")
        with open(os.path.join(root, "docs/page.md"), "w") as f:
            f.write(PAGE.replace("jams at", "reaches jamming at"))
        code, out = run(root, "--update")
        self.assertEqual(code, 1)
        self.assertIn("claims.txt:3: not in docs/page.md", out)
        self.assertIn("1 claims left for a person", out)
        self.assertIn("{2000} disks", read(root, "tests/report/claims.txt"))

    def test_a_missing_table_is_left_for_a_person(self):
        root = make_root("0.8108,2000,0.0017,4.2e-9")
        os.remove(os.path.join(root, "docs/data/ens/tables/transitions.csv"))
        code, out = run(root, "--update")
        self.assertEqual(code, 1)
        self.assertIn("cannot compute", out)
        self.assertEqual(read(root, "docs/page.md"), PAGE)


if __name__ == "__main__":
    unittest.main()
