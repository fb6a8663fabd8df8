"""Step a simulation from Python the way a Robotarium script does, record it, read the recording
back and plot every robot's battery over time.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/recording_battery.py OUT_DIR
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import endure  # noqa: E402


def main(out_dir):
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)

    sim = endure.Simulation(policy="energy-aware", seed=2, record_every=10)
    poses = sim.poses  # 3 x N view of the simulator's memory, updated by every step
    for _ in range(30):
        sim.step(100)
        spread_m = np.linalg.norm(poses[:2] - poses[:2].mean(axis=1, keepdims=True), axis=0)
        print(f"t = {sim.time_s:6.1f} s  alive {int(sim.alive.sum())}  "
              f"mean battery {sim.energy_pct.mean():5.1f} %  "
              f"mean distance to centroid {spread_m.mean():.2f} m")
    summary = sim.metrics()
    print(f"value delivered {summary['treasure_value_delivered']}, deaths {summary['deaths']}")

    path = out_dir / "run.bin"
    sim.write_recording(path)
    rec = endure.read_recording(path)
    print(rec)

    fig, ax = plt.subplots(figsize=(7, 4))
    for robot in range(rec.robot_count):
        ax.plot(rec.time_s, rec.energy_pct[:, robot], label=f"robot {robot}")
    ax.axhline(rec.meta["min_energy_pct"], color="grey", linestyle="--", label="E_min")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("battery (% of capacity)")
    ax.set_ylim(0, 100)
    ax.set_xlim(0, rec.time_s[-1])
    ax.legend(ncol=3, fontsize="small")
    fig.tight_layout()
    fig.savefig(out_dir / "battery.png", dpi=120)
    print(f"plot: {out_dir / 'battery.png'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/python-recording")
