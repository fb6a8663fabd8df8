"""A small sweep from Python: two policies over three communication ranges, three seeds each,
into tidy rows (a pandas DataFrame when pandas is installed), then a matplotlib plot of the
value delivered against the range, one line per policy with its seeds' spread.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_plot.py OUT_DIR
"""

import collections
import concurrent.futures
import pathlib
import statistics
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import endure  # noqa: E402

SWEEP = """
scenario = "paper"
seeds = 3
iterations = 600

[grid]
policy = ["greedy", "energy-aware"]
comms.comm_range_m = [0.5, 1.0, 2.0]
"""


def main(out_dir):
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sweep_file = out_dir / "comm_range.toml"
    sweep_file.write_text(SWEEP)

    # Any concurrent.futures.Executor works; a process pool uses every core.
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        rows = endure.sweep(sweep_file, executor=pool)
    print(f"{len(rows)} runs, columns: {', '.join(list(rows[0])[:6])}, ...")

    try:
        import pandas as pd
        frame = pd.DataFrame(rows)
        print(frame.groupby("configuration")["treasure_value_delivered"].mean())
    except ImportError:
        print("(pandas is not installed: the rows are plain dicts)")

    # The grid point's overrides are in the row, so group by them as labelled there.
    by_policy = collections.defaultdict(lambda: collections.defaultdict(list))
    for row in rows:
        settings = dict(a.split("=", 1) for a in row["overrides"].split(";"))
        policy = row["policy"]
        comm_range_m = float(settings["comms.comm_range_m"])
        by_policy[policy][comm_range_m].append(row["treasure_value_delivered"])

    fig, ax = plt.subplots(figsize=(6, 4))
    for policy, points in sorted(by_policy.items()):
        ranges = sorted(points)
        means = [statistics.mean(points[r]) for r in ranges]
        lows = [min(points[r]) for r in ranges]
        highs = [max(points[r]) for r in ranges]
        ax.plot(ranges, means, marker="o", label=policy)
        ax.fill_between(ranges, lows, highs, alpha=0.2)
    ax.set_xlabel("communication range (m)")
    ax.set_ylabel("treasure value delivered in 19.8 s")
    ax.set_ylim(bottom=0)
    ax.legend(title="policy (mean, min-max over seeds)")
    fig.tight_layout()
    fig.savefig(out_dir / "value_by_comm_range.png", dpi=120)
    print(f"plot: {out_dir / 'value_by_comm_range.png'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/python-sweep")
