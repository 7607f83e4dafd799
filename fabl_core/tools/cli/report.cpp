#include "report.hpp"
#include "selection_text.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "fabl_core/errors.hpp"
#include "fabl_core/learning/fabl_solver.hpp"
#include "fabl_core/reports/report_svg.hpp"

namespace fabl_cli
{

namespace
{

void write_file(const std::filesystem::path & p, const std::string & text)
{
  std::ofstream out(p);
  out << text;
  if (!out) {throw fabl_core::FablError("cannot write " + p.string());}
}

}  // namespace

void prepare_report_folder(const std::string & dir)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {throw fabl_core::FablError("cannot create report folder " + dir + ": " + ec.message());}
  if (!fs::is_directory(dir, ec) || ::access(dir.c_str(), W_OK) != 0) {
    throw fabl_core::FablError("report folder " + dir + " is not a writable folder");
  }
}

void write_report(const std::string & dir, const std::string & heading, const std::vector<ReportRun> & runs)
{
  namespace fs = std::filesystem;
  prepare_report_folder(dir);
  std::string md = "# " + heading + "\n\n| run | mean class accuracy | overall accuracy | sequences |\n|---|---|---|---|\n";
  for (const auto & r : runs) {
    md += fmt::format("| {} | {:.2f} % | {:.2f} % | {} |\n", r.name, r.result.confusion.mean_class_accuracy(),
        r.result.confusion.overall_accuracy(), r.result.confusion.total());
  }
  for (const auto & r : runs) {
    md += "\n## " + r.name + "\n\n";
    for (std::size_t f = 0; f < r.result.folds.size(); ++f) {
      const auto & fold = r.result.folds[f];
      std::string subjects;
      for (int s : fold.test_subjects) {subjects += (subjects.empty() ? "" : ",") + std::to_string(s);}
      md += fmt::format("- fold {}: test subjects {}, {} training / {} test sequences, mean class {:.2f} %",
          f + 1, subjects, fold.training_samples, fold.test_samples, fold.confusion.mean_class_accuracy());
      if (fold.selection) {
        md += fmt::format("; selected {} (inner {:.2f} %)", selection_text(*fold.selection), fold.selection->inner_accuracy);
      }
      md += "\n";
    }
    const auto groups = r.model.feature_groups();
    // Per layout joint; the joints a body-part selection left out have no weights (zero importance).
    const Eigen::MatrixXd feature_jn = fabl_core::joint_norms(r.model.weights, groups);
    Eigen::MatrixXd jn = Eigen::MatrixXd::Zero(r.model.layout.size(), feature_jn.cols());
    for (int k = 0; k < r.model.feature_joint_count(); ++k) {jn.row(r.model.layout_joint(k)) = feature_jn.row(k);}
    const Eigen::MatrixXd mn = fabl_core::modality_norms(r.model.weights, groups);
    std::vector<std::string> modalities;
    for (int m = 0; m < groups.modality_count; ++m) {modalities.push_back(r.model.modality_name(m));}
    write_file(fs::path(dir) / ("confusion_" + r.name + ".svg"),
      fabl_core::confusion_matrix_svg(r.result.confusion, r.result.class_names, "Confusion matrix, " + r.name));
    write_file(fs::path(dir) / ("joints_" + r.name + ".svg"),
      fabl_core::joint_importance_svg(r.model.layout, fabl_core::drawing_pose(r.dataset), jn, r.model.class_names,
        "Learned importance of each joint (group norm), " + r.name));
    write_file(fs::path(dir) / ("modalities_" + r.name + ".svg"),
      fabl_core::modality_importance_svg(mn, modalities, r.model.class_names,
        "Learned importance of each feature modality (group norm), " + r.name));
    md += "\n![confusion matrix](confusion_" + r.name + ".svg)\n\n"
      "The importance pictures come from a model trained on all " + std::to_string(r.dataset.sequences.size()) +
      " sequences of the run with the settings of the first fold.\n\n![joints](joints_" + r.name +
      ".svg)\n\n![modalities](modalities_" + r.name + ".svg)\n";
  }
  write_file(fs::path(dir) / "summary.md", md);
}

}  // namespace fabl_cli
