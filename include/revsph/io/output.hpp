// What a run leaves behind in its output folder: HDF5 snapshots at the
// scene's cadence, an XDMF series over them (ParaView, VisIt), a time series
// CSV (energy components, max speed, momentum, reversal error) and a PNG of
// the last snapshot. Every file is written under a temporary name and
// renamed, so an interrupted run never leaves a truncated file in place of a
// good one.
#pragma once

#include "revsph/engine.hpp"
#include "revsph/io/picture.hpp"
#include "revsph/io/snapshot.hpp"
#include "revsph/scene.hpp"

#include <string>
#include <vector>

namespace revsph {

struct SeriesEntry {
  std::string file; // name inside the output folder
  long long steps;
  double time;
  std::size_t particles;
};

// What a snapshot of the engine's current state records about the run.
SnapshotMetadata snapshot_metadata(const Scene& scene, Engine& engine, const std::string& run_id);

class RunOutput {
public:
  // directory empty: output disabled (nothing is written). `restart`: the
  // snapshot the run continues from (nullptr for a run from the scene's
  // start). The XDMF series holds exactly this run's chain: a fresh run's
  // own snapshots; a restart's also the snapshots of the same run (its
  // run_id) in the folder up to the restart point. A restart into a folder
  // that holds its chain keeps the time-series rows before the restart
  // point and appends its own.
  RunOutput(const Scene& scene, std::string directory, const Snapshot* restart = nullptr);

  bool enabled() const { return !directory_.empty(); }
  // Whether rank 0 writes: the same answer on every rank once the run's
  // context has asked them all (run_context.cpp); enabled() until then.
  bool writes_anywhere = false;
  const std::string& directory() const { return directory_; }

  // Writes a snapshot of the engine's current state, adds it to the series
  // and returns its path. `tag` is appended to the name ("failed", ...).
  // The rows go from the engine to the file a piece at a time; with `keep`,
  // the whole record is exported, written and left there for the caller.
  std::string snapshot(Engine& engine, const std::string& tag = "", StateRecord* keep = nullptr);
  // One time-series row. reversal_error < 0: not applicable.
  void sample(Engine& engine, long long reversal_error = -1);
  // Rewrites the XDMF series and the time series, and draws the picture of
  // the last snapshot if it is of the engine's current state. Returns the
  // picture path ("" if none).
  std::string finish(Engine& engine, bool draw = true);
  // Draws a picture of `state`, coloured by the scene's output.picture field.
  std::string picture(const StateRecord& state);
  // Draws the picture of the snapshot file at `path` (read back: no record
  // of the state is kept between snapshots).
  std::string picture_of_snapshot(const std::string& path);

  const std::string& last_snapshot() const { return last_snapshot_; }

private:
  // The picture of the particles `rows` gives, named by `steps`.
  std::string draw(const PictureRows& rows, int dimension, long long steps, long long signed_steps) const;
  void write_series() const;
  void write_timeseries() const;

  const Scene& scene_;
  std::string directory_;
  std::string run_id_;
  std::vector<SeriesEntry> series_;
  std::vector<std::string> rows_;
  std::string last_snapshot_;
  long long last_snapshot_steps_ = -1; // the steps done at the last snapshot
};

// The steps between snapshots for a run of `total` steps: the scene's
// output.every_steps, or output.every_time / dt, or a tenth of the run.
long long snapshot_interval(const Scene& scene, double dt, long long total);

} // namespace revsph
