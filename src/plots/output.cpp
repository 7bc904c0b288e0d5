// Writing a run's plots and history into an output directory.
#include "reorient/plots/output.hpp"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "reorient/error.hpp"
#include "reorient/plots/plots.hpp"

namespace reorient::plots {

void write_png(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw InputError("cannot write PNG '" + path + "'");
}

void prepare_output_dir(const std::string& dir, const std::string& context) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw InputError(context + ": cannot create output directory '" + dir + "'" + (ec ? ": " + ec.message() : ""));
  const fs::path probe = fs::path(dir) / ".reorient_write_test";
  {
    std::ofstream f(probe);
    if (!f) throw InputError(context + ": output directory '" + dir + "' is not writable");
  }
  fs::remove(probe, ec);
}

std::vector<std::string> write_frame_plots(const std::filesystem::path& dir, const std::string& tag,
                                           const cv::Mat& field, const Cylinder<double>& cylinder,
                                           const Frame& frame) {
  std::vector<std::string> written;
  const auto png = [&](const std::string& name, const cv::Mat& img) {
    const std::string path = (dir / name).string();
    write_png(path, img);
    written.push_back(path);
  };
  png("field_" + tag + ".png", field);
  png("cylinder_" + tag + ".png", plot_cylinder(cylinder, frame));
  png("camera_" + tag + ".png", plot_camera(frame));
  return written;
}

void write_history_csv(const std::vector<Frame>& records, std::ostream& out) {
  std::size_t n = 0;
  for (const auto& r : records) n = std::max(n, r.confidence.size());
  out << "frame,time_s,phase,true_x,true_y,true_theta,est_x,est_y,est_theta";
  for (std::size_t m = 0; m < n; ++m) out << ",c_" << m;
  out << ",evidence_available,command,m,train_background\n";
  out << std::setprecision(9);
  for (const auto& r : records) {
    out << r.frame << ',' << r.time << ',' << to_string(r.phase) << ',' << r.truth.x() << ',' << r.truth.y() << ','
        << r.truth.heading() << ',' << r.estimate.x() << ',' << r.estimate.y() << ',' << r.estimate.heading();
    for (std::size_t m = 0; m < n; ++m) {
      out << ',';
      if (m < r.confidence.size()) out << r.confidence[m];
    }
    out << ',' << (r.evidence_available ? 1 : 0) << ',' << to_string(r.decision.command) << ',' << r.decision.m
        << ',' << (r.decision.train_background ? 1 : 0) << '\n';
  }
}

}  // namespace reorient::plots
