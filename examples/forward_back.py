#!/usr/bin/python3
"""Forward and back on the default dam break: the state hash at the end is
the start's, bit for bit.

    PYTHONPATH=build/python /usr/bin/python3 examples/forward_back.py
"""
import revsph

sim = revsph.Simulation()                  # the embedded dam break
start = sim.state_hash()
sim.step(1000)                             # forward 1000 steps
turn = sim.state_hash()
sim.flip(); sim.step(1000); sim.flip()     # and back
print(f"start {start}, turn {turn}, end {sim.state_hash()}: {'exact' if sim.state_hash() == start else 'NOT exact'}")
assert sim.state_hash() == start
