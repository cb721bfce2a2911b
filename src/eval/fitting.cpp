#include "eval/fitting.hpp"

#include "trifuse/data/dataset_source.hpp"
#include "trifuse/eval/dataset_cache.hpp"

namespace trifuse::eval {

namespace {

// A LabelledSource that reports the observations of the first pass over it to the progress
// callback (an estimator may pass over its training data more than once).
class ProgressSource : public LabelledSource {
 public:
  ProgressSource(const LabelledSource& inner, const BenchProgress& p) : inner_(inner), p_(p) {}
  std::size_t size() const override { return inner_.size(); }
  std::string content_key() const override { return inner_.content_key(); }
  void for_each(const Visitor& visit) const override {
    inner_.for_each([&](const Observation& o, const GroundTruth& t) {
      visit(o, t);
      if (p_.tick && visited_ < inner_.size()) p_.tick(1);
      ++visited_;
    });
  }

 private:
  const LabelledSource& inner_;
  const BenchProgress& p_;
  mutable std::size_t visited_ = 0;
};

}  // namespace

OpenDataset open_dataset(const std::string& dir, const EvalOptions& eval) {
  OpenDataset d;
  d.reader = std::make_unique<data::DatasetReader>(dir);
  const SensorRig& rig = d.reader->header().rig;
  for (const auto& id : d.reader->case_ids()) {
    d.cases.push_back(d.reader->open_case(id));
    d.noise.push_back(measure_case_noise(d.cases.back(), rig.rangers.size(), rig.pressure_ports.size(),
                                         eval.range_noise_window_m));
  }
  return d;
}

ProtocolData open_protocol(const ExperimentConfig& cfg, const ProtocolSpec& spec, int threads) {
  const DatasetCacheOptions cache{cfg.cache_dir, false, threads};
  ProtocolData p;
  p.dataset = cfg.fitted_dataset(spec);
  p.fitted = open_dataset(resolve_dataset(cfg, p.dataset, cfg.datasets.at(p.dataset), cache), cfg.eval);
  if (spec.cross_dataset()) {
    const std::string ts = spec.test_dataset.empty() ? p.dataset : spec.test_dataset;
    p.crossed = open_dataset(resolve_dataset(cfg, ts, cfg.datasets.at(ts), cache), cfg.eval);
    p.split = make_cross_split(spec, p.fitted.cases, p.crossed.cases, cfg.seed, cfg.fits_on_its_test_dataset(spec));
  } else {
    const data::ObservationOptions o;
    p.split = make_split(spec, p.fitted.cases, cfg.seed, o.pressure_window_samples * o.pressure_period_s);
  }
  return p;
}

data::ObservationOptions observation_options(const Estimator& e, Modalities m) {
  data::ObservationOptions o;
  o.pressure_window_samples = e.pressure_window().samples;
  o.pressure_period_s = e.pressure_window().period_s;
  o.camera = m.contains(Modality::kCamera);
  o.load_images = o.camera;
  o.acoustic = m.contains(Modality::kAcoustic);
  o.pressure = m.contains(Modality::kPressure);
  return o;
}

namespace {

data::DatasetSource training_source(const Estimator& e, const OpenDataset& d, const Split& split) {
  std::vector<std::string> ids;
  std::vector<std::vector<std::size_t>> frames;
  for (const auto& c : split.train) {
    ids.push_back(d.cases[c.case_index].id());
    frames.push_back(c.frames);
  }
  return data::DatasetSource(*d.reader, ids, frames, observation_options(e, e.fit_modalities()));
}

}  // namespace

void fit_one(Estimator& e, const OpenDataset& d, const Split& split, const BenchProgress& progress) {
  const data::DatasetSource source = training_source(e, d, split);
  const ProgressSource counted(source, progress);
  e.fit(counted);
}

std::string fit_one(std::unique_ptr<Estimator>& e, const YAML::Node& node, FitMemo& memo, const OpenDataset& d,
             const Split& split, const BenchProgress& progress) {
  const data::DatasetSource source = training_source(*e, d, split);
  const ProgressSource counted(source, progress);
  return memo.fit(e, node, counted);
}

}  // namespace trifuse::eval
