// HDF5 snapshots: the exact integer state, per-particle constants, derived
// fields for viewing, and everything needed to continue the run (the scene
// text, lattice, step, time). Format: docs/snapshot-format.md.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/state_views.hpp" // the hashes a snapshot is checked by

#include <cstddef>
#include <functional>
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

// The particles of one piece of rows a run writes or reads at a time (a
// few MB).
constexpr std::size_t snapshot_piece_rows = std::size_t(1) << 14;

// Where a snapshot's particle rows come from, in id order, a piece at a
// time: rows(first, end) gives the rows of the ids [first, end) as a record
// (row i is id first + i), valid until the next call.
struct SnapshotRows {
  std::size_t piece_rows; // rows a piece (the last may have fewer)
  std::function<const StateRecord&(std::size_t first, std::size_t end)> rows;
};

// Writes under a temporary name in the same folder and renames it into
// place, so a reader never sees a half-written file under `path`. Throws
// std::runtime_error on an I/O error (the old file, if any, is untouched).
void write_snapshot(const std::string& path, const StateRecord& state, const SnapshotMetadata& metadata);
// The same file from `header` (export_header: everything but the rows) and
// the rows of its `particles` particles from `rows`, so the writer holds one
// piece of the rows at a time, not a second copy of the state. Not for
// double_double states (their stored hash needs the whole record).
void write_snapshot(const std::string& path, const StateRecord& header, std::size_t particles, const SnapshotRows& rows,
                    const SnapshotMetadata& metadata);

// Reads and checks a snapshot: format, version, shapes, the phase-space
// hash recomputed from the integers read and (version 3, lattice widths)
// the state hash from everything read, the scene included. Throws
// InputError "path: what".
Snapshot read_snapshot(const std::string& path);

// The metadata and counters (steps, direction, width, quanta) of the
// snapshot at `path` and its particle count, without its rows and without
// checking its hashes: for listing the snapshots of a folder. Throws
// InputError "path: what" for a file that is not a snapshot this program reads.
struct SnapshotHeader {
  SnapshotMetadata metadata;
  StateRecord counters; // no rows
  std::size_t particles = 0;
};
SnapshotHeader read_snapshot_header(const std::string& path);

// The fields a picture needs (/fields x, v, rho, P and /particles id,
// kind) of the snapshot at `path`, `piece_rows` particles at a time:
// visit(piece) for each piece in id order until it returns false, the
// piece's dimension, steps and signed steps set from the file. Reads no
// more than a piece at a time and checks no hash (read_snapshot checks the
// file). Throws InputError.
void read_fields_in_pieces(const std::string& path, std::size_t piece_rows, const std::function<bool(const StateRecord&)>& visit);

// The --set overrides a snapshot records, one per line, as a list.
std::vector<std::string> override_lines(const std::string& text);

// Writes `text` to `path` through a temporary file and a rename.
void write_file_atomically(const std::string& path, const std::string& text);

} // namespace revsph
