"""A revsph snapshot read without an engine (docs/snapshot-format.md), for
analysis scripts: its metadata, the exact integer state and the derived
fields, all in particle-id order."""
import h5py
import numpy as np


class Snapshot:
    """`metadata`: the root attributes (str, int or float), the scene text
    as `metadata["scene_toml"]`. `position`, `momentum`: exact integers,
    id order, N x dim (Python ints in an object array for the 128-bit
    widths, int64 otherwise; float64 for the float references). `x` (m),
    `v` (m/s), `density` (kg/m^3), `pressure` (Pa), `mass`, `kind`, `id`:
    NumPy arrays by id. `buffer_bits`: per particle, the bits its
    dissipation buffers hold (zeros without buffers)."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") not in ("revsph-snapshot", b"revsph-snapshot"):
                raise ValueError(f"{path}: not a revsph snapshot (format attribute)")
            self.metadata = {key: _plain(value) for key, value in f.attrs.items()}
            self.metadata["scene_toml"] = _plain(f["scene_toml"][()]) if "scene_toml" in f else self.metadata.get("scene_toml", "")
            state = f["state"]
            if "position" in state:
                self.position, self.momentum = state["position"][:], state["momentum"][:]
            else:
                self.position = _wide(state["position_high"][:], state["position_low"][:])
                self.momentum = _wide(state["momentum_high"][:], state["momentum_low"][:])
            fields, particles = f["fields"], f["particles"]
            self.x, self.v = fields["x"][:], fields["v"][:]
            self.density, self.pressure = fields["rho"][:], fields["P"][:]
            self.kind = particles["kind"][:]
            self.mass = particles["mass"][:]
            self.id = particles["id"][:] if "id" in particles else np.arange(len(self.mass))
            self.buffer_bits = np.zeros(len(self.mass), dtype=np.int64)
            if "sponge" in f:
                for name in ("buffer_x", "buffer_z"):
                    data, offsets = f["sponge"][name][:], f["sponge"][name + "_offsets"][:]
                    for i in range(len(self.mass)):
                        chunk = data[offsets[i]:offsets[i + 1]]
                        if len(chunk):
                            self.buffer_bits[i] += int.from_bytes(chunk.tobytes(), "little").bit_length()

    @property
    def time(self):
        return self.metadata["time"]

    @property
    def state_hash(self):
        return self.metadata["state_hash"]


def _plain(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _wide(high, low):
    out = np.empty(high.shape, dtype=object)
    for index in np.ndindex(high.shape):
        out[index] = (int(high[index]) << 64) + int(low[index])
    return out


def read_snapshot(path):
    """The snapshot at `path` (no engine needed)."""
    return Snapshot(path)
