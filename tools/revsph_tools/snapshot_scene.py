"""The scene a revsph snapshot was run with: its embedded TOML text with the
--set overrides applied the way revsph applies them. Shared by the tools
that read snapshots (dam_break_front.py, acoustic_frequency.py)."""
import tomllib


def text(value):
    return value.decode() if isinstance(value, bytes) else value


def scene_of(snapshot):
    """snapshot: an open h5py.File. Returns the scene as nested dicts."""
    # Format version 2 keeps the scene text in a dataset, version 1 in an attribute.
    stored = snapshot["scene_toml"][()] if "scene_toml" in snapshot else snapshot.attrs["scene_toml"]
    scene = tomllib.loads(text(stored))
    for line in filter(None, text(snapshot.attrs["scene_overrides"]).splitlines()):
        path, _, value_text = line.partition("=")
        try:
            value = tomllib.loads("value = " + value_text)["value"]
        except tomllib.TOMLDecodeError:
            value = value_text
        *sections, key = path.split(".")
        table = scene
        for name in sections:
            table = table.setdefault(name, {})
        table[key] = value
    return scene
