#include "trifuse/data/dataset_writer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "case_yaml.hpp"
#include "layout.hpp"
#include "trifuse/core/atomic_file.hpp"
#include "trifuse/core/config.hpp"
#include "trifuse/core/direction.hpp"
#include "trifuse/core/error.hpp"

namespace trifuse::data {

namespace fs = std::filesystem;

/// The CaseSink of one case being written into cases/<id>.partial/.
class CaseWriter : public CaseSink {
 public:
  CaseWriter(DatasetWriter& owner, const CaseHeader& header)
      : owner_(owner),
        header_{header.id, header.truth,
                header.environment.IsDefined() ? YAML::Clone(header.environment) : YAML::Node(YAML::NodeType::Null)},
        partial_(layout::partial_case_dir(owner.dir_, header.id)),
        final_(layout::case_dir(owner.dir_, header.id)),
        format_(owner.header_.image_format),
        quality_(owner.header_.jpeg_quality),
        ports_(owner.header_.rig.pressure_ports.size()),
        rangers_(owner.header_.rig.rangers.size()) {
    std::error_code ec;
    fs::remove_all(partial_, ec);  // a stale partial case from an interrupted run
    fs::create_directories(layout::join(partial_, layout::kCameraDir), ec);
    if (ec) throw DataError(partial_ + ": cannot create (" + ec.message() + ")");
    open(frames_, layout::kFramesCsv, layout::frames_columns());
    open(acoustic_, layout::kAcousticCsv, layout::acoustic_columns());
    std::vector<std::string> names;
    for (const auto& p : owner.header_.rig.pressure_ports) names.push_back(p.name);
    open(pressure_, layout::kPressureCsv, layout::pressure_columns(names));
  }

  ~CaseWriter() override {
    if (committed_) return;
    frames_.close();
    acoustic_.close();
    pressure_.close();
    truth_.close();
    std::error_code ec;
    fs::remove_all(partial_, ec);
    owner_.on_dropped(header_.id);
  }

  void add_frame(double t_s, const cv::Mat& left, const cv::Mat& right) override {
    check_open();
    check_time(t_s, last_frame_t_, frame_count_ > 0, "frame");
    const std::string left_name = layout::image_name(frame_count_, true, format_);
    const std::string right_name = layout::image_name(frame_count_, false, format_);
    write_image(left_name, left);
    write_image(right_name, right);
    frames_ << frame_count_ << ',' << layout::format_number(t_s) << ',' << left_name << ',' << right_name << '\n';
    last_frame_t_ = t_s;
    ++frame_count_;
    check_stream(frames_, layout::kFramesCsv);
  }

  void add_range(double t_s, int sensor, double range_m) override {
    check_open();
    check_time(t_s, last_range_t_, range_count_ > 0, "range");
    if (sensor < 0 || static_cast<std::size_t>(sensor) >= rangers_)
      throw DataError(where() + ": ranger index " + std::to_string(sensor) + " out of range (the rig has " +
                      std::to_string(rangers_) + " rangers)");
    if (!std::isnan(range_m) && !(range_m >= 0 && std::isfinite(range_m)))
      throw DataError(where() + ": range " + layout::format_number(range_m) + " m is neither >= 0 nor NaN");
    acoustic_ << layout::format_number(t_s) << ',' << sensor << ',' << layout::format_number(range_m) << '\n';
    last_range_t_ = t_s;
    ++range_count_;
    check_stream(acoustic_, layout::kAcousticCsv);
  }

  void add_pressure(double t_s, const Eigen::VectorXd& p_abs_pa, bool still_water) override {
    check_open();
    check_time(t_s, last_pressure_t_, pressure_count_ > 0, "pressure");
    if (static_cast<std::size_t>(p_abs_pa.size()) != ports_)
      throw DataError(where() + ": pressure sample has " + std::to_string(p_abs_pa.size()) +
                      " values, the rig has " + std::to_string(ports_) + " ports");
    if (!p_abs_pa.allFinite()) throw DataError(where() + ": pressure sample at t=" + layout::format_number(t_s) + " is not finite");
    pressure_ << layout::format_number(t_s) << ',' << (still_water ? '1' : '0');
    for (Eigen::Index i = 0; i < p_abs_pa.size(); ++i) pressure_ << ',' << layout::format_number(p_abs_pa[i]);
    pressure_ << '\n';
    last_pressure_t_ = t_s;
    ++pressure_count_;
    if (still_water) ++still_count_;
    check_stream(pressure_, layout::kPressureCsv);
  }

  void add_truth(double t_s, const GroundTruth& truth) override {
    check_open();
    check_time(t_s, last_truth_t_, truth_count_ > 0, "truth");
    if (!std::isfinite(truth.x_m) || !std::isfinite(truth.y_m) || !std::isfinite(truth.heading_rad))
      throw DataError(where() + ": truth at t=" + layout::format_number(t_s) + " is not finite");
    if (truth_count_ == 0) open(truth_, layout::kTruthCsv, layout::truth_columns());
    truth_ << layout::format_number(t_s) << ',' << layout::format_number(truth.x_m) << ','
           << layout::format_number(truth.y_m) << ',' << layout::format_number(truth.heading_rad) << ','
           << to_code(truth.direction) << '\n';
    last_truth_t_ = t_s;
    ++truth_count_;
    check_stream(truth_, layout::kTruthCsv);
  }

  void commit() override {
    check_open();
    for (auto* s : {&frames_, &acoustic_, &pressure_, &truth_}) {
      if (s->is_open()) {
        s->flush();
        if (!*s) throw DataError(where() + ": write failed");
        s->close();
      }
    }
    std::ofstream yaml(layout::join(partial_, layout::kCaseYaml), std::ios::binary | std::ios::trunc);
    yaml << "# trifuse dataset case (docs/dataset-format.md)\n" << config::dump(case_yaml()) << "\n";
    yaml.close();
    if (!yaml) throw DataError(layout::join(partial_, layout::kCaseYaml) + ": write failed");
    std::error_code ec;
    fs::remove_all(final_, ec);  // a case of the same id from an earlier run is replaced
    fs::rename(partial_, final_, ec);
    if (ec) throw DataError(final_ + ": cannot publish the case (" + ec.message() + ")");
    committed_ = true;
    owner_.on_committed(header_.id);
  }

 private:
  YAML::Node case_yaml() const {
    detail::CaseYaml c;
    c.id = header_.id;
    c.truth = header_.truth;
    c.environment = header_.environment;
    c.camera = {std::string(layout::kFramesCsv), static_cast<std::uint64_t>(frame_count_)};
    c.acoustic = {std::string(layout::kAcousticCsv), static_cast<std::uint64_t>(range_count_)};
    c.pressure = {std::string(layout::kPressureCsv), static_cast<std::uint64_t>(pressure_count_)};
    c.still_rows = static_cast<std::uint64_t>(still_count_);
    if (truth_count_ > 0) c.truth_series = detail::CaseStream{std::string(layout::kTruthCsv), static_cast<std::uint64_t>(truth_count_)};
    return detail::case_yaml_node(c);
  }

  std::string where() const { return "case " + header_.id; }
  void check_open() const {
    if (committed_) throw DataError(where() + ": already committed");
  }
  void check_time(double t_s, double last, bool have_last, const char* stream) const {
    if (!std::isfinite(t_s)) throw DataError(where() + ": " + stream + " time is not finite");
    if (have_last && t_s < last)
      throw DataError(where() + ": " + stream + " time " + layout::format_number(t_s) + " s is before the previous " +
                      layout::format_number(last) + " s");
  }
  void check_stream(const std::ofstream& s, const char* name) const {
    if (!s) throw DataError(layout::join(partial_, name) + ": write failed");
  }
  void open(std::ofstream& s, const char* name, const std::vector<std::string>& columns) {
    const std::string path = layout::join(partial_, name);
    s.open(path, std::ios::binary | std::ios::trunc);
    if (!s) throw DataError(path + ": cannot create");
    s << layout::header_line(columns) << '\n';
  }
  void write_image(const std::string& name, const cv::Mat& image) const {
    const std::string path = layout::join(partial_, name);
    if (image.empty() || image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1))
      throw DataError(path + ": expected a non-empty 8-bit BGR image");
    std::vector<int> params;
    if (format_ == ImageFormat::kJpeg) params = {cv::IMWRITE_JPEG_QUALITY, quality_};
    std::vector<uchar> bytes;
    if (!cv::imencode(image_extension(format_), image, bytes, params)) throw DataError(path + ": cannot encode");
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw DataError(path + ": write failed");
  }

  DatasetWriter& owner_;
  CaseHeader header_;
  std::string partial_;
  std::string final_;
  ImageFormat format_;
  int quality_;
  std::size_t ports_;
  std::size_t rangers_;
  std::ofstream frames_, acoustic_, pressure_, truth_;
  std::size_t frame_count_ = 0, range_count_ = 0, pressure_count_ = 0, still_count_ = 0, truth_count_ = 0;
  double last_frame_t_ = 0, last_range_t_ = 0, last_pressure_t_ = 0, last_truth_t_ = 0;
  bool committed_ = false;
};

DatasetWriter::DatasetWriter(std::string dir, DatasetHeader header) : dir_(std::move(dir)), header_(std::move(header)) {
  if (!header_.generator.IsDefined()) header_.generator = YAML::Node(YAML::NodeType::Null);
  const auto problems = header_.validate();
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& p : problems) lines.push_back("dataset header for " + dir_ + ": " + p.to_string());
    throw ConfigError(lines);
  }
  std::error_code ec;
  fs::create_directories(layout::cases_dir(dir_), ec);
  if (ec) throw DataError(layout::cases_dir(dir_) + ": cannot create (" + ec.message() + ")");
}

std::unique_ptr<CaseSink> DatasetWriter::begin_case(const CaseHeader& header) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::find(header_.cases.begin(), header_.cases.end(), header.id) == header_.cases.end())
      throw DataError(dir_ + ": case '" + header.id + "' is not in the dataset header's cases");
    if (!begun_.insert(header.id).second)
      throw DataError(dir_ + ": case '" + header.id + "' was already begun");
  }
  try {
    return std::make_unique<CaseWriter>(*this, header);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    begun_.erase(header.id);
    throw;
  }
}

void DatasetWriter::on_committed(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  committed_.insert(id);
}

void DatasetWriter::on_dropped(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  begun_.erase(id);  // the case may be begun again
}

void DatasetWriter::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string missing;
  std::size_t n_missing = 0;
  for (const auto& id : header_.cases)
    if (committed_.count(id) == 0) {
      if (n_missing < 20) missing += (missing.empty() ? "" : ", ") + id;
      ++n_missing;
    }
  if (n_missing > 0)
    throw DataError(layout::dataset_yaml(dir_) + ": not written: " + std::to_string(n_missing) +
                    " case(s) not committed: " + missing + (n_missing > 20 ? ", ..." : ""));
  write_file_atomically(layout::dataset_yaml(dir_),
                        "# trifuse dataset (docs/dataset-format.md)\n" + config::dump(header_.to_yaml()) + "\n");
}

}  // namespace trifuse::data
