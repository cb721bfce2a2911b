#include "trifuse/sim/case_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "trifuse/sim/random.hpp"

namespace trifuse::sim {

namespace {
constexpr double kDeg = M_PI / 180.0;

std::string case_id(const char* prefix, double x_m, double y_m, Direction d) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%sx%03d_y%03d_%s", prefix, static_cast<int>(std::lround(x_m * 100)),
                static_cast<int>(std::lround(y_m * 100)), to_code(d));
  return buf;
}
}  // namespace

std::vector<Problem> CasePlanOptions::validate() const {
  Problems p;
  p.require(!grid_x_m.empty(), "grid_x_m", "must not be empty");
  p.require(!grid_y_m.empty(), "grid_y_m", "must not be empty");
  p.require(!directions.empty(), "directions", "must not be empty");
  p.require(turn_heading_deg > 0 && turn_heading_deg < 90, "turn_heading_deg", "must be in (0, 90)");
  p.require(offgrid_count > 0, "offgrid_count", "must be > 0");
  p.require(offgrid_heading_jitter_deg >= 0, "offgrid_heading_jitter_deg", "must be >= 0");
  p.require(limit >= 0, "limit", "must be >= 0");
  for (std::size_t i = 0; i < grid_y_m.size(); ++i)
    p.require(grid_y_m[i] > 0.55, "grid_y_m[" + std::to_string(i) + "]", "must be ahead of the head (> 0.55 m)");
  return p.take();
}

double heading_for(Direction d, double turn_heading_deg) {
  switch (d) {
    case Direction::kLeft: return turn_heading_deg * kDeg;
    case Direction::kRight: return -turn_heading_deg * kDeg;
    case Direction::kStraight: break;
  }
  return 0.0;
}

std::vector<CaseSpec> plan_cases(Variant variant, const CasePlanOptions& o, std::uint64_t seed) {
  std::vector<CaseSpec> cases;
  auto add = [&](std::string id, double x, double y, Direction d, double heading) {
    CaseSpec c;
    c.id = std::move(id);
    c.index = cases.size();
    c.truth.x_m = x;
    c.truth.y_m = y;
    c.truth.direction = d;
    c.truth.heading_rad = heading;
    cases.push_back(std::move(c));
  };
  switch (variant) {
    case Variant::kPaper:
    case Variant::kFaults:
    case Variant::kTrajectory: {
      const char* prefix = variant == Variant::kTrajectory ? "traj_" : "";
      for (double x : o.grid_x_m)
        for (double y : o.grid_y_m)
          for (Direction d : o.directions) add(case_id(prefix, x, y, d), x, y, d, heading_for(d, o.turn_heading_deg));
      break;
    }
    case Variant::kField:
      for (const auto& loc : o.field_locations_m)
        for (Direction d : o.directions)
          add(case_id("river_", loc.x(), loc.y(), d), loc.x(), loc.y(), d, heading_for(d, o.turn_heading_deg));
      break;
    case Variant::kOffgrid: {
      const auto [xmin, xmax] = std::minmax_element(o.grid_x_m.begin(), o.grid_x_m.end());
      const auto [ymin, ymax] = std::minmax_element(o.grid_y_m.begin(), o.grid_y_m.end());
      Rng rng = Rng::stream(seed, 0, Stream::kCase);
      for (int i = 0; i < o.offgrid_count; ++i) {
        const double x = rng.uniform(*xmin, *xmax);
        const double y = rng.uniform(*ymin, *ymax);
        const Direction d = o.directions[static_cast<std::size_t>(i) % o.directions.size()];
        const double h = heading_for(d, o.turn_heading_deg) +
                         rng.uniform(-o.offgrid_heading_jitter_deg, o.offgrid_heading_jitter_deg) * kDeg;
        char prefix[16];
        std::snprintf(prefix, sizeof(prefix), "og%03d_", i);
        add(case_id(prefix, x, y, d), x, y, d, h);
      }
      break;
    }
  }
  if (!o.only.empty()) {
    std::vector<CaseSpec> kept;
    for (auto& c : cases)
      if (std::find(o.only.begin(), o.only.end(), c.id) != o.only.end()) kept.push_back(std::move(c));
    cases = std::move(kept);
  }
  if (o.limit > 0 && cases.size() > static_cast<std::size_t>(o.limit)) cases.resize(static_cast<std::size_t>(o.limit));
  return cases;
}

}  // namespace trifuse::sim
