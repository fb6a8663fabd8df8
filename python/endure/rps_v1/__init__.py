"""A drop-in for the Robotarium's classic Python simulator (`rps` before V2, the API of the
paper's era) on endure's C++ core: change `rps` to `endure.rps_v1` in a script's imports
(docs/rps.md)."""

__version__ = "1.0.0"
