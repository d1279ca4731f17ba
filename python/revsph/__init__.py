"""revsph from Python: drive the time-reversible SPH engine, read its exact
integer state as NumPy, perturb it and watch the echo.

    import revsph
    sim = revsph.Simulation()                 # the embedded dam break
    sim.step(100); turn = sim.state_hash()
    sim.flip(); sim.step(100); sim.flip()     # back at the first bit

`Simulation(scene=None, overrides={}, threads=0)`: scene is a scene file's
path, a TOML text, or None for the embedded default; overrides map
"section.key" to a value, exactly as `--set`. `Simulation.from_snapshot(path)`
continues a snapshot bit for bit.

Views (`positions()`, `momenta()`, `ids()`, `kinds()`) share the engine's
memory, are read-only and keep the simulation alive. The memory stays the
same for the simulation's life, but a step re-sorts the particles by cell:
after a step the same view shows the new slot order, so read `ids()` beside
it (or use the id-ordered copies `positions_by_id()`, `positions_m()`, ...).

Errors: `InputError` (a ValueError) carries the command line's one-line
message for bad scenes, overrides and snapshots; `RunFailure` (a
RuntimeError) a failed step's cause, step and particle. Ctrl-C during
`step` raises KeyboardInterrupt after the current step, the state intact.
"""
from ._revsph import InputError, RunFailure, Simulation
from .echo import loschmidt_echo, separation
from .snapshot import read_snapshot

__all__ = ["Simulation", "InputError", "RunFailure", "loschmidt_echo", "separation", "read_snapshot"]
