"""The scene a revsph snapshot was run with: its embedded TOML text with the
--set overrides applied the way revsph applies them. Shared by the tools
that read snapshots (dam_break_front.py, acoustic_frequency.py, the T-REX
analyses)."""
import glob
import os
import tomllib


def scene_of(snapshot):
    """snapshot: a revsph.Snapshot (revsph.read_snapshot). Returns the scene as nested dicts."""
    scene = tomllib.loads(snapshot.metadata["scene_toml"])
    for line in filter(None, snapshot.metadata["scene_overrides"].splitlines()):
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


def run_snapshots(folder, tool):
    """A run folder's snapshots in time order and the scene of the first;
    exits with one line naming the tool and the folder when it holds none."""
    from . import revsph
    paths = sorted(glob.glob(os.path.join(folder, "*_0*.h5")))
    if not paths:
        raise SystemExit(f"{tool}: no snapshots in {folder}")
    return paths, scene_of(revsph.read_snapshot(paths[0]))
