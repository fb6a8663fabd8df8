"""A drop-in for the Robotarium's current Python simulator (`rps`, V2) on endure's C++ core.

Scripts written for `rps` run by changing `rps` to `endure.rps` in their imports:
`import endure.rps.robotarium as robotarium`, `from endure.rps.utilities.barrier_certificates
import ...`. Layout, names, arguments, defaults, random draws and reports follow upstream V2;
the barrier certificates return the exact QP optimum (docs/rps.md).
"""

__version__ = "2.1.0"
