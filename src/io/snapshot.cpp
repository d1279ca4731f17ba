#include "revsph/io/snapshot.hpp"
#include "revsph/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <optional>
#include <sstream>
#include <hdf5.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace revsph {

namespace {

// The temporary name a file is written under before its rename.
std::string temporary_name(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long long>(getpid()));
}

void fsync_path(const std::string& path) {
  if (FILE* file = std::fopen(path.c_str(), "rb")) {
    fsync(fileno(file));
    std::fclose(file);
  }
}

void check(herr_t status, const char* what) {
  if (status < 0) throw std::runtime_error(std::string("HDF5 error: ") + what);
}

hid_t check_id(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("HDF5 error: ") + what);
  return id;
}

// RAII for an HDF5 identifier.
struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t value, herr_t (*closer)(hid_t)) : id(value), close(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  operator hid_t() const { return id; }
};

void silence_hdf5() {
  static bool done = false;
  if (!done) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    done = true;
  }
}

// ---- writing ----

void attribute_string(hid_t object, const char* name, const std::string& value) {
  Handle type(check_id(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(type, value.empty() ? 1 : value.size()), "string size");
  check(H5Tset_strpad(type, H5T_STR_NULLPAD), "string pad");
  Handle space(check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle attribute(check_id(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
  const std::string stored = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attribute, type, stored.data()), name);
}

// A fixed-length string dataset: unlike an attribute, no 64 KiB limit.
void dataset_string(hid_t object, const char* name, const std::string& value) {
  Handle type(check_id(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(type, value.empty() ? 1 : value.size()), "string size");
  check(H5Tset_strpad(type, H5T_STR_NULLPAD), "string pad");
  Handle space(check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle set(check_id(H5Dcreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Dclose);
  const std::string stored = value.empty() ? std::string(1, '\0') : value;
  check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data()), name);
}

template <class T>
void attribute_number(hid_t object, const char* name, hid_t type, const T* values, hsize_t count) {
  Handle space(check_id(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), "space"), H5Sclose);
  Handle attribute(check_id(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
  check(H5Awrite(attribute, type, values), name);
}

void attribute_int(hid_t object, const char* name, long long value) {
  attribute_number(object, name, H5T_NATIVE_LLONG, &value, 1);
}
void attribute_double(hid_t object, const char* name, double value) {
  attribute_number(object, name, H5T_NATIVE_DOUBLE, &value, 1);
}

// A dataset of `rows` x `columns` (one dimension when columns is 1),
// written a piece of rows at a time.
class RowDataset {
public:
  RowDataset(hid_t group, const char* name, hid_t memory_type, hid_t file_type, hsize_t rows, hsize_t columns,
             const char* units)
      : name_(name), memory_type_(memory_type), columns_(columns),
        set_(create(group, name, file_type, rows, columns), H5Dclose) {
    if (units) attribute_string(set_, "units", units);
  }
  // Rows [first, first + count) from `values` (count x columns, row-major).
  template <class T>
  void write(hsize_t first, hsize_t count, const T* values) {
    if (count == 0) return;
    const int rank = columns_ == 1 ? 1 : 2;
    const hsize_t start[2] = {first, 0}, size[2] = {count, columns_};
    Handle file_space(check_id(H5Dget_space(set_), "space"), H5Sclose);
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, size, nullptr), name_);
    Handle memory_space(check_id(H5Screate_simple(rank, size, nullptr), "space"), H5Sclose);
    check(H5Dwrite(set_, memory_type_, memory_space, file_space, H5P_DEFAULT, values), name_);
  }
  template <class T>
  void write(hsize_t first, const std::vector<T>& values) {
    write(first, values.size() / columns_, values.data());
  }
  hsize_t columns() const { return columns_; }

private:
  static hid_t create(hid_t group, const char* name, hid_t file_type, hsize_t rows, hsize_t columns) {
    const hsize_t dims[2] = {rows, columns};
    Handle space(check_id(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), "space"), H5Sclose);
    return check_id(H5Dcreate2(group, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
  }
  const char* name_;
  hid_t memory_type_;
  hsize_t columns_;
  Handle set_;
};

// A byte dataset of a length not known in advance, appended to piece by
// piece (chunked, extendible).
class AppendedBytes {
public:
  AppendedBytes(hid_t group, const char* name, const char* units) : name_(name), set_(create(group, name), H5Dclose) {
    attribute_string(set_, "units", units);
  }
  void append(const std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    const hsize_t first = size_, count = bytes.size();
    size_ += count;
    check(H5Dset_extent(set_, &size_), name_);
    Handle file_space(check_id(H5Dget_space(set_), "space"), H5Sclose);
    check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &first, nullptr, &count, nullptr), name_);
    Handle memory_space(check_id(H5Screate_simple(1, &count, nullptr), "space"), H5Sclose);
    check(H5Dwrite(set_, H5T_NATIVE_UINT8, memory_space, file_space, H5P_DEFAULT, bytes.data()), name_);
  }
  hsize_t size() const { return size_; }

private:
  static hid_t create(hid_t group, const char* name) {
    const hsize_t dims = 0, most = H5S_UNLIMITED, chunk = hsize_t(1) << 16;
    Handle space(check_id(H5Screate_simple(1, &dims, &most), "space"), H5Sclose);
    Handle properties(check_id(H5Pcreate(H5P_DATASET_CREATE), "properties"), H5Pclose);
    check(H5Pset_chunk(properties, 1, &chunk), name);
    return check_id(H5Dcreate2(group, name, H5T_STD_U8LE, space, H5P_DEFAULT, properties, H5P_DEFAULT), name);
  }
  const char* name_;
  Handle set_;
  hsize_t size_ = 0;
};

// A whole dataset at once (the conveyor's tables).
template <class T>
void dataset(hid_t group, const char* name, hid_t memory_type, hid_t file_type, const std::vector<T>& values,
             hsize_t rows, hsize_t columns, const char* units) {
  RowDataset set(group, name, memory_type, file_type, rows, columns, units);
  set.write(0, rows, values.data());
}

Handle group_named(hid_t file, const char* name) {
  return Handle(check_id(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Gclose);
}

// The file's attributes: what the snapshot is, the scene and program that
// wrote it, and the lattice, step and time to continue from.
void write_attributes(hid_t file, const StateRecord& state, std::size_t particles, const SnapshotMetadata& metadata) {
  attribute_string(file, "format", "revsph-snapshot");
  attribute_int(file, "format_version", snapshot_format_version);
  attribute_string(file, "case", metadata.case_name);
  attribute_string(file, "scene_source", metadata.scene_source);
  dataset_string(file, "scene_toml", metadata.scene_toml);
  attribute_string(file, "scene_overrides", metadata.scene_overrides);
  attribute_string(file, "program_version", metadata.program_version);
  attribute_string(file, "git_commit", metadata.git_commit);
  attribute_string(file, "state_hash", metadata.state_hash);
  attribute_string(file, "phase_space_hash", metadata.phase_space_hash);
  attribute_int(file, "density_is_state", state.density_is_state ? 1 : 0);
  attribute_string(file, "run_id", metadata.run_id);
  // double_double values are stored rounded to double: the engine's hash
  // (over both halves) cannot be recomputed from them, this one can (the
  // record is then whole: write_snapshot from rows refuses this width).
  if (state.width == Width::double_double) attribute_string(file, "stored_state_hash", hex64(phase_space_hash(state)));
  attribute_int(file, "dimension", state.dimension);
  attribute_string(file, "lattice_width", width_name(state.width));
  attribute_int(file, "lattice_bits", is_floating(state.width) ? 0 : width_bits(state.width));
  attribute_int(file, "position_quantum_exponent", state.quanta.position_exponent);
  attribute_int(file, "momentum_quantum_exponent", state.quanta.momentum_exponent);
  attribute_int(file, "steps", state.steps);
  attribute_int(file, "signed_steps", state.signed_steps);
  attribute_int(file, "direction", state.direction);
  attribute_double(file, "energy_reference", state.energy_reference);
  attribute_double(file, "energy_scale", state.energy_scale);
  attribute_int(file, "particles", static_cast<long long>(particles));
  attribute_double(file, "time", metadata.time);
  attribute_double(file, "dt", metadata.dt);
  attribute_number(file, "box_lower", H5T_NATIVE_DOUBLE, metadata.box_lower.data(), 3);
}

// The particle datasets of a snapshot, in id order, written a piece of
// rows at a time:
//   /state      the exact positions and momenta, (n, dim) each (128-bit
//               values as a signed high and an unsigned low 64-bit column);
//   /particles  ids, kinds and the per-particle constants;
//   /sponge     the dissipation buffers by id, each a little-endian byte
//               string, concatenated, with n + 1 offsets into the bytes;
//   /fields     for viewing: x and v always with 3 columns (z = 0 in 2D) for XDMF.
// Which of them a state has (a gas's T and theta, the buffers) is read
// from the first piece.
class ParticleDatasets {
public:
  ParticleDatasets(hid_t file, const StateRecord& header, const StateRecord& first_piece, std::size_t particles)
      : dimension_(header.dimension), state_(group_named(file, "state")), particles_(group_named(file, "particles")),
        fields_(group_named(file, "fields")) {
    const hsize_t n = particles, dim = static_cast<hsize_t>(dimension_);
    const Width width = header.width;
    if (is_floating(width)) {
      const auto same = [](double value) { return value; };
      add(state_, "position", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, dim, "m from box_lower",
          axes(&StateRecord::position_real, same, reals_));
      add(state_, "momentum", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, dim, "kg m/s",
          axes(&StateRecord::momentum_real, same, reals_));
    } else if (width_bits(width) <= 64) {
      const auto narrow = [](int128 v) { return static_cast<std::int64_t>(v); };
      add(state_, "position", H5T_NATIVE_INT64, H5T_STD_I64LE, n, dim, "dq = 2^position_quantum_exponent m, from box_lower",
          axes(&StateRecord::position, narrow, integers_));
      add(state_, "momentum", H5T_NATIVE_INT64, H5T_STD_I64LE, n, dim, "dp = 2^momentum_quantum_exponent kg m/s",
          axes(&StateRecord::momentum, narrow, integers_));
    } else {
      // 128-bit values as a signed high and an unsigned low 64-bit column.
      const auto high = [](int128 v) { return static_cast<std::int64_t>(v >> 64); };
      const auto low = [](int128 v) { return static_cast<std::uint64_t>(v); };
      add(state_, "position_high", H5T_NATIVE_INT64, H5T_STD_I64LE, n, dim, nullptr, axes(&StateRecord::position, high, integers_));
      add(state_, "position_low", H5T_NATIVE_UINT64, H5T_STD_U64LE, n, dim, nullptr, axes(&StateRecord::position, low, unsigned_));
      add(state_, "momentum_high", H5T_NATIVE_INT64, H5T_STD_I64LE, n, dim, nullptr, axes(&StateRecord::momentum, high, integers_));
      add(state_, "momentum_low", H5T_NATIVE_UINT64, H5T_STD_U64LE, n, dim, nullptr, axes(&StateRecord::momentum, low, unsigned_));
    }
    add(particles_, "id", H5T_NATIVE_INT64, H5T_STD_I64LE, n, 1, nullptr, column(&StateRecord::id));
    add(particles_, "kind", H5T_NATIVE_UINT8, H5T_STD_U8LE, n, 1, "0 fluid, 1 wall", column(&StateRecord::kind));
    add(particles_, "mass", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, dimension_ == 2 ? "kg per m of depth" : "kg", column(&StateRecord::mass));
    add(particles_, "constant", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "rho0 kg/m^3 (liquid) or K (ideal gas)",
        column(&StateRecord::constant));
    if (!first_piece.sponge_buffer_x.empty()) {
      sponge_.emplace(check_id(H5Gcreate2(file, "sponge", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "sponge"), H5Gclose);
      add_buffers(n, "buffer_x", "buffer_x_offsets", &StateRecord::sponge_buffer_x, buffer_bytes_[0]);
      add_buffers(n, "buffer_z", "buffer_z_offsets", &StateRecord::sponge_buffer_z, buffer_bytes_[1]);
      attribute_int(*sponge_, "damped_particle_steps", header.damped_particle_steps);
    }
    const auto same = [](double value) { return value; };
    add(fields_, "x", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 3, "m", axes(&StateRecord::x, same, reals_));
    add(fields_, "v", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 3, "m/s", axes(&StateRecord::v, same, reals_));
    add(fields_, "speed", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "m/s", [this](RowDataset& set, const StateRecord& piece, hsize_t first) {
      reals_.assign(piece.size(), 0.0);
      for (std::size_t i = 0; i < piece.size(); ++i) {
        double s2 = 0;
        for (int axis = 0; axis < dimension_; ++axis) s2 += piece.v[axis][i] * piece.v[axis][i];
        reals_[i] = std::sqrt(s2);
      }
      set.write(first, reals_);
    });
    add(fields_, "rho", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "kg/m^3", column(&StateRecord::density));
    add(fields_, "P", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "Pa", column(&StateRecord::pressure));
    if (!first_piece.temperature.empty()) {
      add(fields_, "T", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "K", column(&StateRecord::temperature));
      add(fields_, "theta", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "K", column(&StateRecord::potential_temperature));
    }
    add(fields_, "kind", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, 1, "0 fluid, 1 wall", [this](RowDataset& set, const StateRecord& piece, hsize_t first) {
      reals_.assign(piece.kind.begin(), piece.kind.end());
      set.write(first, reals_);
    });
  }

  // The rows of `piece` as ids [first, first + piece.size()).
  void write(const StateRecord& piece, std::size_t first) {
    for (Dataset& dataset : datasets_) dataset.write(dataset.set, piece, first);
  }

private:
  // A dataset and how a piece's rows go into it.
  using Writer = std::function<void(RowDataset& set, const StateRecord& piece, hsize_t first)>;
  struct Dataset {
    Dataset(hid_t group, const char* name, hid_t memory_type, hid_t file_type, hsize_t rows, hsize_t columns,
            const char* units, Writer writer)
        : set(group, name, memory_type, file_type, rows, columns, units), write(std::move(writer)) {}
    RowDataset set;
    Writer write;
  };
  void add(hid_t group, const char* name, hid_t memory_type, hid_t file_type, hsize_t rows, hsize_t columns,
           const char* units, Writer write) {
    datasets_.emplace_back(group, name, memory_type, file_type, rows, columns, units, std::move(write));
  }
  // A per-particle column of the record, written as it is.
  template <class T>
  static Writer column(std::vector<T> StateRecord::*values) {
    return [values](RowDataset& set, const StateRecord& piece, hsize_t first) { set.write(first, piece.*values); };
  }
  // Per-axis columns of the record, each value converted, interleaved into
  // (rows, columns) through `scratch` (kept between pieces); the columns
  // beyond the dimension stay 0.
  template <class Value, class Convert, class T>
  Writer axes(std::array<std::vector<Value>, 3> StateRecord::*values, Convert convert, std::vector<T>& scratch) {
    return [this, values, convert, &scratch](RowDataset& set, const StateRecord& piece, hsize_t first) {
      const std::size_t n = piece.size(), columns = set.columns();
      scratch.assign(n * columns, T(0));
      for (std::size_t i = 0; i < n; ++i) {
        for (int axis = 0; axis < dimension_; ++axis) scratch[i * columns + axis] = convert((piece.*values)[axis][i]);
      }
      set.write(first, scratch);
    };
  }
  // A buffer column: the bytes appended, and each particle's end offset
  // (offset 0, the first start, written here).
  void add_buffers(hsize_t n, const char* bytes_name, const char* offsets_name,
                   std::vector<InformationBuffer> StateRecord::*buffers, std::optional<AppendedBytes>& bytes) {
    bytes.emplace(*sponge_, bytes_name, "little-endian unsigned integers");
    add(*sponge_, offsets_name, H5T_NATIVE_UINT64, H5T_STD_U64LE, n + 1, 1, "byte offsets, n + 1",
        [buffers, &bytes](RowDataset& set, const StateRecord& piece, hsize_t first) {
          std::vector<std::uint8_t> joined;
          std::vector<std::uint64_t> offsets;
          offsets.reserve((piece.*buffers).size());
          std::uint64_t at = bytes->size();
          for (const InformationBuffer& buffer : piece.*buffers) {
            const std::vector<std::uint8_t> own = buffer.to_bytes();
            joined.insert(joined.end(), own.begin(), own.end());
            at += own.size();
            offsets.push_back(at);
          }
          bytes->append(joined);
          set.write(first + 1, offsets);
        });
    const std::uint64_t zero = 0;
    datasets_.back().set.write(0, 1, &zero);
  }

  int dimension_;
  Handle state_, particles_, fields_;
  std::optional<Handle> sponge_;
  std::array<std::optional<AppendedBytes>, 2> buffer_bytes_;
  std::deque<Dataset> datasets_; // in the file's order (a deque: a dataset holds its handle and never moves)
  std::vector<double> reals_; // a piece's interleaved rows, kept between pieces
  std::vector<std::int64_t> integers_;
  std::vector<std::uint64_t> unsigned_;
};

// /conveyor: the conveyed walls' calibration (ConveyorTable), by id and by
// layer x column.
void write_conveyor(hid_t file, const ConveyorTable& table) {
  Handle group = group_named(file, "conveyor");
  attribute_double(group, "column_spacing", table.spacing);
  attribute_int(group, "columns", static_cast<long long>(table.columns));
  const hsize_t n = table.row_of.size();
  dataset(group, "row", H5T_NATIVE_UINT32, H5T_STD_U32LE, table.row_of, n, 1, "layer of each particle, by id");
  dataset(group, "column", H5T_NATIVE_UINT32, H5T_STD_U32LE, table.column_of, n, 1, "column of each particle, by id");
  const hsize_t rows = table.rows();
  dataset(group, "mass", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, table.mass, rows, table.columns, "kg per m of depth (2D) or kg");
  dataset(group, "constant", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, table.constant, rows, table.columns,
          "rho0 kg/m^3 (liquid) or K (ideal gas)");
}

// Everything of a snapshot: the attributes, the particles' datasets from
// `rows` in pieces of `piece_rows`, the conveyor's calibration.
void write_contents(hid_t file, const StateRecord& header, std::size_t particles, const SnapshotRows& rows,
                    const SnapshotMetadata& metadata) {
  write_attributes(file, header, particles, metadata);
  const std::size_t piece_rows = std::max<std::size_t>(1, rows.piece_rows);
  const StateRecord* piece = &rows.rows(0, std::min(particles, piece_rows));
  ParticleDatasets datasets(file, header, *piece, particles);
  for (std::size_t first = 0; first < particles; first += piece_rows) {
    const std::size_t end = std::min(particles, first + piece_rows);
    if (first > 0) piece = &rows.rows(first, end);
    if (piece->size() != end - first) throw std::logic_error("snapshot: a piece of rows of the wrong size");
    datasets.write(*piece, first);
  }
  if (!header.conveyor.empty()) write_conveyor(file, header.conveyor);
}

void write_file(const std::string& path, const StateRecord& header, std::size_t particles, const SnapshotRows& rows,
                const SnapshotMetadata& metadata) {
  silence_hdf5();
  const std::string temporary = temporary_name(path);
  try {
    Handle file(check_id(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create"), H5Fclose);
    write_contents(file, header, particles, rows, metadata);
    check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush");
  } catch (const std::runtime_error& error) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": " + error.what());
  }
  fsync_path(temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

// ---- reading ----

struct Reader {
  const std::string& path;
  hid_t file;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path + ": " + what); }

  bool has_attribute(const char* name) const { return H5Aexists(file, name) > 0; }

  std::string text(const char* name) const {
    if (!has_attribute(name)) fail(std::string("missing attribute ") + name + " (not a revsph snapshot?)");
    Handle attribute(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    if (attribute < 0) fail(std::string("cannot read attribute ") + name);
    Handle type(H5Aget_type(attribute), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0) fail(std::string("attribute ") + name + " is not a string");
    std::size_t size = H5Tget_size(type);
    std::string value(size, '\0');
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memory, size);
    H5Tset_strpad(memory, H5T_STR_NULLPAD);
    if (H5Aread(attribute, memory, value.data()) < 0) fail(std::string("cannot read attribute ") + name);
    while (!value.empty() && value.back() == '\0') value.pop_back();
    return value;
  }

  // A string dataset (version 2 keeps the scene text in one).
  std::string text_dataset(const char* name) const {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) fail(std::string("missing dataset ") + name);
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    if (set < 0) fail(std::string("cannot open dataset ") + name);
    Handle type(H5Dget_type(set), H5Tclose);
    Handle space(H5Dget_space(set), H5Sclose);
    if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0 || H5Sget_simple_extent_npoints(space) != 1) {
      fail(std::string("dataset ") + name + " is not a string");
    }
    const std::size_t size = H5Tget_size(type);
    if (size > max_scene_bytes + 1) fail(std::string("dataset ") + name + " is longer than a scene may be");
    std::string value(size, '\0');
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memory, size);
    H5Tset_strpad(memory, H5T_STR_NULLPAD);
    if (H5Dread(set, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.data()) < 0) fail(std::string("cannot read dataset ") + name);
    while (!value.empty() && value.back() == '\0') value.pop_back();
    return value;
  }

  template <class T>
  void numbers(const char* name, hid_t memory_type, T* out, hsize_t count) const {
    if (!has_attribute(name)) fail(std::string("missing attribute ") + name);
    Handle attribute(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    Handle space(H5Aget_space(attribute), H5Sclose);
    if (attribute < 0 || H5Sget_simple_extent_npoints(space) != static_cast<hssize_t>(count)) fail(std::string("attribute ") + name + " has the wrong size");
    if (H5Aread(attribute, memory_type, out) < 0) fail(std::string("cannot read attribute ") + name);
  }
  long long integer(const char* name) const {
    long long value = 0;
    numbers(name, H5T_NATIVE_LLONG, &value, 1);
    return value;
  }
  double real(const char* name) const {
    double value = 0;
    numbers(name, H5T_NATIVE_DOUBLE, &value, 1);
    return value;
  }
  bool has_link(const char* name) const { return H5Lexists(file, name, H5P_DEFAULT) > 0; }
  double group_real(const char* group_name, const char* name) const {
    Handle group(H5Gopen2(file, group_name, H5P_DEFAULT), H5Gclose);
    if (group < 0 || H5Aexists(group, name) <= 0) fail(std::string("missing attribute ") + group_name + "/" + name);
    Handle attribute(H5Aopen(group, name, H5P_DEFAULT), H5Aclose);
    double value = 0;
    if (attribute < 0 || H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) < 0) fail(std::string("cannot read attribute ") + group_name + "/" + name);
    return value;
  }
  long long group_integer(const char* group_name, const char* name) const {
    Handle group(H5Gopen2(file, group_name, H5P_DEFAULT), H5Gclose);
    if (group < 0 || H5Aexists(group, name) <= 0) fail(std::string("missing attribute ") + group_name + "/" + name);
    Handle attribute(H5Aopen(group, name, H5P_DEFAULT), H5Aclose);
    long long value = 0;
    if (attribute < 0 || H5Aread(attribute, H5T_NATIVE_LLONG, &value) < 0) fail(std::string("cannot read attribute ") + group_name + "/" + name);
    return value;
  }
  // n buffers from their concatenated bytes and n + 1 offsets.
  std::vector<InformationBuffer> buffers(const char* bytes_name, const char* offsets_name, hsize_t n) const {
    const auto offsets = data<std::uint64_t>(offsets_name, H5T_NATIVE_UINT64, n + 1, 1);
    const std::uint64_t size = offsets.back();
    const auto bytes = data<std::uint8_t>(bytes_name, H5T_NATIVE_UINT8, size, 1);
    std::vector<InformationBuffer> out(n);
    for (hsize_t i = 0; i < n; ++i) {
      if (offsets[i] > offsets[i + 1] || offsets[i + 1] > size) fail(std::string("dataset ") + offsets_name + " is not a list of offsets");
      out[i] = InformationBuffer::from_bytes(std::span<const std::uint8_t>(bytes.data() + offsets[i], offsets[i + 1] - offsets[i]));
    }
    return out;
  }

  // The number of values a dataset holds.
  hsize_t extent(const char* name) const {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) fail(std::string("missing dataset ") + name);
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    if (set < 0) fail(std::string("cannot open dataset ") + name);
    Handle space(H5Dget_space(set), H5Sclose);
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    if (points < 0) fail(std::string("cannot read the shape of dataset ") + name);
    return static_cast<hsize_t>(points);
  }

  // A whole (rows, columns) dataset.
  template <class T>
  std::vector<T> data(const char* name, hid_t memory_type, hsize_t rows, hsize_t columns) const {
    std::vector<T> values;
    data_rows(name, memory_type, rows, columns, 0, rows, values);
    return values;
  }
  // Rows [first, first + count) of a (rows, columns) dataset, into `values`.
  template <class T>
  void data_rows(const char* name, hid_t memory_type, hsize_t rows, hsize_t columns, hsize_t first, hsize_t count,
                 std::vector<T>& values) const {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) fail(std::string("missing dataset ") + name);
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    if (set < 0) fail(std::string("cannot open dataset ") + name);
    Handle space(H5Dget_space(set), H5Sclose);
    if (H5Sget_simple_extent_npoints(space) != static_cast<hssize_t>(rows * columns)) {
      fail(std::string("dataset ") + name + " has the wrong shape");
    }
    values.resize(count * columns);
    if (count == 0) return;
    const int rank = columns == 1 ? 1 : 2;
    const hsize_t start[2] = {first, 0}, size[2] = {count, columns};
    Handle memory_space(H5Screate_simple(rank, size, nullptr), H5Sclose);
    if (H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, size, nullptr) < 0 ||
        H5Dread(set, memory_type, memory_space, space, H5P_DEFAULT, values.data()) < 0) {
      fail(std::string("cannot read dataset ") + name + " (truncated or corrupted file?)");
    }
  }
};

} // namespace

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = temporary_name(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temporary + ": cannot write");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(temporary + ": write failed");
  }
  fsync_path(temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

void write_snapshot(const std::string& path, const StateRecord& state, const SnapshotMetadata& metadata) {
  // The record is its own rows, in one piece.
  const SnapshotRows rows{state.size(), [&](std::size_t, std::size_t) -> const StateRecord& { return state; }};
  write_file(path, state, state.size(), rows, metadata);
}

void write_snapshot(const std::string& path, const StateRecord& header, std::size_t particles, const SnapshotRows& rows,
                    const SnapshotMetadata& metadata) {
  if (header.width == Width::double_double) throw std::logic_error("snapshot: double_double is written from a whole record");
  write_file(path, header, particles, rows, metadata);
}

namespace {

// The file attributes that describe the run: scene, program, time.
void read_metadata(const Reader& reader, long long version, SnapshotMetadata& meta) {
  meta.case_name = reader.text("case");
  meta.scene_source = reader.text("scene_source");
  // Version 1 kept the scene text in an attribute (at most 64 KiB).
  meta.scene_toml = version == 1 ? reader.text("scene_toml") : reader.text_dataset("scene_toml");
  meta.scene_overrides = reader.text("scene_overrides");
  meta.program_version = reader.text("program_version");
  meta.git_commit = reader.text("git_commit");
  meta.state_hash = reader.text("state_hash");
  // Before version 3 the recorded state_hash was the phase-space hash.
  meta.phase_space_hash = version >= 3 ? reader.text("phase_space_hash") : meta.state_hash;
  if (reader.has_attribute("run_id")) meta.run_id = reader.text("run_id");
  meta.time = reader.real("time");
  meta.dt = reader.real("dt");
  reader.numbers("box_lower", H5T_NATIVE_DOUBLE, meta.box_lower.data(), 3);
}

// The lattice, counters and particle count of the state; returns the count.
hsize_t read_counters(const Reader& reader, StateRecord& state) {
  state.dimension = static_cast<int>(reader.integer("dimension"));
  if (state.dimension != 2 && state.dimension != 3) reader.fail("dimension must be 2 or 3");
  if (!parse_width(reader.text("lattice_width"), state.width)) reader.fail("unknown lattice_width");
  state.quanta.position_exponent = static_cast<int>(reader.integer("position_quantum_exponent"));
  state.quanta.momentum_exponent = static_cast<int>(reader.integer("momentum_quantum_exponent"));
  state.steps = reader.integer("steps");
  state.signed_steps = reader.integer("signed_steps");
  state.direction = static_cast<int>(reader.integer("direction"));
  if (state.direction != 1 && state.direction != -1) reader.fail("direction must be 1 or -1");
  state.density_is_state = reader.has_attribute("density_is_state") && reader.integer("density_is_state") != 0;
  // Optional: snapshots written before the energy check lack them (NaN).
  if (reader.has_attribute("energy_reference")) state.energy_reference = reader.real("energy_reference");
  if (reader.has_attribute("energy_scale")) state.energy_scale = reader.real("energy_scale");
  const long long particles = reader.integer("particles");
  if (particles < 0 || particles > (1LL << 32)) reader.fail("particle count out of range");
  return static_cast<hsize_t>(particles);
}

// /particles and the viewing fields the record keeps, of the rows
// [first, first + count) of n (record row i is id first + i): the masses
// and constants too with `constants`. `x`, `v`: buffers for the 3-column
// fields, kept by a caller that reads piece by piece.
void read_particles_and_fields(const Reader& reader, hsize_t n, hsize_t first, hsize_t count, bool constants,
                               StateRecord& state, std::vector<double>& x, std::vector<double>& v) {
  reader.data_rows("particles/id", H5T_NATIVE_INT64, n, 1, first, count, state.id);
  reader.data_rows("particles/kind", H5T_NATIVE_UINT8, n, 1, first, count, state.kind);
  if (constants) {
    reader.data_rows("particles/mass", H5T_NATIVE_DOUBLE, n, 1, first, count, state.mass);
    reader.data_rows("particles/constant", H5T_NATIVE_DOUBLE, n, 1, first, count, state.constant);
  }
  reader.data_rows("fields/rho", H5T_NATIVE_DOUBLE, n, 1, first, count, state.density);
  reader.data_rows("fields/P", H5T_NATIVE_DOUBLE, n, 1, first, count, state.pressure);
  reader.data_rows("fields/x", H5T_NATIVE_DOUBLE, n, 3, first, count, x);
  reader.data_rows("fields/v", H5T_NATIVE_DOUBLE, n, 3, first, count, v);
  for (int axis = 0; axis < state.dimension; ++axis) {
    state.x[axis].resize(count);
    state.v[axis].resize(count);
    for (hsize_t i = 0; i < count; ++i) {
      state.x[axis][i] = x[i * 3 + axis];
      state.v[axis][i] = v[i * 3 + axis];
    }
  }
}

// Row-major (n, dim) columns into per-axis vectors: 64-bit values, or a
// signed high and an unsigned low half of 128-bit ones.
void split_columns(const std::vector<std::int64_t>& high, const std::vector<std::uint64_t>* low, hsize_t n, int dim,
                   std::array<std::vector<int128>, 3>& out) {
  for (int axis = 0; axis < dim; ++axis) {
    out[axis].resize(n);
    for (hsize_t i = 0; i < n; ++i) {
      const std::int64_t h = high[i * dim + axis];
      out[axis][i] = low ? static_cast<int128>(static_cast<unsigned __int128>(static_cast<int128>(h)) << 64 | (*low)[i * dim + axis])
                         : static_cast<int128>(h);
    }
  }
}

// /state: the exact positions and momenta, in the layout of the width.
void read_state_group(const Reader& reader, hsize_t n, StateRecord& state) {
  const int dim = state.dimension;
  if (is_floating(state.width)) {
    auto q = reader.data<double>("state/position", H5T_NATIVE_DOUBLE, n, dim);
    auto p = reader.data<double>("state/momentum", H5T_NATIVE_DOUBLE, n, dim);
    for (int axis = 0; axis < dim; ++axis) {
      state.position_real[axis].resize(n);
      state.momentum_real[axis].resize(n);
      for (hsize_t i = 0; i < n; ++i) {
        state.position_real[axis][i] = q[i * dim + axis];
        state.momentum_real[axis][i] = p[i * dim + axis];
      }
    }
  } else if (width_bits(state.width) <= 64) {
    split_columns(reader.data<std::int64_t>("state/position", H5T_NATIVE_INT64, n, dim), nullptr, n, dim, state.position);
    split_columns(reader.data<std::int64_t>("state/momentum", H5T_NATIVE_INT64, n, dim), nullptr, n, dim, state.momentum);
  } else {
    auto position_low = reader.data<std::uint64_t>("state/position_low", H5T_NATIVE_UINT64, n, dim);
    auto momentum_low = reader.data<std::uint64_t>("state/momentum_low", H5T_NATIVE_UINT64, n, dim);
    split_columns(reader.data<std::int64_t>("state/position_high", H5T_NATIVE_INT64, n, dim), &position_low, n, dim, state.position);
    split_columns(reader.data<std::int64_t>("state/momentum_high", H5T_NATIVE_INT64, n, dim), &momentum_low, n, dim, state.momentum);
  }
}

// /conveyor, when the file has one (snapshots of scenes without terrain,
// and older ones, do not).
void read_conveyor(const Reader& reader, hsize_t n, ConveyorTable& table) {
  if (!reader.has_link("conveyor")) return;
  table.spacing = reader.group_real("conveyor", "column_spacing");
  const long long columns = reader.group_integer("conveyor", "columns");
  if (columns <= 0 || columns > (1LL << 32)) reader.fail("conveyor/columns out of range");
  table.columns = static_cast<std::size_t>(columns);
  table.row_of = reader.data<std::uint32_t>("conveyor/row", H5T_NATIVE_UINT32, n, 1);
  table.column_of = reader.data<std::uint32_t>("conveyor/column", H5T_NATIVE_UINT32, n, 1);
  const hsize_t rows = reader.extent("conveyor/mass") / table.columns;
  table.mass = reader.data<double>("conveyor/mass", H5T_NATIVE_DOUBLE, rows, table.columns);
  table.constant = reader.data<double>("conveyor/constant", H5T_NATIVE_DOUBLE, rows, table.columns);
  const std::string defect = table.defect(n);
  if (!defect.empty()) reader.fail("conveyor: " + defect);
}

// The hashes of the data read against those recorded: the phase-space hash
// (for double_double, the stored_state_hash over the values as stored),
// then for version 3 on the lattice the state hash over everything read,
// the scene's canonical form included. Older files get their state hash
// computed here.
void verify_hashes(const Reader& reader, long long version, const StateRecord& state, SnapshotMetadata& meta) {
  const std::uint64_t phase_space = phase_space_hash(state);
  const std::string recomputed = hex64(phase_space);
  if (state.width == Width::double_double) {
    if (!reader.has_attribute("stored_state_hash")) {
      reader.fail("double_double snapshot without stored_state_hash: its data cannot be verified");
    }
    const std::string stored = reader.text("stored_state_hash");
    if (recomputed != stored) {
      reader.fail("state hash " + recomputed + " of the data read differs from the recorded " + stored + " (corrupted file)");
    }
    return;
  }
  if (recomputed != meta.phase_space_hash) {
    reader.fail("phase-space hash " + recomputed + " of the data read differs from the recorded " + meta.phase_space_hash +
                " (corrupted file)");
  }
  std::string scene;
  try {
    scene = canonical_scene_text(meta.scene_toml, meta.scene_source, override_lines(meta.scene_overrides));
  } catch (const InputError& error) {
    reader.fail(std::string("its scene cannot be read: ") + error.what());
  }
  const std::string full = hex64(state_hash_of(state, phase_space, meta.dt, scene));
  if (version < 3) {
    meta.state_hash = full;
  } else if (full != meta.state_hash) {
    reader.fail("state hash " + full + " of the data read (particle constants, lattice, dt, scene and the rest) differs "
                "from the recorded " + meta.state_hash + " (altered or corrupted file)");
  }
}

} // namespace

std::vector<std::string> override_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

namespace {

// Opens the file at `path` read-only as a revsph snapshot of a version this
// program reads and gives body(reader, version) its reader; throws
// InputError "path: what" for a file that is none.
template <class Body>
auto with_snapshot_file(const std::string& path, Body&& body) {
  silence_hdf5();
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) throw InputError(path + ": cannot open the snapshot file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file (truncated or corrupted?)");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file < 0) throw InputError(path + ": cannot open as HDF5 (truncated or corrupted?)");
  const Reader reader{path, file};
  if (reader.text("format") != "revsph-snapshot") reader.fail("not a revsph snapshot (format attribute)");
  const long long version = reader.integer("format_version");
  if (version < 1 || version > snapshot_format_version) {
    reader.fail("snapshot format version " + std::to_string(version) + ", this program reads 1 to " + std::to_string(snapshot_format_version));
  }
  return body(reader, version);
}

} // namespace

void read_fields_in_pieces(const std::string& path, std::size_t piece_rows, const std::function<bool(const StateRecord&)>& visit) {
  with_snapshot_file(path, [&](const Reader& reader, long long) {
    StateRecord piece;
    const hsize_t n = read_counters(reader, piece);
    if (n == 0) { // one empty piece, for the counters
      visit(piece);
      return;
    }
    std::vector<double> x, v;
    const std::size_t rows = std::max<std::size_t>(1, piece_rows);
    for (hsize_t first = 0; first < n; first += rows) {
      const hsize_t count = std::min<hsize_t>(rows, n - first);
      read_particles_and_fields(reader, n, first, count, false, piece, x, v);
      if (!visit(piece)) return;
    }
  });
}

SnapshotHeader read_snapshot_header(const std::string& path) {
  return with_snapshot_file(path, [&](const Reader& reader, long long version) {
    SnapshotHeader header;
    read_metadata(reader, version, header.metadata);
    header.particles = static_cast<std::size_t>(read_counters(reader, header.counters));
    return header;
  });
}

Snapshot read_snapshot(const std::string& path) {
  return with_snapshot_file(path, [&](const Reader& reader, long long version) {
    Snapshot snapshot;
    StateRecord& state = snapshot.state;
    read_metadata(reader, version, snapshot.metadata);
    const hsize_t n = read_counters(reader, state);
    {
      std::vector<double> x, v;
      read_particles_and_fields(reader, n, 0, n, true, state, x, v);
    }
    read_state_group(reader, n, state);
    for (hsize_t i = 0; i < n; ++i) {
      if (state.id[i] != static_cast<std::int64_t>(i)) reader.fail("particle ids are not 0..N-1 in order");
    }
    if (reader.has_link("sponge")) {
      state.sponge_buffer_x = reader.buffers("sponge/buffer_x", "sponge/buffer_x_offsets", n);
      state.sponge_buffer_z = reader.buffers("sponge/buffer_z", "sponge/buffer_z_offsets", n);
      state.damped_particle_steps = reader.group_integer("sponge", "damped_particle_steps");
    }
    read_conveyor(reader, n, state.conveyor);
    verify_hashes(reader, version, state, snapshot.metadata);
    return snapshot;
  });
}

} // namespace revsph
