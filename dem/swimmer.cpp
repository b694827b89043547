// The swimmer effect: a segmented body whose joints follow the wave, free in position and
// heading (Newton–Euler), with the joint torques recorded (inverse dynamics).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/effect_registry.hpp"
#include "dem/intruders.hpp"
#include "dem/intruders_internal.hpp"
#include "dem/robot_wave.hpp"

namespace scincus::dem {

namespace {

// The body's shape in its own frame (head towards +x, centre of mass at the origin): segment
// centres and angles, from the wave (docs/REFERENCE.md §4).
struct Shape {
  std::vector<Vec3> centre;  // z = 0
  std::vector<double> angle;
  std::vector<Vec3> joint;  // joint k between segments k and k+1
};

class SwimmerModel {
 public:
  SwimmerModel(const SwimmerSettings& s)
      : s_(s), wave_(s.length_m, std::max(s.a_over_lambda, 1e-12), s.xi, s.f_hz) {
    const int n = s.segments;
    seg_length_ = s.length_m / n;
    double total = 0.0;
    for (int k = 0; k < n; ++k) {
      const double frac = (k + 0.5) / n;
      width_.push_back(s.width_m * (1.0 - frac * (1.0 - s.tail_width_ratio)));
      total += width_.back();
    }
    for (int k = 0; k < n; ++k) {
      mass_.push_back(s.mass_kg * width_[k] / total);
      inertia_.push_back(mass_[k] * (seg_length_ * seg_length_ + width_[k] * width_[k]) / 12.0);
    }
    if (s.wave == WaveForm::sandfish) {
      lambda_ = wave_.lambda_m();
    } else {
      const RobotWave robot = robot_wave(n, s.xi, s.a_over_lambda, s.beta0_rad);
      beta0_ = robot.beta0_rad;
      lambda_ = robot.lambda_over_length * s.length_m;  // lab frame, as the sandfish form's
    }
  }
  int segments() const { return s_.segments; }
  double segment_length() const { return seg_length_; }
  double width(int k) const { return width_[k]; }
  double mass(int k) const { return mass_[k]; }
  double inertia(int k) const { return inertia_[k]; }
  double wave_speed() const { return lambda_ * s_.f_hz; }
  double lambda() const { return lambda_; }

  Shape shape(double t) const {
    const int n = s_.segments;
    std::vector<double> phi(n);
    const double ramp = s_.ramp_cycles > 0.0 ? std::min(1.0, t * s_.f_hz / s_.ramp_cycles) : 1.0;
    if (s_.wave == WaveForm::sandfish && s_.a_over_lambda > 0.0) {
      // Segment directions along the chords between joint points of the inextensible wave.
      for (int k = 0; k < n; ++k) {
        const auto a = wave_.midline(k * seg_length_, t);
        const auto b = wave_.midline((k + 1) * seg_length_, t);
        phi[k] = std::atan2(a.y() - b.y(), a.x() - b.x());
      }
    } else if (s_.wave == WaveForm::robot) {
      robot_segment_directions(beta0_, s_.xi, core::kTwoPi * s_.f_hz * t, phi);
    }
    double mean = 0.0;
    for (double a : phi) mean += a;
    mean /= n;
    Shape out;
    Vec3 q{0, 0, 0};
    std::vector<Vec3> ends{q};
    for (int k = 0; k < n; ++k) {
      const double a = ramp * (phi[k] - mean);
      out.angle.push_back(a);
      q = q - seg_length_ * Vec3{std::cos(a), std::sin(a), 0.0};
      ends.push_back(q);
    }
    Vec3 com;
    double m_total = 0.0;
    for (int k = 0; k < n; ++k) {
      out.centre.push_back(0.5 * (ends[k] + ends[k + 1]));
      com = com + mass_[k] * out.centre.back();
      m_total += mass_[k];
    }
    com = (1.0 / m_total) * com;
    for (auto& c : out.centre) c = c - com;
    for (int k = 1; k < n; ++k) out.joint.push_back(ends[k] - com);
    return out;
  }

 private:
  SwimmerSettings s_;
  core::BodyWave wave_;
  double seg_length_ = 0.0, lambda_ = 0.0, beta0_ = 0.0;
  std::vector<double> width_, mass_, inertia_;
};

Vec3 rotate_z(Vec3 v, double a) {
  return {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y, v.z};
}

// State shared by the swimmer's two effects (contacts in intruder_forces, Newton–Euler in
// intruder_dynamics).
struct SwimmerState {
  SwimmerModel model;
  BodyContactFn contacts;
  double z = 0.0;
  Vec3 com;              // lab position of the centre of mass (z fixed unless free_depth)
  Vec3 velocity;         // of the centre of mass
  double heading = 0.0;  // body frame angle
  double heading_rate = 0.0;
  double angular_momentum = 0.0;  // about the centre of mass, z
  double total_mass = 0.0;
  std::vector<BodyBox> boxes;
  std::vector<Vec3> force, torque;  // grain forces and torques (about segment centres)
  std::vector<double> overlaps;     // δ/r of the last step's grain–body contacts
  std::vector<Vec3> last_velocity;  // segment centre velocities of the previous step
  std::vector<double> last_omega;
  bool have_last = false;
  double interval = 1e-3, next_sample = 0.0;
  bool record_torques = true;
  bool free_depth = false;
  double gravity_z = 0.0;  // the declared gravity's vertical component (0 when absent)
  SwimmerRecord record;

  SwimmerState(const Scene& scene, const SwimmerSettings& s, const SetupContext& setup)
      : model(s), contacts(choose_body_contacts(scene)) {
    z = setup.bed_surface_z_m - s.depth_m;
    const auto& box = scene.container.size_m;
    com = {s.start_x_m > 0.0 ? s.start_x_m : 0.5 * box[0], 0.5 * box[1], z};
    for (int k = 0; k < model.segments(); ++k) total_mass += model.mass(k);
    interval = scene.recorders.interval_s;
    free_depth = s.free_depth;
    gravity_z = setup.gravity_m_s2.z;
    record_torques = scene.recorders.joint_torques;
    record.wave_speed_m_s = model.wave_speed();
    record.lambda_m = model.lambda();
    record.settle_s = (s.ramp_cycles + 1.0) / s.f_hz;
    record.torque.name = "torque";
    record.torque.units = "N m";
    record.torque.sign_convention = core::kTorqueSign;
    const int n = model.segments();
    record.torque.positions_s_m.push_back(0.0);
    for (int k = 1; k < n; ++k) record.torque.positions_s_m.push_back(k * model.segment_length());
    record.torque.positions_s_m.push_back(s.length_m);
  }

  // Lab boxes and segment velocities at time t from the current pose and heading rate.
  void place(double t) {
    const double h = 1e-6 / model.wave_speed() * model.lambda();  // ~1e-6 of a period
    const Shape s0 = model.shape(t), sm = model.shape(t - h), sp = model.shape(t + h);
    const int n = model.segments();
    // Heading rate from the angular momentum with the shape's own rates (Newton–Euler of a body
    // with time-varying shape): L = θ̇ (Σ m r² + Σ I) + Σ m (r × ṙ) + Σ I φ̇.
    double inertia = 0.0, internal = 0.0;
    std::vector<Vec3> rdot(n);
    std::vector<double> phidot(n);
    for (int k = 0; k < n; ++k) {
      rdot[k] = (0.5 / h) * (sp.centre[k] - sm.centre[k]);
      phidot[k] = (sp.angle[k] - sm.angle[k]) / (2.0 * h);
      const Vec3 r = s0.centre[k];
      inertia += model.mass(k) * dot(r, r) + model.inertia(k);
      internal += model.mass(k) * cross(r, rdot[k]).z + model.inertia(k) * phidot[k];
    }
    heading_rate = (angular_momentum - internal) / inertia;
    boxes.resize(n);
    for (int k = 0; k < n; ++k) {
      const Vec3 r = rotate_z(s0.centre[k], heading);
      BodyBox b = horizontal_box(com + r, heading + s0.angle[k], model.segment_length(),
                                 model.width(k), segment_height);
      b.velocity = velocity + heading_rate * Vec3{-r.y, r.x, 0.0} + rotate_z(rdot[k], heading);
      b.angular_velocity = {0.0, 0.0, heading_rate + phidot[k]};
      boxes[k] = b;
    }
    joints.clear();
    for (const Vec3& j : s0.joint) joints.push_back(com + rotate_z(j, heading));
  }

  double segment_height = 0.016;
  std::vector<Vec3> joints;
  std::vector<std::vector<double>> torque_rows;
  std::vector<double> torque_times;

  const SwimmerRecord& finish() {
    record.torque.times_s = torque_times;
    record.torque.values.resize(Eigen::Index(torque_rows.size()),
                                Eigen::Index(record.torque.positions_s_m.size()));
    for (std::size_t r = 0; r < torque_rows.size(); ++r) {
      for (std::size_t c = 0; c < torque_rows[r].size(); ++c) {
        record.torque.values(Eigen::Index(r), Eigen::Index(c)) = torque_rows[r][c];
      }
    }
    return record;
  }
};

class SwimmerContacts final : public Effect {
 public:
  explicit SwimmerContacts(std::shared_ptr<SwimmerState> s) : s_(std::move(s)) {}
  std::string_view name() const override { return "Swimmer"; }
  Phase phase() const override { return Phase::intruder_forces; }
  void apply(Engine& e) override {
    s_->place(e.time());
    s_->contacts(e, s_->boxes, s_->force, s_->torque, s_->overlaps);
  }
  void add_overlaps(OverlapHistogram& histogram) const override {
    for (double o : s_->overlaps) histogram.add(o);
  }
  std::shared_ptr<SwimmerState> s_;
};

class SwimmerDynamics final : public Effect {
 public:
  explicit SwimmerDynamics(std::shared_ptr<SwimmerState> s) : s_(std::move(s)) {}
  std::string_view name() const override { return "SwimmerNewtonEuler"; }
  Phase phase() const override { return Phase::intruder_dynamics; }
  void apply(Engine& e) override {
    SwimmerState& s = *s_;
    const int n = s.model.segments();
    const double dt = e.dt();
    // Net planar force and torque about the centre of mass.
    Vec3 f_total;
    double tau = 0.0;
    for (int k = 0; k < n; ++k) {
      f_total = f_total + s.force[k];
      tau += s.torque[k].z + cross(s.boxes[k].centre - s.com, s.force[k]).z;
    }
    // Joint torques (inverse dynamics), before the state moves on: segment accelerations from
    // the change of their velocities over the last step.
    if (e.time() + 0.5 * dt >= s.next_sample) {
      s.next_sample += s.interval;
      s.record.times_s.push_back(e.time());
      s.record.x_m.push_back(s.com.x);
      s.record.y_m.push_back(s.com.y);
      s.record.z_m.push_back(s.com.z);
      s.record.heading_rad.push_back(s.heading);
      if (s.record_torques && s.have_last) {
        std::vector<double> row(std::size_t(n) + 1, 0.0);
        for (int j = 0; j + 1 < n; ++j) {
          // τ_j: moment the head side exerts on the tail side (segments > j) about joint j,
          // τ_j = Σ_{k>j} [I_k α_k + ((p_k − p_j) × (m_k a_k − F_k))_z − τ_k].
          double t = 0.0;
          for (int k = j + 1; k < n; ++k) {
            const Vec3 a = (1.0 / dt) * (s.boxes[k].velocity - s.last_velocity[k]);
            const double alpha = (s.boxes[k].angular_velocity.z - s.last_omega[k]) / dt;
            const Vec3 arm = s.boxes[k].centre - s.joints[j];
            t += s.model.inertia(k) * alpha + cross(arm, s.model.mass(k) * a - s.force[k]).z -
                 s.torque[k].z;
          }
          // With the head towards +x, a positive z moment on the tail side turns it to the
          // right: the body bends toward its right, which kTorqueSign counts negative.
          row[std::size_t(j) + 1] = -t;
        }
        s.torque_rows.push_back(row);
        s.torque_times.push_back(e.time());
      }
    }
    s.last_velocity.resize(n);
    s.last_omega.resize(n);
    for (int k = 0; k < n; ++k) {
      s.last_velocity[k] = s.boxes[k].velocity;
      s.last_omega[k] = s.boxes[k].angular_velocity.z;
    }
    s.have_last = true;
    // Symplectic Euler for the free planar motion, and the vertical when the depth is free (the
    // body stays level: no pitch or roll).
    s.velocity.x += dt * f_total.x / s.total_mass;
    s.velocity.y += dt * f_total.y / s.total_mass;
    s.com.x += dt * s.velocity.x;
    s.com.y += dt * s.velocity.y;
    if (s.free_depth) {
      s.velocity.z += dt * (f_total.z / s.total_mass + s.gravity_z);
      s.com.z += dt * s.velocity.z;
      if (s.com.z - 0.5 * s.segment_height < 0.0) {
        throw BlowUp("the free swimmer reached the floor (z = " + std::to_string(s.com.z) +
                     " m); body-wall contacts are not modelled");
      }
    }
    s.angular_momentum += dt * tau;
    s.heading += dt * s.heading_rate;
  }
  std::shared_ptr<SwimmerState> s_;
};

}  // namespace

double SwimmerRecord::forward_speed(double from_s) const {
  std::size_t first = times_s.size();
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (times_s[i] >= from_s) {
      first = i;
      break;
    }
  }
  if (first + 1 >= times_s.size()) return 0.0;
  const std::size_t last = times_s.size() - 1;
  return (x_m[last] - x_m[first]) / (times_s[last] - times_s[first]);
}

const SwimmerRecord* swimmer_record(Engine& engine) {
  auto* dynamics = engine.find_effect<SwimmerDynamics>();
  return dynamics ? &dynamics->s_->finish() : nullptr;
}

std::vector<std::unique_ptr<Effect>> make_swimmer(const Scene& scene, Engine&,
                                                  const SetupContext& setup) {
  auto state = std::make_shared<SwimmerState>(scene, *scene.swimmer, setup);
  state->segment_height = scene.swimmer->height_m;
  std::vector<std::unique_ptr<Effect>> out;
  out.push_back(std::make_unique<SwimmerContacts>(state));
  out.push_back(std::make_unique<SwimmerDynamics>(state));
  return out;
}

std::vector<BodyBox> swimmer_start_boxes(const Scene& scene, double surface_z) {
  std::vector<BodyBox> boxes;
  SwimmerState s(scene, *scene.swimmer, setup_context(scene, surface_z));
  s.segment_height = scene.swimmer->height_m;
  s.place(0.0);
  const auto& box = scene.container.size_m;
  for (const auto& b : s.boxes) {
    if (b.centre.z - b.half.z < 0.0 || b.centre.x < 0.0 || b.centre.x > box[0]) {
      throw core::InputError(scene.file.string(), "swimmer.depth_m",
                             core::format_value(scene.swimmer->depth_m),
                             "the swimmer must start inside the box");
    }
    boxes.push_back(b);
  }
  return boxes;
}

double swimmer_surface_speed(const SwimmerSettings& sw) {
  const SwimmerModel model(sw);
  const int n = model.segments();
  const double period = 1.0 / sw.f_hz;
  const double t0 = std::max(0.0, sw.ramp_cycles) * period;  // full amplitude from here on
  const double h = 1e-6 * period;
  constexpr int kPhases = 256;
  double shape_speed = 0.0;
  for (int q = 0; q < kPhases; ++q) {
    const double t = t0 + period * q / kPhases;
    const Shape s0 = model.shape(t), sm = model.shape(t - h), sp = model.shape(t + h);
    for (int k = 0; k < n; ++k) {
      const Vec3 rdot = (0.5 / h) * (sp.centre[k] - sm.centre[k]);
      const double phidot = (sp.angle[k] - sm.angle[k]) / (2.0 * h);
      const double c = std::cos(s0.angle[k]), si = std::sin(s0.angle[k]);
      for (const double along : {-0.5, 0.5}) {
        for (const double across : {-0.5, 0.5}) {
          const Vec3 arm{along * model.segment_length() * c - across * model.width(k) * si,
                         along * model.segment_length() * si + across * model.width(k) * c, 0.0};
          shape_speed = std::max(shape_speed, norm(rdot + phidot * Vec3{-arm.y, arm.x, 0.0}));
        }
      }
    }
  }
  return shape_speed + model.wave_speed();
}

}  // namespace scincus::dem
