#include "rft_model/force_law.hpp"

#include <fmt/format.h>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"

namespace scincus::rft {
namespace {

void require(bool ok, const std::string& file, const char* field, double value, const char* rule) {
  if (!ok) throw core::InputError(file, field, core::format_value(value), rule);
}

std::string toml_string(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (c == '\n') {
      quoted += "\\n";
      continue;
    }
    quoted += c;
  }
  return quoted + "\"";
}

// glass_3mm_dem_medium(): C_S, C_F, C_L (Pa at 7.6 cm), γ of the side drag per length, as in
// rft_model/media/glass_3mm_dem.toml.
constexpr double kGlass3mmDem[4] = {4514.362897079327, 140.45123330914583, 648.5683657188165,
                                    5.900204534547292};
constexpr const char* kGlass3mmDemSource =
    "DEM side drag per length at 7.6 cm depth in 3 mm glass (scincus dem, dem/scenes/calibratio"
    "n_square_rod.toml: 52 500 grains, 15.2 x 8.8 cm box, 16 x 16 mm rods of 40, 60 and 80 mm d"
    "ifferenced so the end faces cancel, 0.2 m/s over 48 mm, psi 0-90 deg in 15 deg steps, bed "
    "seed 1), seed law fitted by scincus rft fit-forcelaw with C_L free, rms 155 Pa; standard e"
    "rrors c_s 107 Pa, c_f 292 Pa, c_l 395 Pa, gamma 1.17; scincus 0.1.0, 2026-12-20";

}  // namespace

Medium Medium::scaled(double factor) const {
  Medium m = *this;
  m.c_s *= factor;
  m.c_f *= factor;
  m.c_l *= factor;
  m.c_perp *= factor;
  m.c_par *= factor;
  return m;
}

void validate(const Medium& m, const std::string& file) {
  if (m.granular()) {
    require(std::isfinite(m.c_s) && m.c_s > 0.0, file, "c_s", m.c_s, "must be finite and > 0");
    require(std::isfinite(m.c_f) && m.c_f >= 0.0, file, "c_f", m.c_f, "must be finite and >= 0");
    // C_L may be negative: F∥(ψ) = C_F cos ψ + C_L (1 − sin ψ) ≥ 0 at every ψ exactly when
    // C_F ≥ 0 and C_F + C_L ≥ 0 (see rft_model/forcelaw_fit.hpp).
    require(std::isfinite(m.c_l), file, "c_l", m.c_l, "must be finite");
    require(std::isfinite(m.gamma) && m.gamma > 0.0, file, "gamma", m.gamma,
            "must be finite and > 0");
    require(m.c_f + m.c_l >= 0.0, file, "c_l", m.c_l,
            "c_f + c_l (the axial drag F_par at psi = 0) must be >= 0: a negative F_par would "
            "push along the motion");
    require(m.c_f > 0.0 || m.c_l > 0.0, file, "c_f", m.c_f,
            "c_f or c_l must be > 0 (no tangential drag: no swimming speed is defined)");
  } else {
    require(std::isfinite(m.c_perp) && m.c_perp > 0.0, file, "c_perp", m.c_perp,
            "must be finite and > 0");
    require(std::isfinite(m.c_par) && m.c_par > 0.0, file, "c_par", m.c_par,
            "must be finite and > 0");
  }
  require(std::isfinite(m.reference_depth_m) && m.reference_depth_m > 0.0, file,
          "reference_depth_m", m.reference_depth_m, "must be finite and > 0");
  require(std::isfinite(m.depth_m) && m.depth_m > 0.0, file, "depth_m", m.depth_m,
          "must be finite and > 0");
}

Medium load_medium(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) {
    throw core::InputError(file, "medium", "", "no such medium file");
  }
  const toml::table table = core::load_toml(path);
  Medium medium;
  medium.source.clear();
  core::load_settings(table, file, "", medium);
  // Every coefficient the law uses must be stated: a silent default would be an invented medium.
  auto need = [&](const char* key, const char* why) {
    if (!table.contains(key)) throw core::InputError(file, key, "", std::string("missing; ") + why);
  };
  need("law", "every medium names its force law (seed, friction or low_reynolds)");
  need("source", "every medium names where its coefficients come from");
  if (medium.granular()) {
    for (const char* key : {"c_s", "c_f", "c_l", "gamma", "reference_depth_m"}) {
      need(key, "the granular laws need c_s, c_f, c_l, gamma and reference_depth_m");
    }
  } else {
    for (const char* key : {"c_perp", "c_par"}) {
      need(key, "the low_reynolds law needs c_perp and c_par");
    }
  }
  if (!table.contains("depth_m")) medium.depth_m = medium.reference_depth_m;
  validate(medium, file);
  return medium;
}

std::string medium_to_toml(const Medium& m) {
  std::string text;
  text += fmt::format("# scincus medium: force-law coefficients per unit area.\n");
  text += fmt::format("name = {}\n", toml_string(m.name));
  text += fmt::format("source = {}\n", toml_string(m.source));
  text += fmt::format("law = \"{}\"\n", to_string(m.law));
  if (m.granular()) {
    text += fmt::format("c_s = {}      # Pa at reference_depth_m\n", m.c_s);
    text += fmt::format("c_f = {}      # Pa\n", m.c_f);
    text += fmt::format("c_l = {}      # Pa\n", m.c_l);
    text += fmt::format("gamma = {}    # dimensionless\n", m.gamma);
  } else {
    text += fmt::format("c_perp = {}   # Pa s/m\n", m.c_perp);
    text += fmt::format("c_par = {}    # Pa s/m\n", m.c_par);
  }
  text += fmt::format("reference_depth_m = {}\n", m.reference_depth_m);
  text += fmt::format("depth_m = {}\n", m.depth_m);
  return text;
}

Medium placeholder_medium() {
  Medium m;
  m.name = "placeholder_glass_3mm";
  m.source =
      "PLACEHOLDER, not measured and not published: coefficient ratios are an assumption "
      "(gamma = 2, C_F/C_S = 0.15, C_L/C_S = 0.125, so F_perp(90 deg)/F_par(0 deg) = 3.25, "
      "docs/REFERENCE.md 3: anisotropy > 3 in grains); magnitude C_S = 1e4 Pa from the estimate "
      "10 rho_bulk g z at 7.6 cm depth. Replace with a DEM rod-drag fit.";
  m.law = ForceLaw::seed;
  m.c_s = 1.0e4;
  m.c_f = 1.5e3;
  m.c_l = 1.25e3;
  m.gamma = 2.0;
  m.reference_depth_m = 0.076;
  m.depth_m = 0.076;
  return m;
}

Medium low_reynolds_medium() {
  Medium m;
  m.name = "low_reynolds_reference";
  m.source = "slender-body resistive force theory in a viscous fluid, c_perp/c_par = 2";
  m.law = ForceLaw::low_reynolds;
  m.c_perp = 2.0;
  m.c_par = 1.0;
  return m;
}

Medium glass_3mm_dem_medium() {
  Medium m;
  m.name = "glass_3mm_dem";
  m.source = kGlass3mmDemSource;
  m.law = ForceLaw::seed;
  m.c_s = kGlass3mmDem[0];
  m.c_f = kGlass3mmDem[1];
  m.c_l = kGlass3mmDem[2];
  m.gamma = kGlass3mmDem[3];
  m.reference_depth_m = 0.076;
  m.depth_m = 0.076;
  return m;
}

Medium named_medium(const std::string& name_or_file) {
  if (name_or_file.empty() || name_or_file == "glass_3mm_dem") return glass_3mm_dem_medium();
  if (name_or_file == "placeholder") return placeholder_medium();
  return load_medium(name_or_file);
}

LawCoefficients<double> effective_coefficients(const Medium& m) {
  const double d = m.depth_factor();
  return {m.c_s * d, m.c_f * d, m.c_l * d, m.gamma, m.c_perp, m.c_par};
}

}  // namespace scincus::rft
