#!/usr/bin/python3
"""Plot of bench/limits/scaling.csv: time per explicit PMB step and bond-update rate against
the number of bonds. Usage: scaling_plot.py scaling.csv out.png"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

data = np.atleast_1d(np.genfromtxt(sys.argv[1], delimiter=",", names=True))
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for t in sorted(set(data["threads"].astype(int))):
    d = data[data["threads"] == t]
    a.loglog(d["bonds"], d["ms_per_step"], "o-", label=f"{t} thread{'s' if t > 1 else ''}")
    b.semilogx(d["bonds"], d["bond_updates_per_s"] / 1e6, "o-", label=f"{t} thread{'s' if t > 1 else ''}")
d = data[data["threads"] == data["threads"].min()]
ref = d["ms_per_step"][0] * d["bonds"] / d["bonds"][0]
a.loglog(d["bonds"], ref, "k:", label="linear from the smallest")
a.set_xlabel("directed bonds")
a.set_ylabel("ms per explicit step")
a.grid(True, which="both", alpha=0.3)
a.legend()
b.set_xlabel("directed bonds")
b.set_ylabel("bond updates per second (millions)")
b.set_ylim(bottom=0)
b.grid(True, which="both", alpha=0.3)
b.legend()
fig.suptitle("PMB explicit step (bench_pmb explicit_step), simple-cubic cube, horizon 3.015 dx")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
