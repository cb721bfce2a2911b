#include "trifuse/sim/ranger_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace trifuse::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kGolden = 2.399963229728653;  // golden angle [rad]
constexpr double kLn2 = 0.69314718055994530942;


EchoSource source_of(Material m) {
  switch (m) {
    case Material::kWall: return EchoSource::kWall;
    case Material::kEndWall: return EchoSource::kEndWall;
    case Material::kFloor: return EchoSource::kFloor;
    case Material::kSurface: return EchoSource::kSurface;
    case Material::kNone: return EchoSource::kNone;
    default: return EchoSource::kTarget;
  }
}

struct Echo {
  double range_m;
  double intensity;
  EchoSource source;
  Material material;
  int part;
};

// Orthonormal pair perpendicular to unit vector a.
void basis(const Eigen::Vector3d& a, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = std::abs(a.z()) < 0.9 ? a.cross(Eigen::Vector3d::UnitZ()).normalized() : a.cross(Eigen::Vector3d::UnitX()).normalized();
  v = a.cross(u);
}
}  // namespace

const char* to_string(EchoSource s) {
  switch (s) {
    case EchoSource::kNone: return "none";
    case EchoSource::kTarget: return "target";
    case EchoSource::kWall: return "wall";
    case EchoSource::kEndWall: return "end_wall";
    case EchoSource::kFloor: return "floor";
    case EchoSource::kSurface: return "surface";
    case EchoSource::kSurfaceBounce: return "surface_bounce";
    case EchoSource::kFloorBounce: return "floor_bounce";
    case EchoSource::kGhost: return "ghost";
    case EchoSource::kOutlier: return "outlier";
    case EchoSource::kDropout: return "dropout";
  }
  return "?";
}

AcousticSimOptions AcousticSimOptions::river() {
  AcousticSimOptions o;
  o.noise_sigma_m = 0.010;
  o.noise_sigma_per_m = 0.003;
  o.outlier_probability = 0.10;
  o.dropout_probability = 0.10;
  o.ghost_probability = 0.01;
  return o;
}

std::vector<Problem> AcousticSimOptions::validate() const {
  Problems p;
  p.require(rays_background >= 8, "rays_background", "must be >= 8 (got " + std::to_string(rays_background) + ")");
  p.require(rays_target >= 8, "rays_target", "must be >= 8 (got " + std::to_string(rays_target) + ")");
  p.require(rays_frame >= 0, "rays_frame", "must be >= 0 (got " + std::to_string(rays_frame) + ")");
  p.require(rays_image >= 0, "rays_image", "must be >= 0 (got " + std::to_string(rays_image) + ")");
  p.require(beam_width_3db_deg > 0 && beam_width_3db_deg < 180, "beam_width_3db_deg",
            "must be in (0, 180) (got " + format_number(beam_width_3db_deg) + ")");
  p.require(echo_threshold_db < 0, "echo_threshold_db", "must be < 0 dB (got " + format_number(echo_threshold_db) + ")");
  p.require(range_resolution_m > 0 && range_resolution_m < 1, "range_resolution_m",
            "must be in (0, 1) (got " + format_number(range_resolution_m) + ")");
  p.require(absorption_db_per_m >= 0, "absorption_db_per_m", "must be >= 0 (got " + format_number(absorption_db_per_m) + ")");
  const auto unit = [&](double v, const char* key) {
    p.require(v >= 0 && v <= 1, key, "must be in [0, 1] (got " + format_number(v) + ")");
  };
  unit(target_reflectivity, "target_reflectivity");
  unit(target_diffuse, "target_diffuse");
  unit(wall_reflectivity, "wall_reflectivity");
  unit(floor_reflectivity, "floor_reflectivity");
  unit(pool_diffuse, "pool_diffuse");
  unit(surface_reflectivity, "surface_reflectivity");
  unit(surface_diffuse, "surface_diffuse");
  unit(outlier_probability, "outlier_probability");
  unit(dropout_probability, "dropout_probability");
  unit(ghost_probability, "ghost_probability");
  p.require(outlier_probability + dropout_probability + ghost_probability <= 1, "outlier_probability",
            "outlier + dropout + ghost probabilities must not exceed 1");
  for (auto [v, key] : {std::pair{target_lobe_deg, "target_lobe_deg"}, std::pair{pool_lobe_deg, "pool_lobe_deg"},
                        std::pair{surface_lobe_deg, "surface_lobe_deg"}})
    p.require(v > 0 && v <= 90, key, "must be in (0, 90] (got " + format_number(v) + ")");
  p.require(assumed_sound_speed_mps > 1300 && assumed_sound_speed_mps < 1700, "assumed_sound_speed_mps",
            "must be in (1300, 1700) (got " + format_number(assumed_sound_speed_mps) + ")");
  p.require(noise_sigma_m >= 0, "noise_sigma_m", "must be >= 0 (got " + format_number(noise_sigma_m) + ")");
  p.require(noise_sigma_per_m >= 0, "noise_sigma_per_m", "must be >= 0 (got " + format_number(noise_sigma_per_m) + ")");
  return p.take();
}

RangerModel::RangerModel(const AcousticSimOptions& options, const Water& water, const std::vector<Ranger>& rangers)
    : options_(options), water_(water), rangers_(rangers), last_valid_m_(rangers.size(), std::nan("")) {
  // Piston: one-way intensity [2 J1(x) / x]^2 is -3 dB at x = 1.6163.
  piston_ka_ = 1.6163 / std::sin(0.5 * options_.beam_width_3db_deg * kDeg);
  // Normalization: the two-way pattern integrated over each cone, so that a perfect plane
  // reflector at 1 m filling the cone gives 0 dB.
  for (const Ranger& r : rangers_) {
    const double tmax = r.half_angle_deg * kDeg;
    const int n = 400;
    double s = 0;
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n * tmax;
      const double b = beam(t);
      s += b * b * std::sin(t) * (tmax / n);
    }
    beam_norms_.push_back(2.0 * M_PI * s);
  }
}

double RangerModel::beam(double theta) const {
  switch (options_.beam_pattern) {
    case BeamPattern::kUniform: return 1.0;
    case BeamPattern::kPiston: {
      const double x = piston_ka_ * std::sin(theta);
      if (std::abs(x) < 1e-6) return 1.0;
      const double j = 2.0 * std::cyl_bessel_j(1.0, x) / x;
      return j * j;
    }
    case BeamPattern::kGaussian: break;
  }
  const double h = 0.5 * options_.beam_width_3db_deg * kDeg;
  return std::exp(-kLn2 * (theta / h) * (theta / h));
}

double RangerModel::backscatter(Material m, double cos_psi) const {
  const auto& o = options_;
  cos_psi = std::clamp(cos_psi, 0.0, 1.0);
  const double psi = std::acos(cos_psi);
  const auto law = [&](double refl, double mu, double lobe_deg) {
    const double x = psi / (lobe_deg * kDeg);
    return refl * (mu * cos_psi * cos_psi + (1.0 - mu) * std::exp(-x * x));
  };
  switch (m) {
    case Material::kNone: return 0.0;
    case Material::kWall:
    case Material::kEndWall: return law(o.wall_reflectivity, o.pool_diffuse, o.pool_lobe_deg);
    case Material::kFloor: return law(o.floor_reflectivity, o.pool_diffuse, o.pool_lobe_deg);
    case Material::kSurface: return law(o.surface_reflectivity, o.surface_diffuse, o.surface_lobe_deg);
    default: return law(o.target_reflectivity, o.target_diffuse, o.target_lobe_deg);
  }
}

PingTruth RangerModel::echo(const Scene& scene, const Eigen::Isometry3d& T_world_head, int index) const {
  const Ranger& rg = rangers_.at(static_cast<std::size_t>(index));
  const auto& o = options_;
  const Eigen::Vector3d origin = T_world_head * rg.position_head_m;
  const Eigen::Vector3d axis = (T_world_head.linear() * rg.axis_head()).normalized();
  const double tmax = rg.half_angle_deg * kDeg;
  const double cos_tmax = std::cos(tmax);
  const double norm = beam_norms_[static_cast<std::size_t>(index)];
  const double alpha = o.absorption_db_per_m * std::log(10.0) / 10.0;  // intensity, per metre of path
  const double max_path = 2.0 * rg.max_range_m + 1.0;

  std::vector<Echo> echoes;
  echoes.reserve(static_cast<std::size_t>(o.rays_background + o.rays_frame + o.rays_target + 4 * o.rays_image));
  const auto add = [&](double range, double intensity, EchoSource s, Material m, int part) {
    if (intensity > 0 && range >= rg.min_range_m && range <= rg.max_range_m)
      echoes.push_back({range, intensity, s, m, part});
  };
  // Direction k of n on the cap of half-angle beta around unit c (golden-angle spiral).
  const auto cap_dir = [](const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double one_minus_cos,
                          int k, int n) {
    const double ct = 1.0 - (k + 0.5) / n * one_minus_cos;
    const double st = std::sqrt(std::max(0.0, 1.0 - ct * ct));
    const double ph = k * kGolden;
    return Eigen::Vector3d(ct * c + st * (std::cos(ph) * u + std::sin(ph) * v));
  };

  // Regions of directions, each sampled by its own deterministic ray set, each direction in
  // exactly one: the body cap (hull, thrusters, propellers: densely), the rest of the target's
  // bounding cap (frame), the rest of the cone (pool surfaces). A cap is the set of directions
  // within beta of c; a cap wider than the cone is sampled over the cone instead.
  struct Cap {
    Eigen::Vector3d c;
    double cos_beta;
    bool active;
  };
  const auto make_cap = [&](const Eigen::Vector3d& centre, double radius) {
    const Eigen::Vector3d to = centre - origin;
    const double d = to.norm();
    Cap cap;
    cap.c = to / d;
    const double beta = d > radius ? std::asin(radius / d) : 0.5 * M_PI;
    cap.cos_beta = std::cos(beta);
    cap.active = std::acos(std::clamp(cap.c.dot(axis), -1.0, 1.0)) - beta < tmax;
    return cap;
  };
  const auto inside = [](const Cap& cap, const Eigen::Vector3d& d) { return cap.active && d.dot(cap.c) > cap.cos_beta; };
  // Calls fn(direction, solid angle) for n rays over (cap or cone) ∩ cone, minus `exclude`.
  const auto sample = [&](const Cap* cap, int n, const Cap* exclude, auto&& fn) {
    const bool use_cap = cap && (1.0 - cap->cos_beta) < (1.0 - cos_tmax);
    const Eigen::Vector3d c = use_cap ? cap->c : axis;
    const double omc = use_cap ? 1.0 - cap->cos_beta : 1.0 - cos_tmax;
    const double w = 2.0 * M_PI * omc / n;
    Eigen::Vector3d u, v;
    basis(c, u, v);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d d = cap_dir(c, u, v, omc, k, n);
      const double ct = d.dot(axis);
      if (ct < cos_tmax) continue;
      if (cap && !use_cap && !inside(*cap, d)) continue;
      if (exclude && inside(*exclude, d)) continue;
      fn(d, std::min(1.0, ct), w);
    }
  };
  const auto direct = [&](const Eigen::Vector3d& d, double ct, double w, const Hit& h) {
    if (!h.hit()) return;
    const double b = beam(std::acos(ct));
    const double s = backscatter(h.material, -d.dot(h.normal));
    add(h.t, w * b * b * s * std::exp(-2.0 * alpha * h.t) / (norm * h.t * h.t), source_of(h.material), h.material, h.part);
  };

  // The body: a sphere around the hull and the thrusters (from the target's dimensions).
  const TargetGeometry& g = scene.target();
  const TargetPose& pose = scene.pose();
  const double body_len = g.hull_gap_m + g.hull_length_m;
  const Eigen::Vector3d body_centre = pose.origin() + pose.forward() * (0.5 * body_len - 0.0015);
  const double body_half_width = std::max(g.hull_radius_m, 0.5 * (g.thruster_spacing_m + g.propeller_diameter_m));
  const double body_radius = std::sqrt(std::pow(0.5 * body_len + 0.003, 2) + body_half_width * body_half_width +
                                       g.hull_radius_m * g.hull_radius_m) + 1e-3;
  const Cap body = make_cap(body_centre, body_radius);
  const Cap bound = make_cap(scene.bounding_center(), scene.bounding_radius());

  sample(nullptr, o.rays_background, &bound, [&](const Eigen::Vector3d& d, double ct, double w) {
    direct(d, ct, w, scene.intersect_pool({origin, d}));
  });
  if (bound.active)
    sample(&bound, o.rays_frame, &body, [&](const Eigen::Vector3d& d, double ct, double w) {
      direct(d, ct, w, scene.intersect({origin, d}, 1e-6, max_path));
    });
  if (body.active)
    sample(&body, o.rays_target, nullptr, [&](const Eigen::Vector3d& d, double ct, double w) {
      direct(d, ct, w, scene.intersect({origin, d}, 1e-6, max_path));
    });

  // Multipath: rays toward the body's mirror images in the surface and the floor, reflected
  // specularly, then to the target.
  if (o.multipath && o.rays_image > 0) {
    for (int plane = 0; plane < 2; ++plane) {
      const bool surface = plane == 0;
      const double zp = surface ? scene.pool().water_depth_m : 0.0;
      const Material pm = surface ? Material::kSurface : Material::kFloor;
      const double refl = surface ? o.surface_reflectivity : o.floor_reflectivity;
      Eigen::Vector3d img = body_centre;
      img.z() = 2.0 * zp - img.z();
      const Cap image = make_cap(img, body_radius);
      if (!image.active) continue;
      const EchoSource src = surface ? EchoSource::kSurfaceBounce : EchoSource::kFloorBounce;
      sample(&image, o.rays_image, nullptr, [&](const Eigen::Vector3d& d, double ct, double w) {
        const Hit h1 = scene.intersect({origin, d}, 1e-6, max_path);
        if (h1.material != pm) return;
        Eigen::Vector3d d2 = d;
        d2.z() = -d2.z();  // specular reflection off a horizontal plane
        const Hit h2 = scene.intersect({h1.point, d2}, 1e-6, max_path);
        if (!is_target(h2.material)) return;
        const double L = h1.t + h2.t;
        const double b_out = beam(std::acos(ct));
        const double s = backscatter(h2.material, -d2.dot(h2.normal));
        // Bounced both ways: range L.
        add(L, w * b_out * b_out * refl * refl * s * std::exp(-2.0 * alpha * L) / (norm * L * L), src, h2.material, h2.part);
        // Bounced one way, direct the other (both orders): range (L + R_direct) / 2.
        const Eigen::Vector3d back = h2.point - origin;
        const double rd = back.norm();
        const double cd = back.dot(axis) / rd;
        if (cd >= cos_tmax && !is_target(scene.intersect({origin, back / rd}, 1e-6, rd - 1e-3).material)) {
          const double b_back = beam(std::acos(std::min(1.0, cd)));
          add(0.5 * (L + rd), 2.0 * w * b_out * b_back * refl * s * std::exp(-alpha * (L + rd)) / (norm * L * rd), src,
              h2.material, h2.part);
        }
      });
    }
  }

  // Detection: echoes add in cells half a range resolution wide; the first pair of cells above
  // the threshold is the echo, its leading edge the range.
  PingTruth out;
  if (echoes.empty()) return out;
  const double cell = 0.5 * o.range_resolution_m;
  const int nb = static_cast<int>(std::ceil(rg.max_range_m / cell)) + 2;
  std::vector<double> sum(static_cast<std::size_t>(nb), 0.0), strongest(static_cast<std::size_t>(nb), 0.0);
  for (std::size_t i = 0; i < echoes.size(); ++i) {
    const auto k = static_cast<std::size_t>(echoes[i].range_m / cell);
    sum[k] += echoes[i].intensity;
    strongest[k] = std::max(strongest[k], echoes[i].intensity);
  }
  const double thr = std::pow(10.0, o.echo_threshold_db / 10.0);
  for (int k = 0; k + 1 < nb; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (sum[ku] <= 0) continue;
    const double level = sum[ku] + sum[ku + 1];
    if (level < thr) continue;
    // The echo is labelled and ranged by its leading edge: the earliest contributor in the
    // window that carries at least a tenth of the window's strongest contribution.
    const double strong = std::max(strongest[ku], strongest[ku + 1]);
    const double lo = k * cell, hi = (k + 2) * cell;
    const Echo* lead = nullptr;
    double body = 0.0;
    for (const Echo& e : echoes) {
      if (e.range_m < lo || e.range_m >= hi) continue;
      if (e.material == Material::kHull || e.material == Material::kThruster || e.material == Material::kPropeller)
        body += e.intensity;
      if (e.intensity >= 0.1 * strong && (!lead || e.range_m < lead->range_m)) lead = &e;
    }
    out.body_fraction = body / level;
    out.source = out.echo = lead->source;
    out.material = lead->material;
    out.part = lead->part;
    out.true_range_m = lead->range_m;
    out.echo_level_db = 10.0 * std::log10(level);
    return out;
  }
  return out;
}

double RangerModel::ping(const Scene& scene, const Eigen::Isometry3d& T_world_head, int index, double t_s, Rng& rng,
                         PingTruth* truth) {
  const Ranger& rg = rangers_.at(static_cast<std::size_t>(index));
  const auto& o = options_;
  PingTruth e = echo(scene, T_world_head, index);
  // Always the same draws, so the stream does not depend on what was heard.
  const double u_event = rng.uniform();
  const double z = rng.normal();
  const double u_outlier = rng.uniform();

  double reading = std::nan("");
  if (e.echo != EchoSource::kNone) {
    // Time of flight in the real water, converted with the device's assumed speed.
    const double r_dev = e.true_range_m * o.assumed_sound_speed_mps / water_.sound_speed_mps();
    reading = std::max(0.0, r_dev + z * (o.noise_sigma_m + o.noise_sigma_per_m * r_dev));
  }
  const double slot_s = 1.0 / rg.rate_hz;
  if (u_event < o.dropout_probability) {
    reading = std::nan("");
    e.source = EchoSource::kDropout;
  } else if (u_event < o.dropout_probability + o.outlier_probability) {
    reading = rg.min_range_m + u_outlier * (rg.max_range_m - rg.min_range_m);
    e.source = EchoSource::kOutlier;
  } else if (u_event < o.dropout_probability + o.outlier_probability + o.ghost_probability &&
             std::isfinite(last_ping_m_) && t_s - last_ping_t_s_ < slot_s) {
    reading = last_ping_m_;
    e.source = EchoSource::kGhost;
  }
  if (std::isfinite(reading)) {
    last_valid_m_[static_cast<std::size_t>(index)] = reading;
    last_ping_m_ = reading;
  } else {
    switch (o.dropout_reading) {
      case DropoutReading::kNan: break;
      case DropoutReading::kMaxRange: reading = rg.max_range_m; break;
      case DropoutReading::kHold: reading = last_valid_m_[static_cast<std::size_t>(index)]; break;
    }
    last_ping_m_ = std::nan("");
  }
  last_ping_t_s_ = t_s;
  if (truth) *truth = e;
  return reading;
}

}  // namespace trifuse::sim
