#include "revsph/io/output.hpp"

#include "revsph/atmosphere/flow_ramp.hpp"
#include "revsph/io/picture.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace revsph {

long long snapshot_interval(const Scene& scene, double dt, long long total) {
  if (scene.output_every_steps > 0) return scene.output_every_steps;
  if (scene.output_every_time > 0) return std::max(1LL, static_cast<long long>(std::llround(scene.output_every_time / dt)));
  return std::max(1LL, total / 10);
}

namespace {

// A run from the scene's start is named by its scene text and --set
// arguments (FNV-1a 64): reruns of the same scene are the same trajectory,
// so their snapshots may share a series; any other run's may not.
std::string new_run_id(const Scene& scene) {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&](const std::string& text) {
    for (unsigned char c : text) {
      hash ^= c;
      hash *= 1099511628211ull;
    }
    hash ^= 0xff; // separator
    hash *= 1099511628211ull;
  };
  mix(scene.source_text);
  for (const auto& assignment : scene.overrides) mix(assignment);
  return hex64(hash);
}

std::string timeseries_path(const std::string& directory, const Scene& scene) {
  return (std::filesystem::path(directory) / (scene.name + "_timeseries.csv")).string();
}

} // namespace

RunOutput::RunOutput(const Scene& scene, std::string directory, const Snapshot* restart)
    : scene_(scene), directory_(std::move(directory)) {
  writes_anywhere = enabled();
  run_id_ = restart && !restart->metadata.run_id.empty() ? restart->metadata.run_id : new_run_id(scene_);
  if (!enabled()) return;
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) throw std::runtime_error(directory_ + ": cannot create the output folder: " + error.message());
  if (!restart || restart->metadata.run_id.empty()) return; // a series of its own
  // A restart extends its own run's chain: the snapshots in the folder with
  // its run_id, up to the restart point. Other runs' files are not listed.
  const long long start = restart->state.steps;
  const std::string prefix = scene_.name + "_";
  std::vector<std::filesystem::path> existing;
  for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".h5" && name.rfind(prefix, 0) == 0) existing.push_back(entry.path());
  }
  std::sort(existing.begin(), existing.end());
  for (const auto& path : existing) {
    try {
      const SnapshotHeader old = read_snapshot_header(path.string());
      if (old.metadata.run_id != run_id_ || old.counters.steps > start) continue;
      series_.push_back({path.filename().string(), old.counters.steps, old.metadata.time, old.particles});
    } catch (const InputError&) {
      // Not a snapshot this program reads: left out of the series, never overwritten by name.
    }
  }
  if (series_.empty()) return;
  // The chain is here: its time series continues.
  std::ifstream csv(timeseries_path(directory_, scene_));
  std::string line;
  if (!std::getline(csv, line)) return; // header
  while (std::getline(csv, line)) {
    char* end = nullptr;
    const long long step = std::strtoll(line.c_str(), &end, 10);
    if (end == line.c_str() || *end != ',') continue;
    if (step < start) rows_.push_back(line);
  }
}

SnapshotMetadata snapshot_metadata(const Scene& scene, Engine& engine, const std::string& run_id) {
  SnapshotMetadata meta;
  meta.case_name = scene.name;
  meta.scene_source = scene.source_path;
  meta.scene_toml = scene.source_text;
  for (const auto& assignment : scene.overrides) meta.scene_overrides += assignment + "\n";
  meta.program_version = REVSPH_VERSION;
  meta.git_commit = REVSPH_GIT_COMMIT;
  meta.phase_space_hash = hex64(engine.phase_space_hash());
  meta.state_hash = hex64(engine.state_hash());
  meta.run_id = run_id;
  meta.time = engine.time();
  meta.dt = engine.info().dt;
  meta.box_lower = scene.box_lower();
  return meta;
}


std::string RunOutput::snapshot(Engine& engine, const std::string& tag, StateRecord* keep) {
  if (!writes_anywhere) return "";
  const WholeStateOnRoot whole(engine); // collective: every rank calls snapshot, rank 0 writes
  if (!enabled()) return "";
  char name[64];
  std::snprintf(name, sizeof name, "_%09lld", engine.steps_done());
  const std::string file = scene_.name + name + (tag.empty() ? "" : "_" + tag) + ".h5";
  const std::string path = (std::filesystem::path(directory_) / file).string();
  const SnapshotMetadata metadata = snapshot_metadata(scene_, engine, run_id_);
  const std::size_t particles = static_cast<std::size_t>(engine.info().fluid_particles + engine.info().wall_particles);
  if (keep || engine.info().lattice.width == Width::double_double) {
    StateRecord whole = engine.export_state();
    write_snapshot(path, whole, metadata);
    if (keep) *keep = std::move(whole);
  } else {
    const StateRecord header = engine.export_header();
    StateRecord piece;
    const SnapshotRows rows{snapshot_piece_rows, [&](std::size_t first, std::size_t end) -> const StateRecord& {
                              engine.export_rows(first, end, piece);
                              return piece;
                            }};
    write_snapshot(path, header, particles, rows, metadata);
  }
  series_.erase(std::remove_if(series_.begin(), series_.end(), [&](const SeriesEntry& e) { return e.file == file; }), series_.end());
  series_.push_back({file, engine.steps_done(), engine.time(), particles});
  last_snapshot_ = path;
  last_snapshot_steps_ = engine.steps_done();
  write_series();
  return path;
}

void RunOutput::sample(Engine& engine, long long reversal_error) {
  // Read on every rank (on a split state the reads are collective), kept by rank 0.
  if (!writes_anywhere) return;
  const EnergyReport energy = engine.energy();
  const double max_speed = engine.max_speed();
  const auto momentum = engine.total_momentum();
  const double mode = engine.wave_mode_amplitude();
  if (!enabled()) return;
  std::ostringstream row;
  row.precision(17);
  row << engine.steps_done() << "," << engine.time() << "," << engine.direction() << "," << energy.kinetic << ","
      << energy.internal << "," << energy.gravitational << "," << energy.wall << "," << energy.background << ","
      << energy.total() << "," << max_speed;
  for (int axis = 0; axis < 3; ++axis) row << "," << (axis < static_cast<int>(momentum.size()) ? momentum[axis] : "");
  row << ",";
  if (reversal_error >= 0) row << reversal_error;
  row << ",";
  // The wave-mode probe: NaN (an empty cell) when the scene has no mode.
  if (!std::isnan(mode)) row << mode;
  rows_.push_back(row.str());
}

void RunOutput::write_timeseries() const {
  std::string text =
      "step,time_s,direction,kinetic_J,internal_J,gravitational_J,wall_J,background_J,total_J,max_speed_m_per_s,"
      "momentum_x_lattice,momentum_y_lattice,momentum_z_lattice,reversal_error_lattice,wave_mode_m_per_s\n";
  for (const auto& row : rows_) text += row + "\n";
  write_file_atomically(timeseries_path(directory_, scene_), text);
}

void RunOutput::write_series() const {
  std::vector<SeriesEntry> sorted = series_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const SeriesEntry& a, const SeriesEntry& b) { return a.steps < b.steps; });
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"" << scene_.name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& entry : sorted) {
    const std::size_t n = entry.particles;
    xml << "   <Grid Name=\"step " << entry.steps << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << entry.time << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n"
        << "     <DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << entry.file
        << ":/fields/x</DataItem>\n    </Geometry>\n"
        << "    <Attribute Name=\"v\" AttributeType=\"Vector\" Center=\"Node\">\n"
        << "     <DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << entry.file
        << ":/fields/v</DataItem>\n    </Attribute>\n";
    std::vector<const char*> scalars = {"speed", "rho", "P", "kind"};
    if (scene_.eos.type != EosType::liquid) {
      scalars.push_back("T");
      scalars.push_back("theta");
    }
    for (const char* scalar : scalars) {
      xml << "    <Attribute Name=\"" << scalar << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "     <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << entry.file
          << ":/fields/" << scalar << "</DataItem>\n    </Attribute>\n";
    }
    xml << "   </Grid>\n";
  }
  xml << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomically((std::filesystem::path(directory_) / (scene_.name + ".xmf")).string(), xml.str());
}

std::string RunOutput::finish(Engine& engine, bool draw) {
  if (!enabled()) return "";
  write_timeseries();
  write_series();
  if (!draw || last_snapshot_.empty() || last_snapshot_steps_ != engine.steps_done()) return "";
  return picture_of_snapshot(last_snapshot_);
}

std::string RunOutput::picture_of_snapshot(const std::string& path) {
  if (!enabled()) return "";
  const StateRecord counters = read_snapshot_header(path).counters; // its dimension and steps
  const PictureRows rows = [&](const std::function<void(const StateRecord&)>& visit) {
    read_fields_in_pieces(path, snapshot_piece_rows, [&](const StateRecord& piece) {
      visit(piece);
      return true;
    });
  };
  return draw(rows, counters.dimension, counters.steps, counters.signed_steps);
}

std::string RunOutput::picture(const StateRecord& state) {
  if (!enabled()) return "";
  const PictureRows rows = [&](const std::function<void(const StateRecord&)>& visit) { visit(state); };
  return draw(rows, state.dimension, state.steps, state.signed_steps);
}

std::string RunOutput::draw(const PictureRows& rows, int dimension, long long steps, long long signed_steps) const {
  char name[64];
  std::snprintf(name, sizeof name, "_%09lld_", steps);
  const std::string path =
      (std::filesystem::path(directory_) / (scene_.name + name + scene_.picture_field + ".png")).string();
  PictureFrame frame = picture_frame(scene_);
  // u - U against the flow the gas is driven to at this time (a ramped start).
  const double time = static_cast<double>(signed_steps) * scene_.time_step();
  frame.flow = frame.flow.at_fraction(FlowRamp{scene_.flow_ramp_time}.fraction(time));
  write_picture(path, rows, dimension, scene_.picture_field, frame);
  return path;
}

} // namespace revsph
