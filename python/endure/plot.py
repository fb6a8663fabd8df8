"""Figures of a results folder (`endure sweep --out DIR`, `endure reproduce --out DIR`), drawn with
matplotlib from its runs.csv: for each metric, a line per policy with its 95% confidence band
over a numeric swept key, or grouped bars (one group per setting, one bar per policy) when no
swept key is numeric. One figure per run length, as PNG and SVG, with the plotted numbers beside
them as CSV. Without matplotlib only the CSV is written.

    python3 -m endure.plot DIR [--out FIGURES_DIR] [--metric NAME ...]
    endure plot DIR                       (the same, from the CLI)
"""

import argparse
import collections
import csv
import io
import math
import os
import pathlib
import sys
import tempfile
import textwrap

from . import _convert, _endure

CONFIDENCE = 0.95

# Units by the suffix of a metric or key name (names carry their unit: design.md).
_UNITS = [("_pct", "%"), ("_per_min", "per minute"), ("_iterations", "robot-iterations"),
          ("_s", "s"), ("_m", "m"), ("_mps", "m/s")]


def unit_of(name):
    """The unit a name states by its suffix ("wait_for_charger_s" -> "s"), or ""."""
    last = name.rsplit(".", 1)[-1]
    for suffix, unit in _UNITS:
        if last.endswith(suffix):
            return unit
    return ""


def axis_title(name):
    """"wait_for_charger_s" -> "wait for charger (s)", "comms.comm_range_m" -> "comm range (m)";
    without a unit suffix, a value is "(value)" and anything else "(count)"."""
    last = name.rsplit(".", 1)[-1]
    unit = unit_of(name)
    for suffix, u in _UNITS:
        if last.endswith(suffix) and u == unit:
            last = last[: len(last) - len(suffix)]
            break
    if not unit:
        unit = "value" if "value" in last else "count"
    return f"{last.replace('_', ' ')} ({unit})"


def read_runs(folder):
    """The rows of FOLDER/runs.csv as dicts of Python values; InputError if missing or empty."""
    path = pathlib.Path(folder) / "runs.csv"
    try:
        text = path.read_text()
    except OSError as e:
        raise _file_error(path, f"cannot read: {e.strerror}") from None
    table = list(csv.reader(io.StringIO(text)))
    if len(table) < 2:
        raise _file_error(path, "no runs to plot")
    header = table[0]
    for column in ("policy", "iterations", "overrides", "configuration"):
        if column not in header:
            raise _file_error(path, f"no column '{column}': not a runs.csv of endure")
    return [_convert.tidy_row(header, row) for row in table[1:] if len(row) == len(header)]


def _file_error(path, message):
    error = _endure.InputError(f"{path}: {message}")
    error.problems = [(str(path), "", message)]
    return error


def _settings(row):
    """A run's overrides other than the policy, as {key: value}: its point of the sweep."""
    settings = {}
    for assignment in (row["overrides"] or "").split(";"):
        if "=" not in assignment:
            continue
        key, value = assignment.split("=", 1)
        if key == "policy.name":
            continue
        value = _convert.csv_value(key, value)
        if isinstance(value, str) and len(value) >= 2 and value[0] == value[-1] == '"':
            value = value[1:-1]
        settings[key] = value
    return settings


def _group_label(row):
    """A run's configuration label without its policy (the bar's colour says that)."""
    words = [w for w in str(row["configuration"]).split(" ") if not w.startswith("policy.name=")]
    return " ".join(words) or row["policy"]


def swept_keys(rows):
    """The keys whose values differ between runs, in first-appearance order, and which of them
    are numeric in every run."""
    values = collections.defaultdict(set)
    order = []
    for row in rows:
        for key, value in _settings(row).items():
            if key not in values:
                order.append(key)
            values[key].add(value)
    for row in rows:
        for key in order:
            if key not in _settings(row):
                values[key].add(None)
    swept = [k for k in order if len(values[k]) > 1]
    numeric = [k for k in swept
               if all(isinstance(v, (int, float)) and not isinstance(v, bool)
                      for v in values[k])]
    return swept, numeric


def _bounds(metric, values):
    """The range a metric can take: [0, 100] for a percentage, [0, inf) for anything else
    never seen negative (counts, times, distances), else unbounded."""
    low = 0.0 if all(v >= 0 for v in values) else -math.inf
    high = 100.0 if unit_of(metric) == "%" else math.inf
    return low, high


def _estimate(values, bounds):
    e = _endure.estimate(values, CONFIDENCE)
    e["ci_low"] = max(e["ci_low"], bounds[0])
    e["ci_high"] = min(e["ci_high"], bounds[1])
    return e


def figure_data(rows, metric):
    """The numbers one figure shows, per run length: a list of dicts (iterations, series, x,
    n, mean, sd, ci_low, ci_high), with the kind of figure ("line" over the numeric key x, or
    "bars" with x the group label). Runs where the metric is empty (not applicable) are left
    out and n says how many count."""
    swept, numeric = swept_keys(rows)
    x_key = numeric[-1] if numeric else None  # the grid's last key varies fastest
    kind = "line" if x_key else "bars"
    series_keys = [k for k in swept if k != x_key]
    groups = collections.OrderedDict()
    for row in rows:
        value = row.get(metric)
        settings = _settings(row)
        label = ", ".join(f"{k}={settings.get(k)}" for k in series_keys)
        if kind == "line":
            series = row["policy"] + (f", {label}" if label else "")
            x = settings[x_key]
        else:
            series = row["policy"]
            x = _group_label(row)
        cell = groups.setdefault((row["iterations"], series, x), [])
        if value is not None:
            cell.append(float(value))
    all_values = [v for cell in groups.values() for v in cell]
    bounds = _bounds(metric, all_values)
    points = []
    for (iterations, series, x), values in groups.items():
        e = _estimate(values, bounds)
        points.append({"iterations": iterations, "series": series, "x": x, **e})
    return {"metric": metric, "kind": kind, "x_key": x_key, "bounds": bounds, "points": points}


def _write_atomically(path, write):
    """Calls write(tmp_path) and renames the file into place, so no partial file is left."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _data_csv(data):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    columns = ["iterations", "series", data["x_key"] or "group", "n", "mean", "sd", "ci_low",
               "ci_high"]
    w.writerow(columns)
    for p in data["points"]:
        w.writerow([p["iterations"], p["series"], p["x"], p["n"], repr(p["mean"]),
                    repr(p["sd"]), repr(p["ci_low"]), repr(p["ci_high"])])
    return out.getvalue()


def _draw(plt, data, iterations, dt_s_note):
    points = [p for p in data["points"] if p["iterations"] == iterations]
    series = list(dict.fromkeys(p["series"] for p in points))
    colours = plt.get_cmap("tab10" if len(series) <= 10 else "tab20").colors
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if data["kind"] == "line":
        for k, name in enumerate(series):
            ps = sorted((p for p in points if p["series"] == name), key=lambda p: p["x"])
            xs = [p["x"] for p in ps]
            colour = colours[k % len(colours)]
            ax.plot(xs, [p["mean"] for p in ps], marker="o", color=colour, label=name)
            ax.fill_between(xs, [p["ci_low"] for p in ps], [p["ci_high"] for p in ps],
                            color=colour, alpha=0.2, linewidth=0)
        ax.set_xlabel(axis_title(data["x_key"]))
        xs = [p["x"] for p in points]
        ax.set_xlim(min(xs), max(xs))
    else:
        groups = list(dict.fromkeys(p["x"] for p in points))
        per_group = max(sum(1 for p in points if p["x"] == g) for g in groups)
        width = 0.8 / per_group
        labelled = set()
        for g, group in enumerate(groups):
            here = [p for p in points if p["x"] == group]  # one bar per policy, centred
            for k, p in enumerate(here):
                colour = colours[series.index(p["series"]) % len(colours)]
                label = None if p["series"] in labelled else p["series"]
                labelled.add(p["series"])
                ax.bar(g + (k - (len(here) - 1) / 2) * width, p["mean"], width * 0.95,
                       color=colour, label=label,
                       yerr=[[p["mean"] - p["ci_low"]], [p["ci_high"] - p["mean"]]],
                       capsize=3, error_kw={"linewidth": 1})
        ax.set_xticks(range(len(groups)))
        names = [textwrap.fill(str(g), 22) for g in groups]
        crowded = len(groups) > 5 or sum(len(str(g)) + 4 for g in groups) > 70
        ax.set_xticklabels(names, rotation=25 if crowded else 0, ha="right" if crowded else
                           "center", fontsize="small")
        fig.set_size_inches(max(7.0, 1.1 * len(groups) + 2.0), 4.8 if crowded else 4.2)
    low, high = data["bounds"]
    top = max([p["ci_high"] for p in points] + [p["mean"] for p in points] + [0.0])
    ax.set_ylim(bottom=low if math.isfinite(low) else None,
                top=min(high, top * 1.08) if top > 0 and math.isfinite(low) else None)
    ax.set_ylabel(axis_title(data["metric"]))
    n_values = sorted({p["n"] for p in points})
    n_text = f"n = {n_values[0]}" if len(n_values) == 1 else f"n = {n_values[0]}-{n_values[-1]}"
    ax.set_title(f"{data['metric']}, {iterations} iterations{dt_s_note}: mean and "
                 f"{CONFIDENCE:.0%} CI ({n_text} per point; clipped to the metric's range)",
                 fontsize="small")
    ax.legend(title="policy", fontsize="small", title_fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def plot_folder(folder, out_dir=None, metrics=None, formats=("png", "svg"), stream=sys.stdout):
    """Writes the figures of FOLDER/runs.csv into out_dir (default FOLDER/figures):
    <metric>[_<iterations>].png and .svg, and <metric>.csv with the numbers plotted. Returns
    the paths written. Without matplotlib, writes the CSVs and says so in one line."""
    rows = read_runs(folder)
    out_dir = pathlib.Path(out_dir) if out_dir else pathlib.Path(folder) / "figures"
    if metrics is None:
        known = list(dict.fromkeys(_endure.SWEEP_PLOT_METRICS + _endure.PAPER_INDEX_METRICS))
        metrics = [m for m in known if m in rows[0]]
    else:
        missing = [m for m in metrics if m not in rows[0]]
        if missing:
            raise _file_error(pathlib.Path(folder) / "runs.csv",
                              f"no metric column {', '.join(missing)}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plt = None
        print("endure plot: matplotlib is not installed (apt install python3-matplotlib); "
              f"writing the plotted numbers only, to {out_dir}", file=stream)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    lengths = list(dict.fromkeys(r["iterations"] for r in rows))
    for metric in metrics:
        data = figure_data(rows, metric)
        csv_path = out_dir / f"{metric}.csv"
        _write_atomically(csv_path, lambda p: pathlib.Path(p).write_text(_data_csv(data)))
        written.append(csv_path)
        if plt is None:
            continue
        for iterations in lengths:
            fig = _draw(plt, data, iterations, "")
            stem = metric if len(lengths) == 1 else f"{metric}_{iterations}"
            for fmt in formats:
                path = out_dir / f"{stem}.{fmt}"
                _write_atomically(path, lambda p, f=fmt: fig.savefig(p, format=f, dpi=120))
                written.append(path)
            plt.close(fig)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(prog="endure plot", description=__doc__.split("\n\n")[0])
    parser.add_argument("dir", help="a results folder with runs.csv (endure sweep/reproduce)")
    parser.add_argument("--out", help="where the figures go (default DIR/figures)")
    parser.add_argument("--metric", action="append", help="a runs.csv metric (repeatable)")
    args = parser.parse_args(argv)
    try:
        written = plot_folder(args.dir, args.out, args.metric)
    except _endure.InputError as e:
        for line in str(e).splitlines():
            print(f"endure: error: {line}", file=sys.stderr)
        return 2
    figures = [p for p in written if p.suffix != ".csv"]
    print(f"endure plot: {len(figures)} figures and {len(written) - len(figures)} data files "
          f"in {pathlib.Path(written[0]).parent if written else args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
