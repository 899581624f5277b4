"""The peridot Python module (python/): decks to and from Python, runs, histories and frames
as numpy arrays, errors as exceptions, and the post measurements. CTest runs it with the build
tree's package on PYTHONPATH and PERIDOT_BINARY the command-line program, whose runs the
module's must equal bit for bit."""
import os
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np

import peridot

SOURCE = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("PERIDOT_BINARY", "peridot")

# A pre-cracked plate pulled apart (tests/mpi/fragments.yaml, shorter): bonds break and the
# plate comes apart in pieces.
PLATE = {
    "discretization": {"spacing": 1.0e-3, "horizon_factor": 3.015, "jitter": 0.1, "seed": 3},
    "blocks": [{"name": "plate", "material": "m",
                "shape": {"box": {"min": [0, 0, 0], "max": [0.03, 0.02, 0.004]}}}],
    "materials": {"m": {"model": "pmb", "density": 2200, "youngs_modulus": 1.0e10,
                        "failure": {"critical_stretch": 1.5e-3}}},
    "precracks": [{"rectangle": {"corner": [0, 0.01, -1], "edge1": [0.012, 0, 0],
                                 "edge2": [0, 0, 3]}}],
    "initial_conditions": [{"block": "plate", "velocity": [0, "1.5e3*(y-0.01)", 0]}],
    "solver": {"final_time": 1.2e-5},
    "output": {"fields": {"every": 10}, "history": {"every": 5}, "fragments": {"every": 10}},
}


class PythonModule(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="peridot-python-")
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_dict_deck_runs_as_the_command_line_runs_its_yaml(self):
        deck = peridot.Deck(PLATE)
        run = peridot.run(deck, output=self.dir / "py", threads=2)
        self.assertEqual(run.status, 0)
        # The deck that ran is kept next to the output folder; the command line runs it too.
        written = self.dir / "py.yaml"
        self.assertTrue(written.exists())
        subprocess.run([BINARY, "run", str(written), "-o", str(self.dir / "cli"), "-q",
                        "--threads", "2"], check=True)
        h, c = run.history, peridot.Run(self.dir / "cli").history
        self.assertEqual(sorted(h), sorted(c))
        for k in h:
            np.testing.assert_array_equal(h[k], c[k], err_msg=k)
        self.assertGreater(h["broken_bonds"][-1], 0)
        f, g = run.frame(-1), peridot.Run(self.dir / "cli").frame(-1)
        n = run.info["nodes"]
        self.assertEqual(f["reference_position"].shape, (n, 3))
        self.assertEqual(f["displacement"].shape, (n, 3))
        self.assertEqual(f["damage"].shape, (n,))
        for k in ("displacement", "velocity", "damage", "reference_position"):
            np.testing.assert_array_equal(f[k], g[k], err_msg=k)
        self.assertEqual(f["time"], run.frames()[-1][0])
        self.assertGreater(f["damage"].max(), 0.3)

    def test_a_loaded_deck_edited_and_unedited(self):
        path = SOURCE / "tests" / "mpi" / "fragments.yaml"
        deck = peridot.Deck.load(path)
        self.assertFalse(deck.edited())
        self.assertEqual(deck["materials"]["m"]["failure"]["critical_stretch"], 1.5e-3)
        self.assertEqual(deck["initial_conditions"][0]["velocity"][1], "1.5e3*(y-0.01)")
        deck["solver"]["final_time"] = 4.0e-6
        self.assertTrue(deck.edited())
        run = peridot.run(deck, output=self.dir / "short")
        self.assertAlmostEqual(run.history["time"][-1], 4.0e-6, delta=1e-6)
        self.assertIn("final_time: 4e-06", (self.dir / "short.yaml").read_text())

    def test_bad_decks_raise_input_error_with_file_line_and_key(self):
        bad = self.dir / "bad.yaml"
        text = (SOURCE / "tests" / "mpi" / "fragments.yaml").read_text()
        bad.write_text(text.replace("youngs_modulus: 1.0e10", "youngs_modulus: -1.0e10"))
        line = next(i + 1 for i, l in enumerate(bad.read_text().splitlines())
                    if "youngs_modulus" in l)
        with self.assertRaises(peridot.InputError) as e:
            peridot.run(peridot.Deck.load(bad), output=self.dir / "never")
        self.assertIn(f"{bad}:{line}:", str(e.exception))
        self.assertIn("materials.m.youngs_modulus", str(e.exception))
        self.assertIsInstance(e.exception, ValueError)
        self.assertFalse((self.dir / "never").exists())
        deck = peridot.Deck(PLATE)
        deck["solver"] = dict(deck["solver"], final_tme=1.0)
        with self.assertRaisesRegex(peridot.InputError, "solver.final_tme.*did you mean"):
            peridot.check(deck)
        with self.assertRaises(peridot.InputError):
            peridot.Deck.load(self.dir / "missing.yaml")
        with self.assertRaises(TypeError):
            peridot.check(dict(PLATE, title={1, 2}))
        # Any text survives the round trip, also text that is YAML syntax or a number.
        odd = {"a": "{x: [y", "b": "12", "c": "true", "d": "- z", "e": "x: y"}
        (self.dir / "odd.yaml").write_text(peridot.Deck(odd).to_yaml())
        self.assertEqual(dict(peridot.Deck.load(self.dir / "odd.yaml")), odd)

    def test_post_measures_fragments_and_cracks(self):
        run = peridot.run(peridot.Deck(PLATE), output=self.dir / "frag", threads=2)
        s = peridot.post.fragments(run, min_nodes=4)
        self.assertGreaterEqual(s["fragments"], 2)
        total = run.info["nodes"] * 2200 * 1e-9
        self.assertAlmostEqual(s["fragment_mass"] + s["dust_mass"], total, delta=1e-12 * total)
        self.assertTrue(np.all(np.diff(s["mass"]) >= 0))
        c = peridot.post.cracks(run)
        self.assertEqual(len(c["seeds"]) >= 1, True)
        self.assertEqual(len(c["frames"]), len(run.frames()))
        self.assertGreater(max(len(f["tips"]) for f in c["frames"]), 0)

    def test_post_plot_is_the_command_lines(self):
        run = peridot.run(peridot.Deck(PLATE), output=self.dir / "plot", threads=2)
        png = peridot.post.plot(run, columns=["kinetic_energy,-strain_energy", "broken_bonds"],
                                output=self.dir / "py.png", csv=self.dir / "py.csv")
        self.assertEqual(Path(png).read_bytes()[:8], b"\x89PNG\r\n\x1a\n")
        subprocess.run([BINARY, "post", "plot", str(self.dir / "plot"), "--columns",
                        "kinetic_energy,-strain_energy", "--columns", "broken_bonds", "-o",
                        str(self.dir / "cli.png"), "--csv", str(self.dir / "cli.csv")],
                       check=True, capture_output=True)
        self.assertEqual((self.dir / "py.csv").read_text(), (self.dir / "cli.csv").read_text())
        rows = (self.dir / "py.csv").read_text().splitlines()
        self.assertEqual(rows[0], "run,time,kinetic_energy,-strain_energy,broken_bonds")
        h = run.history
        last = rows[-1].split(",")
        self.assertEqual(float(last[2]), h["kinetic_energy"][-1])
        self.assertEqual(float(last[3]), -h["strain_energy"][-1])
        with self.assertRaises(peridot.InputError) as e:
            peridot.post.plot(run, columns=["kinetic_enrgy"])
        self.assertIn("did you mean kinetic_energy", str(e.exception))

    def test_post_impact_is_the_command_lines(self):
        deck = {
            "discretization": {"spacing": 1.0e-3, "horizon_factor": 3.015},
            "blocks": [
                {"name": "tile", "material": "m",
                 "shape": {"box": {"min": [-0.01, -0.01, 0], "max": [0.01, 0.01, 0.004]}}},
                {"name": "rod", "material": "s", "rigid": True,
                 "shape": {"cylinder": {"base": [0, 0, 0.0075], "axis": [0, 0, 1],
                                        "radius": 0.002, "length": 0.006}}}],
            "materials": {
                "m": {"model": "pmb", "density": 2200, "youngs_modulus": 1.0e10,
                      "failure": {"critical_stretch": 1.0e-3}},
                "s": {"model": "pmb", "density": 8000, "youngs_modulus": 2.0e11}},
            "initial_conditions": [{"block": "rod", "velocity": [0, 0, -200]}],
            "contact": {"radius": 0.5e-3, "spring_constant": 1.0e10, "pairs": [["tile", "rod"]]},
            "solver": {"final_time": 4.0e-5},
            "output": {"fields": {"every": 20}, "history": {"every": 10}},
        }
        run = peridot.run(deck, output=self.dir / "impact", threads=2)
        m = peridot.post.impact(run)
        cli = subprocess.run([BINARY, "post", "impact", str(self.dir / "impact")], check=True,
                             capture_output=True, text=True).stdout
        self.assertIn(f"exit {m['exit_velocity']:.1f} m/s", cli)
        self.assertIn(f"hole radius {m['back']['hole_radius']:.4g} m", cli)
        self.assertEqual(m["exit_velocity"], -run.history["rod_com_velocity_z"][-1])
        self.assertLess(m["exit_velocity"], 200.0)  # the tile slowed the rod
        self.assertGreater(m["back"]["hole_radius"], 0.0)
        with self.assertRaises(peridot.InputError):
            peridot.post.impact(run, projectile="bullet")


if __name__ == "__main__":
    unittest.main()
