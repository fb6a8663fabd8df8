"""Figures of results, drawn with matplotlib.

A results folder (`endure sweep --out DIR`, `endure reproduce --out DIR`): from its runs.csv, for
each metric a line per policy with its 95% confidence band over a numeric swept key, or grouped
bars (one group per setting, one bar per policy) when no swept key is numeric; one figure per run
length. From each battery_<name>.csv beside it (reproduce writes one per configuration), the
battery of every robot over time. A recording (`endure run --record`): the battery of every robot
over the run. Figures are PNG and SVG, with the plotted numbers beside them as CSV; without
matplotlib only the CSV is written.

    python3 -m endure.plot DIR|RECORDING [--out FIGURES_DIR] [--metric NAME ...]
    endure plot DIR|RECORDING             (the same, from the CLI)
"""

import argparse
import collections
import csv
import io
import math
import os
import pathlib
import stat
import sys
import tempfile
import textwrap

from . import _convert, _endure

CONFIDENCE = 0.95

# What a sweep or collate folder is plotted for by default (a reproduce folder adds the paper's
# indices, endure._endure.PAPER_INDEX_METRICS).
SWEEP_METRICS = ["treasures_delivered", "treasure_value_delivered", "alive_robots_mean",
                 "wait_for_charger_s", "distance_m"]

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


def _write_atomically(path, data):
    """Writes the bytes `data` to `path` through a temporary file renamed into place, so no
    partial file is left. A target that exists and is not a regular file (a device, a FIFO, a
    link) is written through instead, never replaced."""
    path = pathlib.Path(path)
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        mode = None
    if mode is not None and not stat.S_ISREG(mode):
        try:
            with open(path, "wb") as f:
                f.write(data)
        except OSError as e:
            raise OSError(e.errno, f"cannot write: {e.strerror}", str(path)) from None
        return
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _figure_bytes(fig, fmt):
    out = io.BytesIO()
    # No date in the metadata, so the same results draw the same bytes.
    metadata = {"Date": None} if fmt in ("svg", "pdf") else {}
    fig.savefig(out, format=fmt, dpi=120, metadata=metadata)
    return out.getvalue()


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


def _pyplot(stream, out_dir):
    """matplotlib.pyplot on the Agg backend, or None (said in one line) if it is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("endure plot: matplotlib is not installed (apt install python3-matplotlib); "
              f"writing the plotted numbers only, to {out_dir}", file=stream)
        return None
    return plt


def _save(plt, fig, stem, out_dir, formats):
    paths = []
    for fmt in formats:
        path = out_dir / f"{stem}.{fmt}"
        _write_atomically(path, _figure_bytes(fig, fmt))
        paths.append(path)
    plt.close(fig)
    return paths


def read_battery_csv(path):
    """A battery_<name>.csv (time_s, min_energy_pct, robot_<i>_energy_pct...) as
    (time_s, energy_pct per robot, min_energy_pct); InputError naming the file if malformed."""
    path = pathlib.Path(path)
    try:
        table = list(csv.reader(io.StringIO(path.read_text())))
    except OSError as e:
        raise _file_error(path, f"cannot read: {e.strerror}") from None
    if len(table) < 2 or table[0][:2] != ["time_s", "min_energy_pct"]:
        raise _file_error(path, "not a battery trace: the header must start time_s,min_energy_pct")
    try:
        columns = list(zip(*[[float(v) for v in row] for row in table[1:]]))
    except ValueError as e:
        raise _file_error(path, f"not a number: {e}") from None
    if any(len(row) != len(table[0]) for row in table[1:]):
        raise _file_error(path, "rows differ in length from the header")
    return list(columns[0]), [list(c) for c in columns[2:]], columns[1][0]


def battery_csv(time_s, energy_pct, min_energy_pct):
    """The text of a battery trace, the layout read_battery_csv reads."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["time_s", "min_energy_pct"] +
               [f"robot_{i}_energy_pct" for i in range(len(energy_pct))])
    for k, t in enumerate(time_s):
        w.writerow([repr(float(t)), repr(float(min_energy_pct))] +
                   [repr(float(e[k])) for e in energy_pct])
    return out.getvalue()


def draw_battery(plt, time_s, energy_pct, min_energy_pct, title):
    """The battery (%) of every robot over time (s), with a dashed line at E_min."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    robots = len(energy_pct)
    colours = plt.get_cmap("tab10" if robots <= 10 else "tab20").colors
    for i, series in enumerate(energy_pct):
        ax.plot(time_s, series, linewidth=1.2 if robots <= 20 else 0.6,
                color=colours[i % len(colours)], label=f"robot {i}")
    if min_energy_pct > 0:
        ax.axhline(min_energy_pct, color="0.3", linestyle="--", linewidth=1,
                   label=f"E_min {min_energy_pct:g}%")
    ax.set_xlim(time_s[0] if time_s else 0, time_s[-1] if time_s else 1)
    ax.set_ylim(0, 100)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("battery (%)")
    ax.set_title(title, fontsize="small")
    if robots <= 20:
        ax.legend(fontsize="x-small", loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _plot_battery(plt, stem, time_s, energy_pct, min_energy_pct, title, out_dir, formats):
    if plt is None:
        return []
    fig = draw_battery(plt, time_s, energy_pct, min_energy_pct, title)
    return _save(plt, fig, stem, out_dir, formats)


def plot_recording(path, out_dir=None, formats=("png", "svg"), stream=sys.stdout):
    """Writes the battery of every robot of the recording PATH over its run into out_dir
    (default: the recording's folder) as <stem>_battery.png, .svg and .csv. Returns the paths."""
    from ._recording import read_recording
    path = pathlib.Path(path)
    recording = read_recording(path)
    out_dir = pathlib.Path(out_dir) if out_dir else path.parent
    plt = _pyplot(stream, out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = recording.meta
    title = f"Battery over time: {meta['scenario']}, {meta['policy']}, seed {meta['seed']}"
    stem = f"{path.stem}_battery"
    time_s = list(recording.time_s)
    energy_pct = [list(c) for c in recording.energy_pct.T]
    csv_path = out_dir / f"{stem}.csv"
    _write_atomically(csv_path, battery_csv(time_s, energy_pct, meta["min_energy_pct"]).encode())
    return [csv_path] + _plot_battery(plt, stem, time_s, energy_pct, meta["min_energy_pct"],
                                      title, out_dir, formats)


def plot_folder(folder, out_dir=None, metrics=None, formats=("png", "svg"), stream=sys.stdout):
    """Writes the figures of FOLDER/runs.csv into out_dir (default FOLDER/plots):
    <metric>[_<iterations>].png and .svg, and <metric>.csv with the numbers plotted; and
    battery_<name>.png/.svg of each FOLDER/battery_<name>.csv. Returns the paths written.
    Without matplotlib, writes the CSVs and says so in one line."""
    rows = read_runs(folder)
    out_dir = pathlib.Path(out_dir) if out_dir else pathlib.Path(folder) / "plots"
    if metrics is None:
        known = list(dict.fromkeys(SWEEP_METRICS + _endure.PAPER_INDEX_METRICS))
        metrics = [m for m in known if m in rows[0]]
    else:
        missing = [m for m in metrics if m not in rows[0]]
        if missing:
            raise _file_error(pathlib.Path(folder) / "runs.csv",
                              f"no metric column {', '.join(missing)}")
    batteries = sorted(pathlib.Path(folder).glob("battery_*.csv"))
    traces = [(p.stem, read_battery_csv(p)) for p in batteries]
    plt = _pyplot(stream, out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    lengths = list(dict.fromkeys(r["iterations"] for r in rows))
    for metric in metrics:
        data = figure_data(rows, metric)
        csv_path = out_dir / f"{metric}.csv"
        _write_atomically(csv_path, _data_csv(data).encode())
        written.append(csv_path)
        if plt is None:
            continue
        for iterations in lengths:
            fig = _draw(plt, data, iterations, "")
            stem = metric if len(lengths) == 1 else f"{metric}_{iterations}"
            written += _save(plt, fig, stem, out_dir, formats)
    for stem, (time_s, energy_pct, min_energy_pct) in traces:
        title = f"Battery over time: {stem[len('battery_'):]} (seed 1)"
        written += _plot_battery(plt, stem, time_s, energy_pct, min_energy_pct, title, out_dir,
                                 formats)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(prog="endure plot", description=__doc__.split("\n\n")[0])
    parser.add_argument("path", help="a results folder with runs.csv (endure sweep/reproduce) "
                                     "or a recording (endure run --record)")
    parser.add_argument("--out", help="where the figures go (default DIR/plots, or the "
                                      "recording's folder)")
    parser.add_argument("--metric", action="append", help="a runs.csv metric (repeatable)")
    args = parser.parse_args(argv)
    try:
        if not os.path.lexists(args.path):
            raise _file_error(args.path, "no such results folder (with runs.csv) or recording")
        if os.path.isdir(args.path):
            written = plot_folder(args.path, args.out, args.metric)
        else:
            if args.metric:
                parser.error("--metric applies to a results folder, not a recording")
            written = plot_recording(args.path, args.out)
    except _endure.InputError as e:
        for line in str(e).splitlines():
            print(f"endure: error: {line}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"endure: error: {e.filename}: {e.strerror}", file=sys.stderr)
        return 1
    figures = [p for p in written if p.suffix != ".csv"]
    print(f"endure plot: {len(figures)} figures and {len(written) - len(figures)} data files "
          f"in {pathlib.Path(written[0]).parent if written else args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
