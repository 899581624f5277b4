"""History plots: columns of one or more runs' history.csv against time, the step or another
column (a reaction force against a displacement, a projectile's velocity against time), drawn
with matplotlib to a PNG.

This is what `peridot post plot` runs (the command line finds this file and Debian's python3);
`peridot.post.plot` is the same from Python. It needs only the standard library and matplotlib
(Debian: python3-matplotlib), not the compiled module.

  peridot post plot OUT [OUT ...] [--columns A,B --columns C ...] [--x COLUMN] [-o PNG]
                    [--csv CSV] [--title TEXT] [--logy]

- Each --columns is one panel; its comma-separated columns share the panel's axes. A column may
  be a shell-style pattern (`*_energy`, `rod_com_velocity_?`) and may start with `-` to draw its
  negative (`-rod_com_velocity_z`: the speed of a rod moving down). Without --columns: one
  panel of the energies (the columns that end in `_energy`, and `external_work`).
- Several OUT folders draw on the same panels, one line style a run; each is labelled with its
  folder's name. An OUT may also be a history CSV file.
- --x: the horizontal axis, `time` (default), `step` or any column (again with an optional `-`).
- -o: the PNG (default OUT/plot.png, OUT the first folder); --csv also writes what was drawn,
  one row a history row: run, x, then each drawn column.
- Errors (a folder without history.csv, a column that is not there, a pattern that matches
  nothing, a value that is not a number) name the file, the line or column, and what was
  expected, and exit with status 2.
"""
import argparse
import csv
import difflib
import fnmatch
import os
import sys


class PlotError(Exception):
    """Bad input to a plot: the message names the file and what was expected."""


def history_path(out):
    """The history CSV of a run's output folder (or the file itself)."""
    if os.path.isdir(out):
        path = os.path.join(out, "history.csv")
        if not os.path.isfile(path):
            raise PlotError(f"{out}: no history.csv (the deck's output.history writes it)")
        return path
    if os.path.isfile(out):
        return out
    raise PlotError(f"{out}: no such output folder or history file")


def read_history(path):
    """The history as (column names, {name: [values]}), every value checked to be a number."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0]:
        raise PlotError(f"{path}: empty; expected a header line of column names")
    names = [n.strip() for n in rows[0]]
    data = {n: [] for n in names}
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(names):
            raise PlotError(f"{path}:{line}: {len(row)} values; the header names {len(names)}")
        for n, v in zip(names, row):
            try:
                data[n].append(float(v))
            except ValueError:
                raise PlotError(f"{path}:{line}: column '{n}': '{v}' is not a number") from None
    if not data[names[0]]:
        raise PlotError(f"{path}: no rows after the header")
    return names, data


def resolve(spec, names, path):
    """The (label, column, sign) a column spec names in a history: patterns expand to every
    match, in the history's order."""
    sign, pattern = (-1.0, spec[1:]) if spec.startswith("-") else (1.0, spec)
    pattern = pattern.strip()
    if not pattern:
        raise PlotError(f"column '{spec}': empty name")
    if any(c in pattern for c in "*?["):
        hits = [n for n in names if fnmatch.fnmatchcase(n, pattern)]
        if not hits:
            raise PlotError(f"{path}: no column matches '{pattern}'")
    elif pattern in names:
        hits = [pattern]
    else:
        near = difflib.get_close_matches(pattern, names, n=3)
        hint = f"; did you mean {', '.join(near)}?" if near else f"; it has {', '.join(names)}"
        raise PlotError(f"{path}: no column '{pattern}'{hint}")
    return [(("-" if sign < 0 else "") + n, n, sign) for n in hits]


def default_panels(names):
    energies = [n for n in names if n.endswith("_energy") or n == "external_work"]
    if not energies:
        raise PlotError("the history has no energy columns; name some with --columns")
    return [energies]


def plot(outs, columns=None, x="time", output=None, csv_path=None, title=None, logy=False):
    """Draws the plot and returns the PNG's path. outs: output folders (or history files);
    columns: a list of panels, each a list (or comma-separated string) of column specs."""
    if isinstance(outs, (str, os.PathLike)):
        outs = [outs]
    outs = [os.fspath(o) for o in outs]
    if not outs:
        raise PlotError("no output folder given")
    histories = []
    for out in outs:
        path = history_path(out)
        histories.append((out, path) + read_history(path))
    if columns is None or len(columns) == 0:
        panels = default_panels(histories[0][2])
    else:
        panels = [[c for c in (p.split(",") if isinstance(p, str) else p) if c.strip()]
                  for p in columns]
        if any(not p for p in panels):
            raise PlotError("--columns: an empty list of columns")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(panels), 1, figsize=(7.5, 2.2 + 2.6 * len(panels)),
                             sharex=True, squeeze=False)
    styles = ["-", "--", ":", "-."]
    drawn = []  # (run label, x values, [(label, values)]) for --csv
    panel_values = [[] for _ in panels]  # every value drawn on each panel (--logy)
    for r, (out, path, names, data) in enumerate(histories):
        run_label = os.path.basename(os.path.normpath(out)) if os.path.isdir(out) else out
        x_hits = resolve(x, names, path)
        if len(x_hits) != 1:
            raise PlotError(f"{path}: --x '{x}' matches {len(x_hits)} columns; expected one")
        x_label, x_col, x_sign = x_hits[0]
        xs = [x_sign * v for v in data[x_col]]
        series = []
        for p, panel in enumerate(panels):
            ax = axes[p][0]
            for spec in panel:
                for label, col, sign in resolve(spec, names, path):
                    ys = [sign * v for v in data[col]]
                    series.append((label, ys))
                    panel_values[p].extend(ys)
                    name = label if len(histories) == 1 else f"{label} ({run_label})"
                    ax.plot(xs, ys, styles[r % len(styles)], label=name, lw=1.3)
        drawn.append((run_label, x_label, xs, series))
    for p, panel in enumerate(panels):
        ax = axes[p][0]
        ax.grid(True, lw=0.4, alpha=0.5)
        if logy:  # symmetric-log where this panel has a value <= 0
            ax.set_yscale("symlog" if any(v <= 0 for v in panel_values[p]) else "log")
        if len(ax.get_lines()) > 1:
            ax.legend(fontsize=8)
        else:
            ax.set_ylabel(ax.get_lines()[0].get_label())
    axes[-1][0].set_xlabel(drawn[0][1])
    fig.suptitle(title or ", ".join(d[0] for d in drawn), fontsize=10)
    fig.tight_layout()
    if output is None:
        first = outs[0] if os.path.isdir(outs[0]) else os.path.dirname(outs[0]) or "."
        output = os.path.join(first, "plot.png")
    try:
        fig.savefig(output, dpi=110)
    except OSError as e:
        raise PlotError(f"{output}: cannot write the plot: {e.strerror}") from None
    plt.close(fig)
    if csv_path:
        write_csv(csv_path, drawn)
    return output


def write_csv(path, drawn):
    labels = []
    for _, _, _, series in drawn:
        for label, _ in series:
            if label not in labels:
                labels.append(label)
    try:
        with open(path, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["run", drawn[0][1]] + labels)
            for run, _, xs, series in drawn:
                by_label = dict(series)
                for i, xv in enumerate(xs):
                    w.writerow([run, repr(xv)] + [repr(by_label[lb][i]) if lb in by_label
                                                  else "" for lb in labels])
    except OSError as e:
        raise PlotError(f"{path}: cannot write: {e.strerror}") from None


def main(argv=None):
    ap = argparse.ArgumentParser(prog="peridot post plot",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("outs", nargs="+", metavar="OUT", help="output folder(s) of `peridot run`")
    ap.add_argument("--columns", action="append", default=None,
                    help="one panel: columns, comma-separated (patterns, -NAME for the negative)")
    ap.add_argument("--x", default="time", help="the horizontal axis: time, step or a column")
    ap.add_argument("-o", "--output", default=None, help="the PNG (OUT/plot.png)")
    ap.add_argument("--csv", default=None, help="also write what was drawn as CSV")
    ap.add_argument("--title", default=None)
    ap.add_argument("--logy", action="store_true", help="logarithmic vertical axes")
    args = ap.parse_args(argv)
    try:
        png = plot(args.outs, args.columns, args.x, args.output, args.csv, args.title, args.logy)
    except PlotError as e:
        print(f"peridot post plot: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"peridot post plot: needs matplotlib (Debian: python3-matplotlib): {e}",
              file=sys.stderr)
        return 2
    print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
