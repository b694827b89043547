// The rod effect: a rigid box dragged at constant velocity, the grains' force on it recorded.
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/effect_registry.hpp"
#include "dem/intruders.hpp"
#include "dem/intruders_internal.hpp"

namespace scincus::dem {

// The rod's geometry at t = 0 and its checks.
BodyBox rod_box(const Scene& scene, const IntruderSettings& rod, double surface_z) {
  const auto& box = scene.container.size_m;
  const double x0 = rod.start_x_m > 0.0 ? rod.start_x_m : 0.25 * box[0];
  const double y0 = rod.y_m > 0.0 ? rod.y_m : 0.5 * box[1];
  const double z0 = surface_z - rod.depth_m;
  const BodyBox b = horizontal_box({x0, y0, z0}, core::deg_to_rad(rod.psi_deg), rod.size_m[0],
                                   rod.size_m[1], rod.size_m[2]);
  // Extent of the rod in x and y (its footprint), over the whole drag.
  const double ex = std::abs(b.axis[0].x) * b.half.x + std::abs(b.axis[1].x) * b.half.y;
  const double ey = std::abs(b.axis[0].y) * b.half.x + std::abs(b.axis[1].y) * b.half.y;
  const double travel = rod.speed_m_s * scene.run.duration_s;
  const double x_lo = std::min(x0, x0 + travel) - ex, x_hi = std::max(x0, x0 + travel) + ex;
  const std::string file = scene.file.string();
  const std::string p = "intruder." + rod.name + ".";
  if (z0 - b.half.z < 0.0) {
    throw core::InputError(file, p + "depth_m", core::format_value(rod.depth_m),
                           "the rod must stay inside the box: its bottom would be below the floor "
                           "(bed surface at " +
                               core::format_value(surface_z) + " m)");
  }
  if (x_lo < 0.0 || x_hi > box[0]) {
    throw core::InputError(file, p + "start_x_m", core::format_value(x0),
                           "the rod must stay inside the box: over the drag it spans x from " +
                               core::format_value(x_lo) + " to " + core::format_value(x_hi) +
                               " m, the box " + core::format_value(box[0]) + " m");
  }
  if (y0 - ey < 0.0 || y0 + ey > box[1]) {
    throw core::InputError(file, p + "y_m", core::format_value(y0),
                           "the rod must stay inside the box (y extent " +
                               core::format_value(2 * ey) + " m, box " +
                               core::format_value(box[1]) + " m)");
  }
  return b;
}

Vec3 RodRecord::mean_force(double from_s) const {
  Vec3 sum;
  int count = 0;
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (times_s[i] < from_s) continue;
    sum = sum + forces_n[i];
    ++count;
  }
  return count ? (1.0 / count) * sum : Vec3{};
}

// ---------------------------------------------------------------------------------------------
// Rod

class RodDrag final : public Effect {
 public:
  RodDrag(const Scene& scene, const IntruderSettings& rod, double surface_z)
      : box0_(rod_box(scene, rod, surface_z)),
        speed_(rod.speed_m_s),
        interval_(scene.recorders.interval_s),
        contacts_(choose_body_contacts(scene)),
        name_("RodDrag:" + rod.name) {
    record_.name = rod.name;
    record_.psi_deg = rod.psi_deg;
    record_.area_m2 = rod.size_m[0] * rod.size_m[2];
    record_.axis = box0_.axis[0];
    box0_.velocity = {speed_, 0.0, 0.0};
  }
  std::string_view name() const override { return name_; }
  Phase phase() const override { return Phase::intruder_forces; }
  void apply(Engine& e) override {
    std::vector<BodyBox> boxes{box0_};
    boxes[0].centre.x += speed_ * e.time();
    contacts_(e, boxes, force_, torque_, overlaps_);
    // Each sample is the mean force over its interval (every step counts: grain impacts on the
    // rod are impulsive, and point samples of them alias).
    sum_ = sum_ + force_[0];
    ++count_;
    if (e.time() + 0.5 * e.dt() >= next_sample_) {
      record_.times_s.push_back(e.time());
      record_.forces_n.push_back((1.0 / count_) * sum_);
      sum_ = Vec3{};
      count_ = 0;
      next_sample_ += interval_;
    }
  }
  const RodRecord& record() const { return record_; }
  void add_overlaps(OverlapHistogram& histogram) const override {
    for (double o : overlaps_) histogram.add(o);
  }

 private:
  BodyBox box0_;
  double speed_, interval_;
  BodyContactFn contacts_;
  std::string name_;
  RodRecord record_;
  std::vector<Vec3> force_, torque_;
  std::vector<double> overlaps_;
  double next_sample_ = 0.0;
  Vec3 sum_;
  int count_ = 0;
};

const RodRecord& rod_record(const Effect& rod_effect) {
  return static_cast<const RodDrag&>(rod_effect).record();
}

std::vector<std::unique_ptr<Effect>> make_rods(const Scene& scene, Engine&,
                                               const SetupContext& setup) {
  std::vector<std::unique_ptr<Effect>> out;
  for (const auto& rod : scene.intruders) {
    out.push_back(std::make_unique<RodDrag>(scene, rod, setup.bed_surface_z_m));
  }
  return out;
}

const RodRecord* find_rod_record(Engine& engine, const std::string& name) {
  for (const RodRecord* r : rod_records(engine)) {
    if (r->name == name) return r;
  }
  return nullptr;
}

std::vector<const RodRecord*> rod_records(Engine& engine) {
  std::vector<const RodRecord*> out;
  engine.for_each_effect([&](Effect& e) {
    if (auto* rod = dynamic_cast<RodDrag*>(&e)) out.push_back(&rod->record());
  });
  return out;
}

}  // namespace scincus::dem
