// demcal.Scene (a scene file, docs/scene-format.md) and demcal.World (a built scene stepped
// from Python).
//
//   scene = demcal.load_scene("data/scenes/two_discs.toml")
//   summary = scene.run(out="/tmp/two_discs")       # as `demcal run`: same files, same bits
//   world = scene.world(threads=1)                   # built as `demcal run` builds it
//   world.step(1000)                                 # False when the run went unstable
//   x = world.positions                              # (n, 2) [m], particle-id order
//
// Arrays are numpy arrays in particle-id order (the order of the scene's particle files).
// Constant per-particle data (radii, masses, groups, materials) are read-only views of the
// World's own arrays, without copies (they stay valid while the World lives); the state that
// changes every step (positions, velocities, spins, forces, bonds) is a fresh copy per call.
// Long calls (Scene.run, World.step) release the GIL. World.step checks for Ctrl-C between
// blocks of steps and raises KeyboardInterrupt with the World at a whole step.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "experiments/scene/scene_config.h"
#include "experiments/scene/scene_runner.h"
#include "experiments/scene/scene_world.h"
#include "experiments/scene/snapshot_writer.h"
#include "py_bindings.h"
#include "py_interrupt.h"

namespace py = pybind11;

namespace demcal::python {

namespace {

/// A built scene: the World and what building it reported.
struct PyWorld {
  std::unique_ptr<scene::PreparedWorld> prepared;
  World& w() { return prepared->world; }
};

/// Steps between two checks for Ctrl-C (and between progress callbacks).
constexpr int64_t kStepBlock = 500;

py::array_t<double> xy_array(const std::vector<Vec2>& v) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double));
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(Vec2));
  return a;
}

template <class T>
py::array_t<T> copy_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return a;
}

/// A read-only numpy view of a World-owned array; `owner` (the Python World) is kept alive.
template <class T>
py::array_t<T> view_array(const std::vector<T>& v, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                   v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

void register_scene(py::module_& m) {
  py::class_<scene::SceneDescription>(m, "Scene", "A scene file (docs/scene-format.md), read and checked.")
      .def_property_readonly("file", [](const scene::SceneDescription& s) { return s.scene_file; })
      .def_property_readonly("num_particles", [](const scene::SceneDescription& s) {
        return s.setup.particles.size();
      })
      .def(
          "run",
          [](const scene::SceneDescription& s, std::optional<std::filesystem::path> out, int threads,
             int64_t steps, bool resume, bool quiet) {
            scene::RunOptions o;
            if (out) o.output_dir = std::filesystem::absolute(*out);
            o.threads = threads;
            o.steps = steps;
            o.resume = resume;
            o.quiet = quiet;
            // Ctrl-C: the run asks every 100 steps; Python's handler runs here (the calling
            // thread, with the GIL), and its exception is kept until the run has stopped.
            std::optional<py::error_already_set> raised;
            o.interrupt = [&raised] { return python_interrupt_pending(raised); };
            scene::RunSummary summary;
            {
              py::gil_scoped_release release;
              summary = scene::run_scene(s, o);
            }
            if (raised) throw std::move(*raised);
            return json_to_python(summary.ToJson());
          },
          py::arg("out") = py::none(), py::arg("threads") = -1, py::arg("steps") = -1,
          py::arg("resume") = false, py::arg("quiet") = true,
          "Runs the scene as `demcal run` does (same outputs in `out`, default the scene's "
          "output.dir) and returns summary.json as a dict. threads -1: the scene's; steps -1: "
          "the scene's. Ctrl-C stops it within 100 steps with checkpoint.bin at that step and "
          "raises KeyboardInterrupt; run(resume=True) continues it bitwise.")
      .def(
          "world",
          [](const scene::SceneDescription& s, int threads) {
            PyWorld w;
            {
              py::gil_scoped_release release;
              w.prepared = std::make_unique<scene::PreparedWorld>(scene::build_world(s, threads));
            }
            return w;
          },
          py::arg("threads") = -1,
          "Builds the World as `demcal run` does before its first step (bonds made, time step "
          "set).");
  m.def("load_scene", &scene::load_scene, py::arg("file"),
        "Reads a scene file; raises ConfigError naming the file, key and line.");
  m.def("parse_scene", &scene::parse_scene, py::arg("text"), py::arg("file"),
        "Parses scene TOML text; relative paths in it are taken from `file`'s folder.");

  py::class_<PyWorld>(m, "World", "A built scene, stepped from Python. Arrays in particle-id order.")
      .def(
          "step",
          [](PyWorld& pw, int64_t n, py::object progress) {
            if (n < 0) throw py::value_error("step: n must be >= 0");
            World& w = pw.w();
            int64_t done = 0;
            bool ok = true;
            while (ok && done < n) {
              const int64_t block = std::min(kStepBlock, n - done);
              {
                py::gil_scoped_release release;
                for (int64_t k = 0; k < block && ok; ++k, ++done) ok = w.step();
              }
              if (PyErr_CheckSignals() != 0) throw py::error_already_set();
              if (!progress.is_none()) progress(done, n);
            }
            return ok;
          },
          py::arg("n") = 1, py::arg("progress") = py::none(),
          "Takes n steps; returns False when the run went unstable or lost a particle (see "
          "status). progress(done, n) is called every 500 steps. Ctrl-C raises "
          "KeyboardInterrupt between blocks of 500 steps, the World at a whole step.")
      .def_property_readonly("status", [](PyWorld& pw) {
        const WorldStatus& s = pw.w().status();
        return py::dict(py::arg("ok") = s.ok(), py::arg("message") = s.message);
      })
      .def_property_readonly("num_particles", [](PyWorld& pw) { return pw.w().num_particles(); })
      .def_property_readonly("step_count", [](PyWorld& pw) { return pw.w().step_count(); })
      .def_property_readonly("time", [](PyWorld& pw) { return pw.w().time(); }, "[s]")
      .def_property_readonly("dt", [](PyWorld& pw) { return pw.w().time_step(); }, "[s]")
      .def_property_readonly("dt_critical", [](PyWorld& pw) { return pw.prepared->dt_critical; },
                             "[s] the critical estimate after bonding, before any step")
      .def_property_readonly("bonds_created", [](PyWorld& pw) { return pw.prepared->bonds_created; })
      .def_property_readonly("positions", [](PyWorld& pw) { return xy_array(pw.w().positions()); },
                             "(n, 2) [m] centres (a copy)")
      .def_property_readonly("velocities", [](PyWorld& pw) { return xy_array(pw.w().velocities()); },
                             "(n, 2) [m/s] (a copy)")
      .def_property_readonly("spins", [](PyWorld& pw) { return copy_array(pw.w().spins()); },
                             "(n,) [rad/s], counter-clockwise positive (a copy)")
      .def_property_readonly("contact_forces",
                             [](PyWorld& pw) { return xy_array(pw.w().contact_forces()); },
                             "(n, 2) [N] contact force of the last step, without gravity or damping (a copy)")
      .def_property_readonly(
          "radii", [](py::object self) { return view_array(self.cast<PyWorld&>().w().radii(), self); },
          "(n,) [m] (read-only view)")
      .def_property_readonly(
          "masses", [](py::object self) { return view_array(self.cast<PyWorld&>().w().masses(), self); },
          "(n,) [kg] (read-only view; mass model of docs/scene-format.md)")
      .def_property_readonly(
          "groups",
          [](py::object self) { return view_array(self.cast<PyWorld&>().w().particle_groups(), self); },
          "(n,) group index of each particle (read-only view)")
      .def_property_readonly(
          "materials",
          [](py::object self) { return view_array(self.cast<PyWorld&>().w().particle_materials(), self); },
          "(n,) material index of each particle (read-only view)")
      .def_property_readonly(
          "bonds",
          [](PyWorld& pw) {
            const std::vector<Bond>& b = pw.w().bonds();
            const auto n = static_cast<py::ssize_t>(b.size());
            py::array_t<int32_t> i(n), j(n);
            py::array_t<bool> intact(n);
            py::array_t<double> length(n);
            for (py::ssize_t k = 0; k < n; ++k) {
              i.mutable_at(k) = b[k].i;
              j.mutable_at(k) = b[k].j;
              intact.mutable_at(k) = b[k].intact;
              length.mutable_at(k) = b[k].length;
            }
            return py::dict(py::arg("i") = i, py::arg("j") = j, py::arg("intact") = intact,
                            py::arg("length") = length);
          },
          "All bonds ever made: dict of arrays i, j (particle ids), intact, length [m]")
      .def_property_readonly(
          "breaks",
          [](PyWorld& pw) {
            const std::vector<BondBreak>& b = pw.w().bond_breaks();
            const auto n = static_cast<py::ssize_t>(b.size());
            py::array_t<int64_t> step(n);
            py::array_t<int32_t> bond(n);
            py::array_t<double> x(n), y(n);
            py::list mode;
            for (py::ssize_t k = 0; k < n; ++k) {
              step.mutable_at(k) = b[k].step + 1;  // as breaks.csv: the step count after the step
              bond.mutable_at(k) = b[k].bond;
              x.mutable_at(k) = b[k].position.x;
              y.mutable_at(k) = b[k].position.y;
              mode.append(to_string(b[k].mode));
            }
            return py::dict(py::arg("step") = step, py::arg("bond") = bond, py::arg("x") = x,
                            py::arg("y") = y, py::arg("mode") = mode);
          },
          "Bond breaks so far, as breaks.csv: dict of arrays step (the step count at the end of "
          "the step in which the bond broke), bond (index into bonds), x, y [m] (the "
          "contact point), mode ('tension', 'shear', 'compression')")
      .def("kinetic_energy", [](PyWorld& pw) { return pw.w().kinetic_energy(); }, "[J]")
      .def(
          "write_snapshot",
          [](PyWorld& pw, const std::filesystem::path& folder, bool vtk) {
            std::filesystem::create_directories(folder);
            scene::SnapshotWriter(folder, vtk).write(pw.w());
          },
          py::arg("folder"), py::arg("vtk") = false,
          "Writes particles_<step>.csv of the current state into `folder`, the file `demcal run` "
          "writes at that step (and particles_<step>.vtk with vtk=True).")
      .def(
          "set_velocities",
          [](PyWorld& pw, py::array_t<double, py::array::c_style | py::array::forcecast> velocities,
             std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>> spins,
             std::optional<std::vector<int>> ids) {
            World& w = pw.w();
            std::vector<int> which;
            if (ids) {
              which = *ids;
            } else {
              which.resize(static_cast<std::size_t>(w.num_particles()));
              for (int k = 0; k < w.num_particles(); ++k) which[k] = k;
            }
            const auto m = static_cast<py::ssize_t>(which.size());
            if (velocities.ndim() != 2 || velocities.shape(0) != m || velocities.shape(1) != 2)
              throw py::value_error("set_velocities: velocities must have shape (" +
                                    std::to_string(m) + ", 2)");
            if (spins && (spins->ndim() != 1 || spins->shape(0) != m))
              throw py::value_error("set_velocities: spins must have shape (" + std::to_string(m) + ",)");
            const auto v = velocities.unchecked<2>();
            const std::vector<double>& now = w.spins();
            const std::vector<double> old_spins(now.begin(), now.end());
            for (py::ssize_t k = 0; k < m; ++k) {
              const int id = which[k];
              if (id < 0 || id >= w.num_particles())
                throw py::index_error("set_velocities: no particle " + std::to_string(id));
              const double spin = spins ? spins->at(k) : old_spins[id];
              w.set_velocity(id, Vec2{v(k, 0), v(k, 1)}, spin);
            }
          },
          py::arg("velocities"), py::arg("spins") = py::none(), py::arg("ids") = py::none(),
          "Sets velocities [m/s] ((m, 2), for `ids` or every particle in id order) and spins "
          "[rad/s] ((m,); None: unchanged) from the next step on. A component fixed by the "
          "particle's group keeps its prescribed value; a particle that does not rotate keeps "
          "spin 0.")
      .def_property_readonly(
          "group_names",
          [](PyWorld& pw) {
            std::vector<std::string> names;
            for (const Group& g : pw.w().groups()) names.push_back(g.name);
            return names;
          },
          "Names of the groups; World.groups holds each particle's index into this list")
      .def(
          "set_group_motion",
          [](PyWorld& pw, const std::string& name, std::optional<std::vector<double>> velocity,
             std::optional<double> spin, std::optional<std::vector<bool>> fix) {
            World& w = pw.w();
            const int g = w.find_group(name);
            if (g < 0) throw py::value_error("set_group_motion: no group '" + name + "'");
            Group& group = w.groups()[g];
            if (velocity) {
              if (velocity->size() != 2) throw py::value_error("set_group_motion: velocity is (vx, vy)");
              group.velocity = Vec2{(*velocity)[0], (*velocity)[1]};
            }
            if (spin) group.spin = *spin;
            if (fix) {
              if (fix->size() != 3) throw py::value_error("set_group_motion: fix is (x, y, spin)");
              const uint8_t f = static_cast<uint8_t>(((*fix)[0] ? kFixX : 0) | ((*fix)[1] ? kFixY : 0) |
                                                     ((*fix)[2] ? kFixSpin : 0));
              w.set_group_fix(g, f);
            }
          },
          py::arg("group"), py::arg("velocity") = py::none(), py::arg("spin") = py::none(),
          py::arg("fix") = py::none(),
          "Changes a group's prescribed motion from the next step on: velocity (vx, vy) [m/s] "
          "and spin [rad/s] of its fixed components, and which components are fixed, "
          "fix = (x, y, spin) as bools.");
}

}  // namespace demcal::python
