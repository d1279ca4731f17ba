// revsph._revsph: the engine driven from Python (python/revsph wraps it).
// A Simulation holds what a command-line run holds (cli::RunContext: the
// scene, the engine), opened the same way, so a scene, an override or a
// snapshot gives the same bits from Python as from the command line.
#include "../cli/run_context.hpp"
#include "../cli/summaries.hpp"

#include "revsph/failure.hpp"
#include "revsph/io/output.hpp"
#include "revsph/io/snapshot.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <csignal>
#include <cstdint>
#include <string>

namespace py = pybind11;

namespace revsph::python {

namespace {

// SIGINT during a step asks the engine to stop after the current step; the
// call then raises KeyboardInterrupt with the state intact.
volatile std::sig_atomic_t interrupted = 0;
Engine* running = nullptr;
void on_interrupt(int) {
  interrupted = 1;
  if (running) running->request_stop();
}

std::string numpy_format(std::size_t bytes, Width width) {
  if (width == Width::float64) return py::format_descriptor<double>::format();
  return bytes == 4 ? py::format_descriptor<std::int32_t>::format() : py::format_descriptor<std::int64_t>::format();
}

} // namespace

class Simulation {
public:
  explicit Simulation(cli::CommonOptions options) : context_(cli::open_run_context(options, false)) {}

  Engine& engine() { return *context_.engine; }
  const Scene& scene() const { return context_.scene; }

  // `steps` steps (negative: refused); Ctrl-C stops after the current step.
  void step(long long steps) {
    if (steps < 0) throw InputError("step: a step count must be 0 or more, not " + std::to_string(steps));
    Engine& run = engine();
    interrupted = 0;
    running = &run;
    const auto previous = std::signal(SIGINT, on_interrupt);
    const long long before = run.steps_done();
    const auto started = std::chrono::steady_clock::now();
    const auto restore = [&] {
      std::signal(SIGINT, previous);
      running = nullptr;
      timing_.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      timing_.steps += run.steps_done() - before;
    };
    try {
      py::gil_scoped_release release;
      run.advance(steps);
    } catch (...) {
      restore();
      throw;
    }
    restore();
    if (interrupted) {
      run.clear_stop();
      interrupted = 0;
      PyErr_SetString(PyExc_KeyboardInterrupt, ("revsph: stopped after step " + std::to_string(run.steps_done()) +
                                                ", the state intact")
                                                   .c_str());
      throw py::error_already_set();
    }
  }

  // The steps to reach simulated time `time` (s), as `run --until`.
  void run_until(double time) {
    const double dt = engine().info().dt;
    step(std::max(0LL, static_cast<long long>(std::ceil((time - engine().time()) / dt - 1e-9))));
  }

  py::dict roundtrip(long long steps) {
    Engine& run = engine();
    cli::RoundtripRecord record;
    record.momentum_initial = run.total_momentum();
    record.energy_initial = run.energy();
    record.hash_initial = hex64(run.state_hash());
    run.save_reference();
    const cli::Timing before = timing_;
    step(steps);
    record.max_speed_turn = run.max_speed();
    record.hash_turn = hex64(run.state_hash());
    record.energy_turn = run.energy();
    record.dissipation_turn = run.dissipation();
    run.flip_momenta();
    step(steps);
    run.flip_momenta();
    record.energy_final = run.energy();
    record.momentum_final = run.total_momentum();
    const CompareReport comparison = run.compare_to_reference();
    cli::Timing legs;
    legs.seconds = timing_.seconds - before.seconds;
    legs.steps = timing_.steps - before.steps;
    const std::string json = cli::roundtrip_json(context_, steps, false, record, legs, comparison, "").text();
    return py::module_::import("json").attr("loads")(json);
  }

  py::dict info() {
    return py::module_::import("json").attr("loads")(cli::info_json(context_).text());
  }

  py::dict energy() {
    const EnergyReport report = engine().energy();
    py::dict out;
    out["kinetic"] = report.kinetic;
    out["internal"] = report.internal;
    out["gravitational"] = report.gravitational;
    out["wall"] = report.wall;
    out["background"] = report.background;
    out["total"] = report.total();
    return out;
  }

  void save(const std::string& path) {
    const StateRecord state = engine().export_state();
    write_snapshot(path, state, snapshot_metadata(scene(), engine(), ""));
  }

  // The lattice arrays as read-only NumPy views on the engine's memory.
  py::list views(py::object self, bool momenta) {
    const LatticeArrays arrays = engine().lattice_arrays();
    if (arrays.element_bytes == 0) {
      throw py::type_error("the " + width_name(arrays.width) +
                           " lattice has no NumPy integer type: use positions_by_id() or a scene with lattice.width int32 or int64");
    }
    py::list out;
    for (int axis = 0; axis < arrays.dimension; ++axis) {
      const void* data = momenta ? arrays.momentum[axis] : arrays.position[axis];
      out.append(read_only(self, data, arrays.element_bytes, numpy_format(arrays.element_bytes, arrays.width), arrays.count));
    }
    return out;
  }
  py::array ids(py::object self) {
    const LatticeArrays arrays = engine().lattice_arrays();
    return read_only(self, arrays.id, 4, py::format_descriptor<std::uint32_t>::format(), arrays.count);
  }
  py::array kinds(py::object self) {
    const LatticeArrays arrays = engine().lattice_arrays();
    return read_only(self, arrays.kind, 1, py::format_descriptor<std::uint8_t>::format(), arrays.count);
  }

  // Copies in id order: the exact integers (as int64; 128-bit widths must
  // fit), and SI fields.
  py::array_t<std::int64_t> integers_by_id(bool momenta) {
    const StateRecord state = engine().export_state();
    if (is_floating(state.width)) throw py::type_error("the float reference has no lattice integers");
    py::array_t<std::int64_t> out({static_cast<py::ssize_t>(state.size()), static_cast<py::ssize_t>(state.dimension)});
    auto view = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < state.size(); ++i) {
      for (int axis = 0; axis < state.dimension; ++axis) {
        const int128 value = momenta ? state.momentum[axis][i] : state.position[axis][i];
        if (value > INT64_MAX || value < INT64_MIN) throw std::overflow_error("a lattice integer does not fit int64");
        view(static_cast<py::ssize_t>(i), axis) = static_cast<std::int64_t>(value);
      }
    }
    return out;
  }
  py::array_t<double> field_by_id(const std::string& name) {
    const StateRecord state = engine().export_state();
    const bool vector = name == "x" || name == "v";
    const py::ssize_t columns = vector ? state.dimension : 1;
    py::array_t<double> out(vector ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(state.size()), columns}
                                   : std::vector<py::ssize_t>{static_cast<py::ssize_t>(state.size())});
    double* data = out.mutable_data();
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (name == "x" || name == "v") {
        for (int axis = 0; axis < state.dimension; ++axis) data[i * columns + axis] = (name == "x" ? state.x : state.v)[axis][i];
      } else {
        data[i] = name == "rho" ? state.density[i] : state.pressure[i];
      }
    }
    return out;
  }
  py::array_t<std::uint64_t> buffer_bits() {
    const StateRecord state = engine().export_state();
    py::array_t<std::uint64_t> out(static_cast<py::ssize_t>(state.size()));
    std::uint64_t* data = out.mutable_data();
    for (std::size_t i = 0; i < state.size(); ++i) {
      data[i] = (i < state.sponge_buffer_x.size() ? state.sponge_buffer_x[i].bit_length() : 0) +
                (i < state.sponge_buffer_z.size() ? state.sponge_buffer_z[i].bit_length() : 0);
    }
    return out;
  }
  std::uintptr_t address_of(bool momenta, int axis) {
    const LatticeArrays arrays = engine().lattice_arrays();
    return reinterpret_cast<std::uintptr_t>(momenta ? arrays.momentum.at(axis) : arrays.position.at(axis));
  }
  py::list extent() {
    const LatticeArrays arrays = engine().lattice_arrays();
    py::list out;
    for (int axis = 0; axis < arrays.dimension; ++axis) out.append(arrays.extent[axis]);
    return out;
  }
  py::list periodic() {
    const LatticeArrays arrays = engine().lattice_arrays();
    py::list out;
    for (int axis = 0; axis < arrays.dimension; ++axis) out.append(arrays.periodic[axis]);
    return out;
  }
  double particle_steps_per_second() const {
    return timing_.particle_steps_per_second(*context_.engine);
  }

private:
  static py::array read_only(py::object owner, const void* data, std::size_t bytes, const std::string& format, std::size_t count) {
    py::array out(py::dtype(format), {static_cast<py::ssize_t>(count)}, {static_cast<py::ssize_t>(bytes)}, data, owner);
    out.attr("flags").attr("writeable") = false;
    return out;
  }

  cli::RunContext context_;
  cli::Timing timing_;
};

cli::CommonOptions options_of(const py::object& scene, const std::map<std::string, py::object>& overrides, int threads) {
  cli::CommonOptions options;
  if (!scene.is_none()) {
    const std::string text = py::str(scene);
    // A TOML text has a line break or a section; anything else is a path.
    if (text.find('\n') != std::string::npos || text.find('[') != std::string::npos) options.scene_text = text;
    else options.case_path = text;
  }
  for (const auto& [key, value] : overrides) {
    std::string written;
    if (py::isinstance<py::bool_>(value)) written = value.cast<bool>() ? "true" : "false";
    else if (py::isinstance<py::str>(value)) written = "\"" + value.cast<std::string>() + "\"";
    else if (py::isinstance<py::float_>(value)) written = py::str(py::module_::import("builtins").attr("repr")(value));
    else written = py::str(value);
    options.overrides.push_back(key + "=" + written);
  }
  options.threads = threads;
  return options;
}

} // namespace revsph::python

PYBIND11_MODULE(_revsph, module) {
  using revsph::python::Simulation;
  module.doc() = "revsph: time-reversible SPH on an integer lattice (the compiled part; use the revsph package)";
  static py::exception<revsph::InputError> input_error(module, "InputError", PyExc_ValueError);
  static py::exception<revsph::RunFailure> run_failure(module, "RunFailure", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const revsph::InputError& failure) {
      PyErr_SetString(input_error.ptr(), failure.what());
    } catch (const revsph::RunFailure& failure) {
      const std::string text = failure.cause + " at step " + std::to_string(failure.step) + ", particle " +
                               std::to_string(static_cast<long long>(failure.particle_id)) +
                               " (the state is that of the last good step)";
      PyErr_SetString(run_failure.ptr(), text.c_str());
    }
  });

  py::class_<Simulation>(module, "Simulation")
      .def(py::init([](const py::object& scene, const std::map<std::string, py::object>& overrides, int threads) {
             return std::make_unique<Simulation>(revsph::python::options_of(scene, overrides, threads));
           }),
           py::arg("scene") = py::none(), py::arg("overrides") = std::map<std::string, py::object>{}, py::arg("threads") = 0)
      .def_static("from_snapshot",
                  [](const std::string& path, const std::map<std::string, py::object>& overrides, int threads) {
                    auto options = revsph::python::options_of(py::none(), overrides, threads);
                    options.restart = path;
                    return std::make_unique<Simulation>(options);
                  },
                  py::arg("path"), py::arg("overrides") = std::map<std::string, py::object>{}, py::arg("threads") = 0)
      .def("step", &Simulation::step, py::arg("n") = 1)
      .def("run_until", &Simulation::run_until, py::arg("time"))
      .def("flip", [](Simulation& s) { s.engine().flip_momenta(); })
      .def("roundtrip", &Simulation::roundtrip, py::arg("n"))
      .def("state_hash", [](Simulation& s) { return revsph::hex64(s.engine().state_hash()); })
      .def("phase_space_hash", [](Simulation& s) { return revsph::hex64(s.engine().phase_space_hash()); })
      .def("save", &Simulation::save, py::arg("path"))
      .def("energy", &Simulation::energy)
      .def("info", &Simulation::info)
      .def("positions", [](py::object self) { return self.cast<Simulation&>().views(self, false); })
      .def("momenta", [](py::object self) { return self.cast<Simulation&>().views(self, true); })
      .def("ids", [](py::object self) { return self.cast<Simulation&>().ids(self); })
      .def("kinds", [](py::object self) { return self.cast<Simulation&>().kinds(self); })
      .def("positions_by_id", [](Simulation& s) { return s.integers_by_id(false); })
      .def("momenta_by_id", [](Simulation& s) { return s.integers_by_id(true); })
      .def("positions_m", [](Simulation& s) { return s.field_by_id("x"); })
      .def("velocities", [](Simulation& s) { return s.field_by_id("v"); })
      .def("density", [](Simulation& s) { return s.field_by_id("rho"); })
      .def("pressure", [](Simulation& s) { return s.field_by_id("P"); })
      .def("buffer_bits", &Simulation::buffer_bits)
      .def("perturb",
           [](Simulation& s, std::size_t particle_id, int axis, long long units) { s.engine().perturb_position(particle_id, axis, units); },
           py::arg("particle_id"), py::arg("axis"), py::arg("lattice_units"))
      .def("_address_of", &Simulation::address_of, py::arg("momenta"), py::arg("axis"))
      .def_property_readonly("extent", &Simulation::extent)
      .def_property_readonly("periodic", &Simulation::periodic)
      .def_property_readonly("position_quantum",
                             [](Simulation& s) { return std::ldexp(1.0, s.engine().info().lattice.quanta.position_exponent); })
      .def_property_readonly("time", [](Simulation& s) { return s.engine().time(); })
      .def_property_readonly("dt", [](Simulation& s) { return s.engine().info().dt; })
      .def_property_readonly("steps_done", [](Simulation& s) { return s.engine().steps_done(); })
      .def_property_readonly("particle_steps_per_second", &Simulation::particle_steps_per_second)
      .def_property_readonly("particles", [](Simulation& s) {
        const auto& info = s.engine().info();
        return static_cast<long long>(info.fluid_particles + info.wall_particles);
      });
}
