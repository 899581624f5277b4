"""The measurements of `peridot post`, on a Run or an output folder."""
from . import _peridot


def _folder(run):
    return str(getattr(run, "output", run))


def cracks(run, threshold=0.35, frames="all"):
    """`peridot post cracks`: per frame its branches (length, angles), tips (position, length,
    speed) and forks, the seeds and the branching events, as dicts."""
    return _peridot.cracks(_folder(run), threshold, frames)


def fragments(run, step=-1, min_nodes=1, strain_rate=0.0, fracture_energy=0.0, density=0.0):
    """`peridot post fragments`: the fields of its summary_step_N.json (the count, masses,
    diameters, the Grady-Kipp and Mott fits, and the Grady size when strain_rate,
    fracture_energy and density are given), and 'mass' and 'diameter': the counted fragments'
    as arrays, in ascending mass."""
    return _peridot.fragments(_folder(run), step, min_nodes, strain_rate, fracture_energy,
                              density)


def impact(run, projectile="rod", target="tile", axis=(0, 0, 1), threshold=0.4, circle=0.0,
           frame=-1):
    """`peridot post impact`: the projectile's initial and exit velocity along the axis, and on
    the target's front and back faces the hole's equivalent radius and the radial cracks, as
    a dict (circle 0: 1.5 x the hole radius + 4 spacings; frame -1: the last)."""
    return _peridot.impact(_folder(run), projectile, target, list(axis), threshold, circle,
                           frame)


def plot(runs, columns=None, x="time", output=None, csv=None, title=None, logy=False):
    """`peridot post plot`: history columns of one run or several (Runs or folders) against
    time, the step or another column, drawn to a PNG whose path it returns. columns: a list of
    panels, each a list or a comma-separated string of columns (patterns such as '*_energy',
    '-NAME' for the negative); None: the energies. Bad input raises peridot.InputError."""
    from . import plot as _plot

    if not isinstance(runs, (list, tuple)):
        runs = [runs]
    try:
        return _plot.plot([_folder(r) for r in runs], columns, x, output, csv, title, logy)
    except _plot.PlotError as e:
        raise _peridot.InputError(str(e)) from None
