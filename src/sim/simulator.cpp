#include "trifuse/sim/simulator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

#include <opencv2/core.hpp>

#include "trifuse/core/config.hpp"
#include "trifuse/core/error.hpp"
#include "trifuse/sim/camera_model.hpp"
#include "trifuse/sim/leader_motion.hpp"
#include "trifuse/sim/pressure_array_model.hpp"
#include "trifuse/sim/random.hpp"
#include "trifuse/sim/ranger_model.hpp"

namespace trifuse::sim {

namespace {

/// Full scale of the MS5837-02BA: 300 to 1200 mbar.
constexpr double kPressureFullScalePa = 120000.0;

Eigen::Vector4d grid_bounds(const CasePlanOptions& o) {
  const auto [xmin, xmax] = std::minmax_element(o.grid_x_m.begin(), o.grid_x_m.end());
  const auto [ymin, ymax] = std::minmax_element(o.grid_y_m.begin(), o.grid_y_m.end());
  return Eigen::Vector4d(*xmin, *xmax, *ymin, *ymax);
}

}  // namespace

Simulator::Simulator(SimConfig config) : config_(std::move(config)) {
  const auto problems = config_.validate();
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back(p.to_string());
    throw ConfigError(lines);
  }
  cases_ = plan_cases(config_.variant, config_.cases, config_.seed);
  if (cases_.empty()) throw ConfigError({"cases: the plan selects no case"});
}

double Simulator::end_s() const {
  return camera_start_s() + config_.timeline.frames_per_case / config_.rig.camera.frame_rate_hz + config_.timeline.tail_s;
}

CaseHeader Simulator::header(const CaseSpec& spec) const {
  CaseHeader h;
  h.id = spec.id;
  h.truth = spec.truth;
  YAML::Node env(YAML::NodeType::Map);
  env["variant"] = config::Writer::encode(config_.variant);
  env["water"] = config_.water.name;
  env["temperature_c"] = config::Writer::encode(config_.water.temperature_c);
  env["sound_speed_mps"] = config::Writer::encode(config_.water.sound_speed_mps());
  env["current_mps"] = config::Writer::encode(config_.water.current_mps);
  env["head_heave_amplitude_m"] = config::Writer::encode(config_.water.head_heave_amplitude_m);
  env["still_water_s"] = config::Writer::encode(config_.timeline.still_water_s);
  env["propellers_start_s"] = config::Writer::encode(run_start_s());
  env["moving_leader"] = config::Writer::encode(config_.variant == Variant::kTrajectory);
  const auto thrusters = config_.propulsion.thrusters(spec.truth.direction);
  YAML::Node thrust(YAML::NodeType::Sequence);
  for (const auto& t : thrusters) thrust.push_back(config::Writer::encode(t.thrust_n));
  thrust.SetStyle(YAML::EmitterStyle::Flow);
  env["thrust_n"] = thrust;
  YAML::Node faults(YAML::NodeType::Sequence);
  if (config_.variant == Variant::kFaults)
    for (const auto& f : config_.faults)
      if (f.applies_to(spec.id)) faults.push_back(config::to_yaml(f));
  env["faults"] = faults;
  h.environment = env;
  return h;
}

HeadMotion Simulator::head_motion(const CaseSpec& spec) const {
  Rng env_rng = Rng::stream(config_.seed, spec.index, Stream::kEnvironment);
  return HeadMotion(config_.rig.T_world_head_iso(), config_.water, env_rng);
}

void Simulator::run_case(const CaseSpec& spec, CaseSink& sink) const {
  const SimConfig& c = config_;
  const std::uint64_t seed = c.seed;
  Rng scene_rng = Rng::stream(seed, spec.index, Stream::kScene);
  Rng cam_rng = Rng::stream(seed, spec.index, Stream::kCamera);
  Rng ac_rng = Rng::stream(seed, spec.index, Stream::kAcoustic);
  Rng pr_rng = Rng::stream(seed, spec.index, Stream::kPressure);

  const double t_run = run_start_s();
  const double t_cam = camera_start_s();
  const double t_end = end_s();
  const bool moving = c.variant == Variant::kTrajectory;
  const double target_z = c.rig.T_world_head.translation_m.z();  // same depth as the head (paper)
  const LeaderMotion motion(spec, target_z, moving, c.trajectory, c.vibration, grid_bounds(c.cases), t_run, t_end,
                            scene_rng);

  // The head's pose over time (fixed in the pool, heaving in the river): one model for every sensor.
  const HeadMotion head = head_motion(spec);
  auto head_at = [&](double t) { return head.T_world_head_at(t); };
  const auto running = c.propulsion.thrusters(spec.truth.direction);
  const std::array<ThrusterState, 2> off{};
  auto thrusters_at = [&](double t) { return t >= t_run ? running : off; };
  auto scene_at = [&](double t) { return Scene(c.pool, c.target, motion.pose_at(t)); };

  std::vector<const Fault*> faults;
  if (c.variant == Variant::kFaults)
    for (const auto& f : c.faults)
      if (f.applies_to(spec.id)) faults.push_back(&f);
  auto fault_active = [&](FaultKind kind, int sensor, double t) {
    for (const Fault* f : faults)
      if (f->kind == kind && (f->sensor == sensor || kind == FaultKind::kCameraBlack || kind == FaultKind::kCameraFrozen) &&
          f->active(t))
        return true;
    return false;
  };

  // Pressure: from t = 0 (still water) to the end, every 1 / pressure_rate_hz.
  {
    PressureArrayModel model(c.pressure, c.wake, c.water, c.rig, pr_rng);
    const double dt = 1.0 / c.rig.pressure_rate_hz;
    const int n = static_cast<int>(std::floor(t_end / dt)) + 1;
    const int ports = static_cast<int>(c.rig.pressure_ports.size());
    Eigen::VectorXd held = Eigen::VectorXd::Constant(ports, std::numeric_limits<double>::quiet_NaN());
    Eigen::VectorXd last;
    for (int k = 0; k < n; ++k) {
      const double t = k * dt;
      Eigen::VectorXd p = model.sample(scene_at(t), head_at(t), thrusters_at(t), t, pr_rng);
      for (int i = 0; i < ports; ++i) {
        if (fault_active(FaultKind::kPressureSaturated, i, t)) p[i] = kPressureFullScalePa;
        if (fault_active(FaultKind::kPressureStuck, i, t)) {
          if (std::isnan(held[i])) held[i] = last.size() ? last[i] : p[i];
          p[i] = held[i];
        } else {
          held[i] = std::numeric_limits<double>::quiet_NaN();
        }
      }
      sink.add_pressure(t, p, t < c.timeline.still_water_s);
      last = p;
    }
  }

  // Rangers: from the propeller start, one after another in their slots.
  {
    RangerModel model(c.acoustic, c.water, c.rig.rangers);
    std::vector<int> order(c.rig.rangers.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return c.rig.rangers[static_cast<std::size_t>(a)].slot_offset_s < c.rig.rangers[static_cast<std::size_t>(b)].slot_offset_s;
    });
    // All rangers share one ping cycle (SimConfig::validate requires one rate_hz for all).
    double period = 0;
    for (const auto& r : c.rig.rangers) period = std::max(period, 1.0 / r.rate_hz);
    for (int cycle = 0; period > 0; ++cycle) {
      const double t0 = t_run + cycle * period;
      if (t0 > t_end) break;
      for (int i : order) {
        const double t = t0 + c.rig.rangers[static_cast<std::size_t>(i)].slot_offset_s;
        double r = model.ping(scene_at(t), head_at(t), i, t, ac_rng);
        if (fault_active(FaultKind::kDeadRanger, i, t)) r = std::numeric_limits<double>::quiet_NaN();
        sink.add_range(t, i, r);
      }
    }
  }

  // Camera: frames from t_cam at the rig's frame rate.
  {
    const std::uint64_t camera_seed = cam_rng.next_u64();
    StereoCameraModel model(c.camera, c.water, c.rig.camera, camera_seed);
    StereoImages last_good;
    for (int f = 0; f < c.timeline.frames_per_case; ++f) {
      const double t = t_cam + f / c.rig.camera.frame_rate_hz;
      StereoImages img = model.render(scene_at(t), head_at(t), t, thrusters_at(t), cam_rng);
      if (fault_active(FaultKind::kCameraFrozen, 0, t) && !last_good.left.empty()) {
        img = last_good;
      } else if (fault_active(FaultKind::kCameraBlack, 0, t)) {
        for (cv::Mat* m : {&img.left, &img.right}) {
          cv::Mat noise(m->size(), CV_8UC3);
          cv::RNG cvrng(cam_rng.next_u64());
          cvrng.fill(noise, cv::RNG::UNIFORM, 0, 4);  // read noise of a covered lens
          *m = noise;
        }
      } else {
        last_good = img;
      }
      sink.add_frame(t, img.left, img.right);
      if (moving) sink.add_truth(t, motion.truth_at(t));
    }
  }
  sink.commit();
}

void Simulator::run(const SinkFactory& make_sink, const Progress& progress, int threads) const {
  if (threads <= 0) threads = config_.threads;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(cases_.size()));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&]() {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (error) return;
      }
      const std::size_t i = next++;
      if (i >= cases_.size()) return;
      try {
        auto sink = make_sink(header(cases_[i]));
        run_case(cases_[i], *sink);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(mutex);
        progress(d, cases_.size());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace trifuse::sim
