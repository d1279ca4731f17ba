#include "helpers.hpp"

#include "revsph/failure.hpp"
#include "revsph/io/picture.hpp"
#include "revsph/io/snapshot.hpp"

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <hdf5.h>

using namespace revsph;
using namespace revsph::testing;

namespace {

std::string temporary_folder(const std::string& name) {
  auto path = std::filesystem::temp_directory_path() / ("revsph_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

SnapshotMetadata metadata_of(const Scene& scene, Engine& engine) {
  SnapshotMetadata meta;
  meta.case_name = scene.name;
  meta.scene_source = scene.source_path;
  meta.scene_toml = scene.source_text;
  for (const auto& line : scene.overrides) meta.scene_overrides += line + "\n";
  meta.state_hash = hex64(engine.state_hash());
  meta.phase_space_hash = hex64(engine.phase_space_hash());
  meta.time = engine.time();
  meta.dt = engine.info().dt;
  return meta;
}

// A fresh engine of the snapshot's own scene, carrying its state.
std::unique_ptr<Engine> engine_from(const Snapshot& snapshot) {
  auto engine = make_engine(parse_scene_text(snapshot.metadata.scene_toml, snapshot.metadata.scene_source,
                                             override_lines(snapshot.metadata.scene_overrides)));
  engine->import_state(snapshot.state);
  return engine;
}

} // namespace

TEST_SUITE("snapshot") {

TEST_CASE("a snapshot holds the exact state for every width, and its hash is the engine's") {
  const std::string folder = temporary_folder("widths");
  for (const char* width : {"int32", "int64", "int128", "checked128", "double"}) {
    CAPTURE(width);
    Scene scene = random_gas(2, {std::string("lattice.width=") + width});
    auto engine = make_engine(scene);
    engine->advance(5);
    const std::string path = folder + "/state_" + width + ".h5";
    write_snapshot(path, engine->export_state(), metadata_of(scene, *engine));
    Snapshot snapshot = read_snapshot(path);
    CHECK(snapshot.metadata.state_hash == hex64(engine->state_hash()));
    CHECK(hex64(phase_space_hash(snapshot.state)) == hex64(engine->phase_space_hash()));
    CHECK(snapshot.state.steps == 5);
    auto restored = engine_from(snapshot);
    CHECK(restored->state_hash() == engine->state_hash());
    CHECK(restored->steps_done() == 5);
    CHECK(restored->time() == doctest::Approx(engine->time()));
  }
  std::filesystem::remove_all(folder);
}

TEST_CASE("N steps, snapshot, restart, M steps equals N + M steps uninterrupted") {
  const std::string folder = temporary_folder("restart");
  Scene scene = case_scene("dam_break_coarse");
  auto straight = make_engine(scene);
  straight->advance(500);
  auto first = make_engine(scene);
  first->advance(200);
  write_snapshot(folder + "/at200.h5", first->export_state(), metadata_of(scene, *first));
  auto second = engine_from(read_snapshot(folder + "/at200.h5"));
  second->advance(300);
  CHECK(second->state_hash() == straight->state_hash());
  CHECK(second->steps_done() == 500);
  std::filesystem::remove_all(folder);
}

TEST_CASE("a restarted run stops where the uninterrupted one does: the energy check's E0 travels in the snapshot") {
  const std::string folder = temporary_folder("energy");
  Scene scene = case_scene("dam_break_coarse", {"time.courant=0.8", "time.check_stability=false", "time.energy_check_every=1"});
  auto straight = make_engine(scene);
  std::string straight_failure, restarted_failure;
  try {
    straight->advance(200);
  } catch (const RunFailure& failure) {
    straight_failure = failure.what();
  }
  auto first = make_engine(scene);
  first->advance(3);
  write_snapshot(folder + "/at3.h5", first->export_state(), metadata_of(scene, *first));
  const Snapshot snapshot = read_snapshot(folder + "/at3.h5");
  CHECK(snapshot.state.energy_reference == first->export_state().energy_reference);
  auto second = engine_from(snapshot);
  try {
    second->advance(200);
  } catch (const RunFailure& failure) {
    restarted_failure = failure.what();
  }
  MESSAGE(straight_failure);
  CHECK(!straight_failure.empty());
  CHECK(restarted_failure == straight_failure);
  // Measured against the same E0 and scale, to the last bit (not against the step-3 state's energy).
  CHECK(second->energy_change_max() == straight->energy_change_max());
  CHECK(second->export_state().energy_reference == straight->export_state().energy_reference);
  CHECK(second->state_hash() == straight->state_hash()); // both rewound to the same last good state
  std::filesystem::remove_all(folder);
}

TEST_CASE("a roundtrip started from a snapshot recovers the state the forward run started from") {
  const std::string folder = temporary_folder("reverse");
  Scene scene = case_scene("dam_break_coarse");
  auto forward = make_engine(scene);
  const std::uint64_t start = forward->state_hash();
  forward->advance(400);
  write_snapshot(folder + "/last.h5", forward->export_state(), metadata_of(scene, *forward));
  auto back = engine_from(read_snapshot(folder + "/last.h5"));
  back->flip_momenta();
  back->advance(400);
  back->flip_momenta();
  CHECK(back->state_hash() == start);
  CHECK(back->time() == doctest::Approx(0.0).epsilon(1e-12));
  std::filesystem::remove_all(folder);
}

TEST_CASE("truncated, corrupted or foreign files are refused with a clear error") {
  const std::string folder = temporary_folder("corrupt");
  Scene scene = case_scene("dam_break_coarse");
  auto engine = make_engine(scene);
  const std::string good = folder + "/good.h5";
  write_snapshot(good, engine->export_state(), metadata_of(scene, *engine));
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream out(folder + "/" + name, std::ios::binary);
    out << content;
    return folder + "/" + name;
  };
  auto refused = [](const std::string& path) {
    try {
      read_snapshot(path);
    } catch (const InputError& error) {
      std::string message = error.what();
      CHECK(message.rfind(path + ": ", 0) == 0);
      CHECK(message.find('\n') == std::string::npos);
      return true;
    }
    return false;
  };
  CHECK(refused(write("half.h5", bytes.substr(0, bytes.size() / 2))));
  CHECK(refused(write("tiny.h5", bytes.substr(0, 100))));
  CHECK(refused(write("empty.h5", "")));
  CHECK(refused(write("text.h5", "[scene]\nname = \"not a snapshot\"\n")));
  CHECK(refused(folder + "/missing.h5"));
  // Flip bits inside the raw data region: the recomputed state hash differs
  // (or HDF5 itself notices).
  int refused_count = 0;
  for (std::size_t at = 0; at < bytes.size(); at += bytes.size() / 64) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
    const std::string path = write("damaged.h5", damaged);
    try {
      Snapshot s = read_snapshot(path);
      // Some bytes are padding or viewing fields; the integer state must then be intact.
      CHECK(hex64(phase_space_hash(s.state)) == hex64(engine->phase_space_hash()));
    } catch (const InputError&) {
      ++refused_count;
    }
  }
  CHECK(refused_count > 0);
  std::filesystem::remove_all(folder);
}

TEST_CASE("the scene text is a dataset, so a scene over 64 KiB is snapshotted and read back whole") {
  const std::string folder = temporary_folder("long_scene");
  std::string text = random_gas_text(2);
  const std::string comment = "# " + std::string(200, 'c') + "\n";
  while (text.size() < 300 * 1024) text += comment;
  Scene scene = parse_scene_text(text, "<long>", {});
  auto engine = make_engine(scene);
  engine->advance(3);
  const std::string path = folder + "/long.h5";
  write_snapshot(path, engine->export_state(), metadata_of(scene, *engine));
  const Snapshot snapshot = read_snapshot(path);
  CHECK(snapshot.metadata.scene_toml == text);
  CHECK(snapshot.metadata.scene_toml.size() > 300 * 1024);
  // Control: a different text would not compare equal.
  CHECK(snapshot.metadata.scene_toml != random_gas_text(2));
  // A scene over the cap is refused before anything runs.
  std::string huge = random_gas_text(2);
  while (huge.size() <= max_scene_bytes) huge += comment;
  try {
    parse_scene_text(huge, "<huge>", {});
    FAIL("a scene over the cap was accepted");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("<huge>: the scene holds ") == 0);
  }
}

TEST_CASE("the state hash covers the particle constants and the scene; a snapshot with altered masses is refused") {
  // Same positions and momenta, another gravity: the phase-space hash is
  // equal at the start, the state hash is not; an output setting changes neither.
  auto plain = make_engine(random_gas(2));
  auto heavier = make_engine(random_gas(2, {"gravity.acceleration=[0.0,-1.0]"}));
  auto quiet = make_engine(random_gas(2, {"output.every_steps=7"}));
  CHECK(plain->phase_space_hash() == heavier->phase_space_hash());
  CHECK(plain->state_hash() != heavier->state_hash());
  CHECK(plain->state_hash() == quiet->state_hash());

  const std::string folder = temporary_folder("altered");
  Scene scene = random_gas(2);
  auto engine = make_engine(scene);
  engine->advance(3);
  const StateRecord record = engine->export_state();
  const std::string path = folder + "/state.h5";
  write_snapshot(path, record, metadata_of(scene, *engine));
  CHECK(read_snapshot(path).metadata.state_hash == hex64(engine->state_hash())); // control: the file as written reads

  StateRecord altered = record;
  altered.mass[5] *= 1.5;
  CHECK(phase_space_hash(altered) == phase_space_hash(record));
  const auto parts = other_differing_parts(record, altered);
  REQUIRE(parts.size() == 1);
  CHECK(parts[0] == "particle masses");
  {
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    hid_t mass = H5Dopen2(file, "particles/mass", H5P_DEFAULT);
    REQUIRE(mass >= 0);
    REQUIRE(H5Dwrite(mass, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, altered.mass.data()) >= 0);
    H5Dclose(mass);
    H5Fclose(file);
  }
  try {
    read_snapshot(path);
    FAIL("a snapshot with altered masses was read");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("(altered or corrupted file)") != std::string::npos);
  }
  std::filesystem::remove_all(folder);
}

TEST_CASE("a version 1 snapshot, the scene text in an attribute, is read too") {
  const std::string folder = temporary_folder("version1");
  Scene scene = random_gas(2);
  auto engine = make_engine(scene);
  engine->advance(4);
  const std::string path = folder + "/v1.h5";
  write_snapshot(path, engine->export_state(), metadata_of(scene, *engine));
  // Rewrite it as version 1 wrote it: the scene text as a root attribute.
  {
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    REQUIRE(H5Ldelete(file, "scene_toml", H5P_DEFAULT) >= 0);
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, scene.source_text.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t attribute = H5Acreate2(file, "scene_toml", type, space, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(H5Awrite(attribute, type, scene.source_text.data()) >= 0);
    H5Aclose(attribute);
    long long version = 1;
    hid_t version_attribute = H5Aopen(file, "format_version", H5P_DEFAULT);
    REQUIRE(H5Awrite(version_attribute, H5T_NATIVE_LLONG, &version) >= 0);
    H5Aclose(version_attribute);
    // Before version 3 the recorded state_hash was the phase-space hash.
    const std::string phase_space = hex64(engine->phase_space_hash());
    hid_t hash_attribute = H5Aopen(file, "state_hash", H5P_DEFAULT);
    hid_t hash_type = H5Aget_type(hash_attribute);
    REQUIRE(H5Tget_size(hash_type) == phase_space.size());
    REQUIRE(H5Awrite(hash_attribute, hash_type, phase_space.data()) >= 0);
    H5Tclose(hash_type);
    H5Aclose(hash_attribute);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(file);
  }
  const Snapshot snapshot = read_snapshot(path);
  CHECK(snapshot.metadata.scene_toml == scene.source_text);
  auto resumed = engine_from(snapshot);
  CHECK(resumed->state_hash() == engine->state_hash());
  // Control: the same file claiming version 2 lacks the dataset and is refused.
  {
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    long long version = 2;
    hid_t version_attribute = H5Aopen(file, "format_version", H5P_DEFAULT);
    H5Awrite(version_attribute, H5T_NATIVE_LLONG, &version);
    H5Aclose(version_attribute);
    H5Fclose(file);
  }
  CHECK_THROWS_AS(read_snapshot(path), InputError);
}

TEST_CASE("a double_double snapshot is read back, checked against the hash of the values as stored") {
  const std::string folder = temporary_folder("double_double");
  Scene scene = random_gas(2, {"lattice.width=double_double"});
  auto engine = make_engine(scene);
  engine->advance(5);
  const std::string path = folder + "/dd.h5";
  const StateRecord state = engine->export_state();
  write_snapshot(path, state, metadata_of(scene, *engine));
  const Snapshot snapshot = read_snapshot(path);
  CHECK(snapshot.state.width == Width::double_double);
  CHECK(snapshot.metadata.state_hash == hex64(engine->state_hash()));
  CHECK(phase_space_hash(snapshot.state) == phase_space_hash(state));
  // Control: the engine's hash is over both halves, so it differs from the stored values' hash.
  CHECK(phase_space_hash(snapshot.state) != engine->phase_space_hash());
}

// A small T-REX channel: conveyed walls over the ridge, their calibration
// made after density matching.
static Scene conveyor_channel(int matching_sweeps) {
  return case_scene("trex_baseline", {"domain.size=[60000.0,26000.0]", "terrain.crest=30000.0", "particles.spacing=1000.0",
                                      "initial.relaxation_steps=10",
                                      "initial.density_matching_sweeps=" + std::to_string(matching_sweeps)});
}

// The phase-space hash after a restart from `record` and `steps` steps
// (scenes of other setups have other state hashes, whatever their states).
static std::uint64_t restarted_hash(const Scene& scene, const StateRecord& record, long long steps) {
  auto engine = make_engine(scene, EngineStart::restart);
  engine->import_state(record);
  engine->advance(steps);
  return engine->phase_space_hash();
}

TEST_CASE("the conveyor's calibration travels in the snapshot: a restart uses it, not its own setup's") {
  const std::string folder = temporary_folder("conveyor");
  const Scene scene = conveyor_channel(5);
  auto straight = make_engine(scene);
  straight->advance(20);
  auto first = make_engine(scene);
  first->advance(10);
  const StateRecord record = first->export_state();
  REQUIRE_FALSE(record.conveyor.empty());
  const std::string path = folder + "/at10.h5";
  write_snapshot(path, record, metadata_of(scene, *first));
  const Snapshot snapshot = read_snapshot(path);
  CHECK(snapshot.state.conveyor == record.conveyor);
  CHECK(restarted_hash(scene, snapshot.state, 10) == straight->phase_space_hash());
  {
    auto resumed = make_engine(scene, EngineStart::restart);
    resumed->import_state(snapshot.state);
    resumed->advance(10);
    CHECK(resumed->state_hash() == straight->state_hash()); // the calibration is part of it
  }

  // A setup that calibrates differently (other density matching): with the
  // stored table the restart continues the run exactly; a state without one
  // (as older snapshots are) falls back on the setup's own, which differs.
  const Scene other_setup = conveyor_channel(2);
  CHECK(restarted_hash(other_setup, snapshot.state, 10) == straight->phase_space_hash());
  StateRecord without_table = snapshot.state;
  without_table.conveyor = ConveyorTable{};
  CHECK(restarted_hash(scene, without_table, 10) == straight->phase_space_hash());
  CHECK(restarted_hash(other_setup, without_table, 10) != straight->phase_space_hash());

  // A table that cannot serve the scene is refused.
  StateRecord broken = snapshot.state;
  broken.conveyor.row_of.pop_back();
  auto engine = make_engine(scene, EngineStart::restart);
  CHECK_THROWS_AS(engine->import_state(broken), InputError);
  std::filesystem::remove_all(folder);
}

// Every field of two records of the same particles, compared exactly.
static void check_same_records(const StateRecord& a, const StateRecord& b) {
  CHECK(a.size() == b.size());
  CHECK(a.id == b.id);
  CHECK(a.kind == b.kind);
  CHECK(a.mass == b.mass);
  CHECK(a.constant == b.constant);
  for (int axis = 0; axis < 3; ++axis) {
    CHECK(a.position[axis] == b.position[axis]);
    CHECK(a.momentum[axis] == b.momentum[axis]);
    CHECK(a.position_real[axis] == b.position_real[axis]);
    CHECK(a.momentum_real[axis] == b.momentum_real[axis]);
    CHECK(a.x[axis] == b.x[axis]);
    CHECK(a.v[axis] == b.v[axis]);
  }
  CHECK(a.density == b.density);
  CHECK(a.pressure == b.pressure);
  CHECK(a.sponge_buffer_x == b.sponge_buffer_x);
  CHECK(a.sponge_buffer_z == b.sponge_buffer_z);
  CHECK(a.damped_particle_steps == b.damped_particle_steps);
  CHECK(a.conveyor == b.conveyor);
  CHECK(a.steps == b.steps);
  CHECK(a.signed_steps == b.signed_steps);
}

// The values of dataset `name` of the file at `path`, as bytes of its native
// type; empty with `found` false when the file has no such dataset.
static std::vector<unsigned char> dataset_bytes(const std::string& path, const std::string& name, bool& found) {
  std::vector<unsigned char> bytes;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  found = H5Lexists(file, name.substr(0, name.find('/')).c_str(), H5P_DEFAULT) > 0 && H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0;
  if (found) {
    const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    const hid_t type = H5Dget_type(set);
    const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
    const hid_t space = H5Dget_space(set);
    bytes.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(native));
    if (!bytes.empty()) CHECK(H5Dread(set, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) >= 0);
    H5Sclose(space);
    H5Tclose(native);
    H5Tclose(type);
    H5Dclose(set);
  }
  H5Fclose(file);
  return bytes;
}

TEST_CASE("written piece by piece from the engine, a snapshot holds what the whole record's holds") {
  const std::string folder = temporary_folder("pieces");
  struct Case {
    const char* name;
    Scene scene;
    long long steps;
  };
  const std::vector<Case> cases = {{"int64 gas", random_gas(2), 5},
                                   {"int128 gas in 3D", random_gas(3, {"lattice.width=int128"}), 3},
                                   {"float gas", random_gas(2, {"lattice.width=double"}), 5},
                                   {"channel with terrain and sponge buffers", conveyor_channel(2), 30}};
  for (const Case& item : cases) {
    CAPTURE(item.name);
    auto engine = make_engine(item.scene);
    engine->advance(item.steps);
    const StateRecord whole = engine->export_state();
    const SnapshotMetadata metadata = metadata_of(item.scene, *engine);
    write_snapshot(folder + "/whole.h5", whole, metadata);
    // Pieces of 7 rows, the last one shorter: every piece boundary is crossed.
    StateRecord piece;
    const SnapshotRows rows{7, [&](std::size_t first, std::size_t end) -> const StateRecord& {
                              engine->export_rows(first, end, piece);
                              return piece;
                            }};
    REQUIRE(whole.size() % 7 != 0);
    write_snapshot(folder + "/pieces.h5", engine->export_header(), whole.size(), rows, metadata);
    const Snapshot from_whole = read_snapshot(folder + "/whole.h5");
    const Snapshot from_pieces = read_snapshot(folder + "/pieces.h5");
    check_same_records(from_pieces.state, from_whole.state);
    check_same_records(from_pieces.state, whole);
    // Every dataset, the derived fields the reader leaves out included.
    int compared = 0;
    for (const char* name : {"state/position", "state/momentum", "state/position_high", "state/position_low",
                             "state/momentum_high", "state/momentum_low", "particles/id", "particles/kind",
                             "particles/mass", "particles/constant", "sponge/buffer_x", "sponge/buffer_x_offsets",
                             "sponge/buffer_z", "sponge/buffer_z_offsets", "conveyor/row", "conveyor/column",
                             "conveyor/mass", "conveyor/constant", "fields/x", "fields/v", "fields/speed", "fields/rho",
                             "fields/P", "fields/kind", "fields/T", "fields/theta"}) {
      CAPTURE(name);
      bool in_whole = false, in_pieces = false;
      const auto expected = dataset_bytes(folder + "/whole.h5", name, in_whole);
      const auto written = dataset_bytes(folder + "/pieces.h5", name, in_pieces);
      CHECK(in_whole == in_pieces);
      CHECK(written == expected);
      compared += in_whole;
    }
    CHECK(compared >= 12);
    CHECK(from_pieces.metadata.state_hash == hex64(engine->state_hash()));
    if (std::string(item.name).find("buffers") != std::string::npos) {
      REQUIRE_FALSE(whole.sponge_buffer_x.empty());
      std::size_t held = 0;
      for (const auto& buffer : whole.sponge_buffer_x) held += buffer.bit_length();
      CHECK(held > 0); // the buffers hold bits, so their pieces' offsets are tested
      REQUIRE_FALSE(whole.conveyor.empty());
    }
    // Control: the same first piece for every piece of rows writes a file
    // whose integers are not the state's, and the reader refuses it.
    const SnapshotRows stale{7, [&](std::size_t, std::size_t end) -> const StateRecord& {
                               engine->export_rows(0, 7, piece);
                               if (end % 7 != 0) engine->export_rows(0, end % 7, piece);
                               return piece;
                             }};
    write_snapshot(folder + "/stale.h5", engine->export_header(), whole.size(), stale, metadata);
    CHECK_THROWS_AS(read_snapshot(folder + "/stale.h5"), InputError);
  }
  std::filesystem::remove_all(folder);
}

TEST_CASE("the picture of a mountain scene is a window around the crest, stretched, with the stretch stated") {
  const PictureFrame full = picture_frame(case_scene("trex_baseline"));
  CHECK(full.lower[0] == doctest::Approx(200000.0 - 60000.0)); // six half-widths either side of the crest
  CHECK(full.upper[0] == doctest::Approx(200000.0 + 60000.0));
  CHECK(full.exaggeration == 2.0);
  CHECK(full.flow.at(5000.0) == 20.0);
  const PictureFrame plain = picture_frame(case_scene("dam_break_coarse"));
  CHECK(plain.exaggeration == 1.0);
  CHECK(plain.lower[0] == case_scene("dam_break_coarse").box_lower()[0]);

  const std::string folder = temporary_folder("picture");
  auto engine = make_engine(random_gas(2));
  const StateRecord state = engine->export_state();
  for (const char* field : {"speed", "rho", "P", "kind", "w", "u_minus_U"}) {
    CAPTURE(field);
    const std::string path = folder + "/" + field + ".png";
    const auto [low, high] = write_picture(path, state, field, plain);
    CHECK(low < high);
    if (std::string(field) == "w") CHECK(low == -high); // signed fields: symmetric about 0
    std::ifstream in(path, std::ios::binary);
    std::string signature(8, '\0');
    in.read(signature.data(), 8);
    CHECK(signature == "\x89PNG\r\n\x1a\n");
  }
  CHECK_THROWS_AS(write_picture(folder + "/x.png", state, "vorticity", plain), std::invalid_argument);
  std::filesystem::remove_all(folder);
}

} // TEST_SUITE
