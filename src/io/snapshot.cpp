#include "revsph/io/snapshot.hpp"
#include "revsph/scene.hpp"

#include <cstdio>
#include <fstream>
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

template <class T>
void dataset(hid_t group, const char* name, hid_t memory_type, hid_t file_type, const std::vector<T>& values,
             hsize_t rows, hsize_t columns, const char* units) {
  hsize_t dims[2] = {rows, columns};
  Handle space(check_id(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), "space"), H5Sclose);
  Handle set(check_id(H5Dcreate2(group, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Dclose);
  if (rows > 0) check(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
  if (units) attribute_string(set, "units", units);
}

// Interleaves per-axis columns into a row-major (rows, columns) array.
template <class T, class Source>
std::vector<T> rows_of(std::size_t rows, int columns, int used, Source&& source) {
  std::vector<T> out(rows * columns, T(0));
  for (std::size_t i = 0; i < rows; ++i) {
    for (int axis = 0; axis < used; ++axis) out[i * columns + axis] = source(axis, i);
  }
  return out;
}

// The reversible sponge's buffers, by id: each a little-endian byte string,
// concatenated, with n + 1 offsets into the bytes.
void write_buffers(hid_t group, const char* bytes_name, const char* offsets_name, const std::vector<InformationBuffer>& buffers) {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> offsets{0};
  offsets.reserve(buffers.size() + 1);
  for (const InformationBuffer& buffer : buffers) {
    const std::vector<std::uint8_t> own = buffer.to_bytes();
    bytes.insert(bytes.end(), own.begin(), own.end());
    offsets.push_back(bytes.size());
  }
  dataset(group, bytes_name, H5T_NATIVE_UINT8, H5T_STD_U8LE, bytes, bytes.size(), 1, "little-endian unsigned integers");
  dataset(group, offsets_name, H5T_NATIVE_UINT64, H5T_STD_U64LE, offsets, offsets.size(), 1, "byte offsets, n + 1");
}

void write_sponge_buffers(hid_t file, const StateRecord& state) {
  Handle group(check_id(H5Gcreate2(file, "sponge", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "sponge"), H5Gclose);
  write_buffers(group, "buffer_x", "buffer_x_offsets", state.sponge_buffer_x);
  write_buffers(group, "buffer_z", "buffer_z_offsets", state.sponge_buffer_z);
  attribute_int(group, "damped_particle_steps", state.damped_particle_steps);
}

// The file's attributes: what the snapshot is, the scene and program that
// wrote it, and the lattice, step and time to continue from.
void write_attributes(hid_t file, const StateRecord& state, const SnapshotMetadata& metadata) {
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
  // (over both halves) cannot be recomputed from them, this one can.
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
  attribute_int(file, "particles", static_cast<long long>(state.size()));
  attribute_double(file, "time", metadata.time);
  attribute_double(file, "dt", metadata.dt);
  attribute_number(file, "box_lower", H5T_NATIVE_DOUBLE, metadata.box_lower.data(), 3);
}

// /state: the exact positions and momenta, (n, dim) each.
void write_state_group(hid_t file, const StateRecord& state) {
  const std::size_t n = state.size();
  const int dim = state.dimension;
  Handle state_group(check_id(H5Gcreate2(file, "state", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "state"), H5Gclose);
  if (is_floating(state.width)) {
    auto q = rows_of<double>(n, dim, dim, [&](int a, std::size_t i) { return state.position_real[a][i]; });
    auto p = rows_of<double>(n, dim, dim, [&](int a, std::size_t i) { return state.momentum_real[a][i]; });
    dataset(state_group, "position", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, q, n, dim, "m from box_lower");
    dataset(state_group, "momentum", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, p, n, dim, "kg m/s");
  } else if (width_bits(state.width) <= 64) {
    auto q = rows_of<std::int64_t>(n, dim, dim, [&](int a, std::size_t i) { return static_cast<std::int64_t>(state.position[a][i]); });
    auto p = rows_of<std::int64_t>(n, dim, dim, [&](int a, std::size_t i) { return static_cast<std::int64_t>(state.momentum[a][i]); });
    dataset(state_group, "position", H5T_NATIVE_INT64, H5T_STD_I64LE, q, n, dim, "dq = 2^position_quantum_exponent m, from box_lower");
    dataset(state_group, "momentum", H5T_NATIVE_INT64, H5T_STD_I64LE, p, n, dim, "dp = 2^momentum_quantum_exponent kg m/s");
  } else {
    // 128-bit values as a signed high and an unsigned low 64-bit column.
    auto high = [](int128 v) { return static_cast<std::int64_t>(v >> 64); };
    auto low = [](int128 v) { return static_cast<std::uint64_t>(v); };
    dataset(state_group, "position_high", H5T_NATIVE_INT64, H5T_STD_I64LE,
            rows_of<std::int64_t>(n, dim, dim, [&](int a, std::size_t i) { return high(state.position[a][i]); }), n, dim, nullptr);
    dataset(state_group, "position_low", H5T_NATIVE_UINT64, H5T_STD_U64LE,
            rows_of<std::uint64_t>(n, dim, dim, [&](int a, std::size_t i) { return low(state.position[a][i]); }), n, dim, nullptr);
    dataset(state_group, "momentum_high", H5T_NATIVE_INT64, H5T_STD_I64LE,
            rows_of<std::int64_t>(n, dim, dim, [&](int a, std::size_t i) { return high(state.momentum[a][i]); }), n, dim, nullptr);
    dataset(state_group, "momentum_low", H5T_NATIVE_UINT64, H5T_STD_U64LE,
            rows_of<std::uint64_t>(n, dim, dim, [&](int a, std::size_t i) { return low(state.momentum[a][i]); }), n, dim, nullptr);
  }
}

// /particles: ids, kinds and the per-particle constants.
void write_particles_group(hid_t file, const StateRecord& state) {
  const std::size_t n = state.size();
  Handle particles(check_id(H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "particles"), H5Gclose);
  dataset(particles, "id", H5T_NATIVE_INT64, H5T_STD_I64LE, state.id, n, 1, nullptr);
  dataset(particles, "kind", H5T_NATIVE_UINT8, H5T_STD_U8LE, state.kind, n, 1, "0 fluid, 1 wall");
  dataset(particles, "mass", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, state.mass, n, 1, state.dimension == 2 ? "kg per m of depth" : "kg");
  dataset(particles, "constant", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, state.constant, n, 1, "rho0 kg/m^3 (liquid) or K (ideal gas)");
}

// /fields, for viewing: x and v always with 3 columns (z = 0 in 2D) for XDMF.
void write_fields_group(hid_t file, const StateRecord& state) {
  const std::size_t n = state.size();
  const int dim = state.dimension;
  Handle fields(check_id(H5Gcreate2(file, "fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "fields"), H5Gclose);
  dataset(fields, "x", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
          rows_of<double>(n, 3, dim, [&](int a, std::size_t i) { return state.x[a][i]; }), n, 3, "m");
  dataset(fields, "v", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE,
          rows_of<double>(n, 3, dim, [&](int a, std::size_t i) { return state.v[a][i]; }), n, 3, "m/s");
  std::vector<double> speed(n);
  for (std::size_t i = 0; i < n; ++i) {
    double s2 = 0;
    for (int axis = 0; axis < dim; ++axis) s2 += state.v[axis][i] * state.v[axis][i];
    speed[i] = std::sqrt(s2);
  }
  dataset(fields, "speed", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, speed, n, 1, "m/s");
  dataset(fields, "rho", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, state.density, n, 1, "kg/m^3");
  dataset(fields, "P", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, state.pressure, n, 1, "Pa");
  if (!state.temperature.empty()) {
    dataset(fields, "T", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, state.temperature, n, 1, "K");
    dataset(fields, "theta", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, state.potential_temperature, n, 1, "K");
  }
  std::vector<double> kind_field(state.kind.begin(), state.kind.end());
  dataset(fields, "kind", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, kind_field, n, 1, "0 fluid, 1 wall");
}

// /conveyor: the conveyed walls' calibration (ConveyorTable), by id and by
// layer x column.
void write_conveyor(hid_t file, const ConveyorTable& table) {
  Handle group(check_id(H5Gcreate2(file, "conveyor", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "conveyor"), H5Gclose);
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

void write_contents(hid_t file, const StateRecord& state, const SnapshotMetadata& metadata) {
  write_attributes(file, state, metadata);
  write_state_group(file, state);
  write_particles_group(file, state);
  if (!state.sponge_buffer_x.empty()) write_sponge_buffers(file, state);
  if (!state.conveyor.empty()) write_conveyor(file, state.conveyor);
  write_fields_group(file, state);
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

  template <class T>
  std::vector<T> data(const char* name, hid_t memory_type, hsize_t rows, hsize_t columns) const {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) fail(std::string("missing dataset ") + name);
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    if (set < 0) fail(std::string("cannot open dataset ") + name);
    Handle space(H5Dget_space(set), H5Sclose);
    if (H5Sget_simple_extent_npoints(space) != static_cast<hssize_t>(rows * columns)) {
      fail(std::string("dataset ") + name + " has the wrong shape");
    }
    std::vector<T> values(rows * columns);
    if (rows * columns > 0 && H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
      fail(std::string("cannot read dataset ") + name + " (truncated or corrupted file?)");
    }
    return values;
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
  silence_hdf5();
  const std::string temporary = temporary_name(path);
  try {
    Handle file(check_id(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create"), H5Fclose);
    write_contents(file, state, metadata);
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

// /particles and the viewing fields the record keeps.
void read_particles_and_fields(const Reader& reader, hsize_t n, StateRecord& state) {
  state.id = reader.data<std::int64_t>("particles/id", H5T_NATIVE_INT64, n, 1);
  state.kind = reader.data<std::uint8_t>("particles/kind", H5T_NATIVE_UINT8, n, 1);
  state.mass = reader.data<double>("particles/mass", H5T_NATIVE_DOUBLE, n, 1);
  state.constant = reader.data<double>("particles/constant", H5T_NATIVE_DOUBLE, n, 1);
  state.density = reader.data<double>("fields/rho", H5T_NATIVE_DOUBLE, n, 1);
  state.pressure = reader.data<double>("fields/P", H5T_NATIVE_DOUBLE, n, 1);
  auto x = reader.data<double>("fields/x", H5T_NATIVE_DOUBLE, n, 3);
  auto v = reader.data<double>("fields/v", H5T_NATIVE_DOUBLE, n, 3);
  for (int axis = 0; axis < state.dimension; ++axis) {
    state.x[axis].resize(n);
    state.v[axis].resize(n);
    for (hsize_t i = 0; i < n; ++i) {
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

Snapshot read_snapshot(const std::string& path) {
  silence_hdf5();
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) throw InputError(path + ": cannot open the snapshot file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file (truncated or corrupted?)");
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file < 0) throw InputError(path + ": cannot open as HDF5 (truncated or corrupted?)");
  Reader reader{path, file};
  if (reader.text("format") != "revsph-snapshot") reader.fail("not a revsph snapshot (format attribute)");
  const long long version = reader.integer("format_version");
  if (version < 1 || version > snapshot_format_version) {
    reader.fail("snapshot format version " + std::to_string(version) + ", this program reads 1 to " + std::to_string(snapshot_format_version));
  }
  Snapshot snapshot;
  StateRecord& state = snapshot.state;
  read_metadata(reader, version, snapshot.metadata);
  const hsize_t n = read_counters(reader, state);
  read_particles_and_fields(reader, n, state);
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
}

} // namespace revsph
