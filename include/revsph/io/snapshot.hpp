// HDF5 snapshots: the exact integer state, per-particle constants, derived
// fields for viewing, and everything needed to continue the run (the scene
// text, lattice, step, time). Format: docs/snapshot-format.md.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/state_views.hpp" // the hashes a snapshot is checked by

#include <string>
#include <vector>

namespace revsph {

// Version 3 records the state hash over everything the trajectory depends
// on and the phase-space hash beside it; version 2 kept the scene text in a
// dataset and its state_hash was the phase-space hash; version 1 kept the
// text in an attribute. All three are read.
constexpr int snapshot_format_version = 3;

struct SnapshotMetadata {
  std::string case_name;
  std::string scene_source;    // where the scene came from (file path or <embedded ...>)
  std::string scene_toml;      // the scene text as read
  std::string scene_overrides; // the --set arguments, one per line
  std::string program_version;
  std::string git_commit;
  std::string state_hash;       // hex, as `revsph run --json` prints it: everything the trajectory depends on
  std::string phase_space_hash; // hex: q, p and the dissipation buffers
  std::string run_id;          // the run's identity, kept by its restarts ("" when unknown)
  double time = 0;             // s
  double dt = 0;               // s
  Vector3 box_lower{0, 0, 0};  // m
};

struct Snapshot {
  StateRecord state;
  SnapshotMetadata metadata;
};

// Writes under a temporary name in the same folder and renames it into
// place, so a reader never sees a half-written file under `path`. Throws
// std::runtime_error on an I/O error (the old file, if any, is untouched).
void write_snapshot(const std::string& path, const StateRecord& state, const SnapshotMetadata& metadata);

// Reads and checks a snapshot: format, version, shapes, the phase-space
// hash recomputed from the integers read and (version 3, lattice widths)
// the state hash from everything read, the scene included. Throws
// InputError "path: what".
Snapshot read_snapshot(const std::string& path);

// The --set overrides a snapshot records, one per line, as a list.
std::vector<std::string> override_lines(const std::string& text);

// Writes `text` to `path` through a temporary file and a rename.
void write_file_atomically(const std::string& path, const std::string& text);

} // namespace revsph
