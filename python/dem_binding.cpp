// scincus.dem.run: a DEM scene (a TOML file or TOML text) run as `scincus dem run` runs it,
// returning the summary and the arrays (intruder forces, the swimmer's path and torques, the
// final grains) as numpy views of the result.
#include <filesystem>
#include <optional>
#include <string>

#include "dem/scene.hpp"
#include "dem/shipped_scenes.hpp"
#include "dem/simulation.hpp"
#include "python/bindings.hpp"

namespace scincus::python {
namespace {

// n x 3 view of a vector of Vec3 (three contiguous doubles each).
py::array_t<double> vec3_view(const std::vector<dem::Vec3>& v, py::handle owner) {
  static_assert(sizeof(dem::Vec3) == 3 * sizeof(double));
  static const dem::Vec3 empty{};
  return py::array_t<double>({py::ssize_t(v.size()), py::ssize_t(3)},
                             {py::ssize_t(sizeof(dem::Vec3)), py::ssize_t(sizeof(double))},
                             v.empty() ? &empty.x : &v.front().x, owner);
}

py::tuple vec3_tuple(const dem::Vec3& v) {
  return py::make_tuple(v.x, v.y, v.z);
}

// scene: a path to a scene file, or the TOML text of one (a string holding a newline).
dem::Scene scene_from(const py::object& scene) {
  if (py::isinstance<py::str>(scene)) {
    const auto text = scene.cast<std::string>();
    if (text.find('\n') != std::string::npos) return dem::parse_scene(text, "<scene text>");
    return dem::load_scene_or_shipped(text);
  }
  return dem::load_scene(py::str(scene).cast<std::string>());
}

dem::RunResult run(const py::object& scene_argument, std::optional<std::int64_t> steps, int threads,
                   const py::object& bed, const py::object& out) {
  const dem::Scene scene = scene_from(scene_argument);
  dem::RunOptions options;
  if (!bed.is_none()) options.bed = py::str(bed).cast<std::string>();
  if (steps) {
    if (*steps < 0) throw core::InputError("", "steps", std::to_string(*steps), "non-negative");
    options.steps = *steps;
  }
  options.threads = threads;
  const std::string out_path = out.is_none() ? std::string() : py::str(out).cast<std::string>();
  if (!out_path.empty()) options.checkpoint = out_path + ".checkpoint.h5";
  py::gil_scoped_release release;
  dem::RunResult result = dem::run_scene(scene, options);
  if (!out_path.empty()) dem::write_run(out_path, scene, result);
  return result;
}

}  // namespace

void register_dem(py::module_& parent) {
  py::module_ m = parent.def_submodule("dem", "The granular discrete element engine.");

  py::class_<dem::IntruderSummary>(m, "IntruderSummary", "Grain force on one intruder.")
      .def_readonly("name", &dem::IntruderSummary::name)
      .def_property_readonly(
          "mean_force_n", [](const dem::IntruderSummary& i) { return vec3_tuple(i.mean_force_n); },
          "mean over the second half of the run, N (x, y, z)")
      .def_readonly("psi_deg", &dem::IntruderSummary::psi_deg)
      .def_readonly("area_m2", &dem::IntruderSummary::area_m2)
      .def_property_readonly("axis",
                             [](const dem::IntruderSummary& i) { return vec3_tuple(i.axis); })
      .def_property_readonly("times_s",
                             [](py::object self) {
                               return vector_view(self.cast<const dem::IntruderSummary&>().times_s,
                                                  self);
                             })
      .def_property_readonly("forces_n", [](py::object self) {
        return vec3_view(self.cast<const dem::IntruderSummary&>().forces_n, self);
      });

  auto swimmer_vector = [](std::vector<double> dem::SwimmerSummary::*member) {
    return [member](py::object self) {
      return vector_view(self.cast<const dem::SwimmerSummary&>().*member, self);
    };
  };
  py::class_<dem::SwimmerSummary>(m, "SwimmerSummary", "The swimmer's motion and joint torques.")
      .def_readonly("v_x_m_s", &dem::SwimmerSummary::v_x_m_s)
      .def_readonly("eta", &dem::SwimmerSummary::eta)
      .def_readonly("wave_speed_m_s", &dem::SwimmerSummary::wave_speed_m_s)
      .def_readonly("lambda_m", &dem::SwimmerSummary::lambda_m)
      .def_property_readonly("times_s", swimmer_vector(&dem::SwimmerSummary::times_s))
      .def_property_readonly("x_m", swimmer_vector(&dem::SwimmerSummary::x_m))
      .def_property_readonly("y_m", swimmer_vector(&dem::SwimmerSummary::y_m))
      .def_property_readonly("z_m", swimmer_vector(&dem::SwimmerSummary::z_m))
      .def_property_readonly("heading_rad", swimmer_vector(&dem::SwimmerSummary::heading_rad))
      .def_readonly("torque", &dem::SwimmerSummary::torque);

  auto grain_vector = [](auto dem::Particles::*member) {
    return [member](py::object self) {
      return vector_view(self.cast<const dem::Particles&>().*member, self);
    };
  };
  py::class_<dem::Particles>(m, "Grains", "Per-grain arrays (SI), in the engine's order.")
      .def("__len__", &dem::Particles::size)
      .def_property_readonly("x", grain_vector(&dem::Particles::x))
      .def_property_readonly("y", grain_vector(&dem::Particles::y))
      .def_property_readonly("z", grain_vector(&dem::Particles::z))
      .def_property_readonly("vx", grain_vector(&dem::Particles::vx))
      .def_property_readonly("vy", grain_vector(&dem::Particles::vy))
      .def_property_readonly("vz", grain_vector(&dem::Particles::vz))
      .def_property_readonly("radius", grain_vector(&dem::Particles::radius))
      .def_property_readonly("mass", grain_vector(&dem::Particles::mass))
      .def_property_readonly("species", grain_vector(&dem::Particles::species))
      .def_property_readonly("id", grain_vector(&dem::Particles::id));

  py::class_<dem::RunResult>(m, "RunResult", "A DEM run: the summary `scincus dem run` prints.")
      .def_readonly("particles", &dem::RunResult::particles)
      .def_readonly("removed_for_intruders", &dem::RunResult::removed_for_intruders)
      .def_readonly("steps", &dem::RunResult::steps)
      .def_readonly("dt_s", &dem::RunResult::dt_s)
      .def_readonly("collision_time_s", &dem::RunResult::collision_time_s)
      .def_readonly("wall_s", &dem::RunResult::wall_s)
      .def_readonly("particle_steps_per_s", &dem::RunResult::particle_steps_per_s)
      .def_property_readonly(
          "termination",
          [](const dem::RunResult& r) { return std::string(core::to_string(r.termination)); },
          "converged (contacts resolved) or poor_fit (p99 overlap above run.overlap_p99_limit)")
      .def_readonly("message", &dem::RunResult::message)
      .def_readonly("effects", &dem::RunResult::effects)
      .def_readonly("max_overlap_over_radius", &dem::RunResult::max_overlap_over_radius)
      .def_readonly("surface_z_m", &dem::RunResult::surface_z_m)
      .def_readonly("neighbour_builds", &dem::RunResult::neighbour_builds)
      .def_readonly("memory_bytes", &dem::RunResult::memory_bytes)
      .def_readonly("intruders", &dem::RunResult::intruders)
      .def_property_readonly("swimmer",
                             [](py::object self) -> py::object {
                               const auto& r = self.cast<const dem::RunResult&>();
                               if (!r.swimmer) return py::none();
                               return py::cast(&*r.swimmer,
                                               py::return_value_policy::reference_internal, self);
                             })
      .def_readonly("grains", &dem::RunResult::final_grains)
      .def("__repr__", [](const dem::RunResult& r) {
        return "RunResult(particles=" + std::to_string(r.particles) +
               ", steps=" + std::to_string(r.steps) + ")";
      });

  m.def("run", &run, py::arg("scene"), py::arg("steps") = py::none(), py::arg("threads") = 0,
        py::arg("bed") = py::none(), py::arg("out") = py::none(),
        "run(scene, steps=None, threads=0, bed=None, out=None)\n\nRuns a DEM scene (the path of "
        "a scene TOML file, or its text): `scincus dem run`. steps overrides run.duration_s; "
        "threads > 0 overrides run.threads; bed: a prepared bed file; out: also write the run "
        "file (HDF5). The GIL is released while it runs.");
}

}  // namespace scincus::python
