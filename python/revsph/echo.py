"""The Loschmidt echo: run forward, perturb at the turn, run back, and
measure how far the backward run stays from the forward one."""
import numpy as np


def separation(simulation, reference):
    """Per-particle distance (lattice units) of the simulation's positions
    from `reference` (an id-ordered integer array, as positions_by_id()
    returns), by the nearest periodic image on periodic axes."""
    delta = simulation.positions_by_id().astype(np.float64) - reference.astype(np.float64)
    for axis, (extent, periodic) in enumerate(zip(simulation.extent, simulation.periodic)):
        if periodic:
            column = delta[:, axis]
            column -= extent * np.round(column / extent)
    return np.sqrt(np.sum(delta ** 2, axis=1))


def loschmidt_echo(simulation, steps, every, particles=(0,), lattice_units=1, axis=0):
    """Runs `steps` forward, recording positions every `every` steps; moves
    each of `particles` (ids) by `lattice_units` along `axis`; flips the
    momenta and runs `steps` back, recording every `every` steps the
    distance from the forward run at the same time. The momenta are flipped
    again at the end, so the state is the echo of the start.

    Returns a dict of NumPy arrays: `time_from_turn` (s, increasing on the
    way back), `steps_from_turn`, `rms` and `max` (lattice units, over all
    particles), `rms_m` and `max_m` (metres). Unperturbed, every row is 0 on
    the integer lattices."""
    if steps % every:
        raise ValueError("steps must be a multiple of every")
    forward = {0: simulation.positions_by_id()}
    for done in range(every, steps + 1, every):
        simulation.step(every)
        forward[done] = simulation.positions_by_id()
    for particle in particles:
        simulation.perturb(int(particle), axis, int(lattice_units))
    simulation.flip()
    quantum = simulation.position_quantum
    rows = []
    distance = separation(simulation, forward[steps])
    rows.append((0, float(np.sqrt(np.mean(distance ** 2))), float(distance.max())))
    for back in range(every, steps + 1, every):
        simulation.step(every)
        distance = separation(simulation, forward[steps - back])
        rows.append((back, float(np.sqrt(np.mean(distance ** 2))), float(distance.max())))
    simulation.flip()
    table = np.array(rows)
    return {
        "steps_from_turn": table[:, 0].astype(np.int64),
        "time_from_turn": table[:, 0] * simulation.dt,
        "rms": table[:, 1],
        "max": table[:, 2],
        "rms_m": table[:, 1] * quantum,
        "max_m": table[:, 2] * quantum,
    }
