#include "json_report.hpp"
#include "selection_text.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace fabl_cli
{

nlohmann::json confusion_to_json(const fabl_core::ConfusionMatrix & c)
{
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < c.counts.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < c.counts.cols(); ++j) {row.push_back(c.counts(i, j));}
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json evaluation_to_json(const fabl_core::EvaluationResult & r, const fabl_core::TrainingOptions & o)
{
  nlohmann::json j;
  j["classes"] = r.class_names;
  j["confusion"] = confusion_to_json(r.confusion);
  j["mean_class_accuracy"] = r.confusion.mean_class_accuracy();
  j["overall_accuracy"] = r.confusion.overall_accuracy();
  j["settings"] = {
    {"recipe", o.recipe.name},
    {"ranges", o.fixed_ranges ? "file" : "fitted on training subjects"},
    {"gamma_modality", o.solver.gamma_modality},
    {"gamma_joint", o.solver.gamma_joint},
    {"intercept", fabl_core::to_string(o.solver.intercept)},
    {"max_iterations", o.solver.max_iterations},
    {"tolerance", o.solver.tolerance},
    {"temporal_crop", o.temporal_crop},
    {"mirror", o.mirror},
  };
  if (o.kind == fabl_core::FeatureKind::pyramid) {
    j["settings"]["levels"] = o.pyramid.levels;
    j["settings"]["second_moments"] = o.pyramid.second_moments;
    j["settings"]["extremes"] = o.pyramid.extremes;
    j["settings"]["angular_momentum"] = o.pyramid.angular_momentum;
    j["settings"]["direction_histograms"] = o.pyramid.direction_histograms;
    j["settings"]["couplings"] = o.couplings;
    j["settings"]["speed_exponent"] = o.pyramid.speed_exponent;
    j["settings"]["feature_clip"] = o.feature_clip;
    j["settings"]["keep_joints"] = o.keep_joints;
  }
  nlohmann::json folds = nlohmann::json::array();
  for (const auto & f : r.folds) {
    nlohmann::json sel = nullptr;
    if (f.selection) {
      const auto chosen = f.selection->applied_to(o);
      sel = {{"recipe", chosen.recipe.name},
        {"gamma_modality", chosen.solver.gamma_modality}, {"gamma_joint", chosen.solver.gamma_joint},
        {"mirror", chosen.mirror},
        {"inner_mean_class_accuracy", f.selection->inner_accuracy},
        {"candidates", f.selection->candidates}};
      if (chosen.kind == fabl_core::FeatureKind::pyramid) {
        sel["levels"] = chosen.pyramid.levels;
        sel["second_moments"] = chosen.pyramid.second_moments;
        sel["keep_joints"] = chosen.keep_joints;
      }
    }
    folds.push_back({
        {"selected", sel},
        {"test_subjects", f.test_subjects},
        {"training_samples", f.training_samples},
        {"test_samples", f.test_samples},
        {"iterations", f.iterations},
        {"converged", f.converged},
        {"mean_class_accuracy", f.confusion.mean_class_accuracy()},
        {"overall_accuracy", f.confusion.overall_accuracy()},
        {"confusion", confusion_to_json(f.confusion)},
      });
  }
  j["folds"] = folds;
  return j;
}

std::string evaluation_to_text(const fabl_core::EvaluationResult & r)
{
  std::string out;
  for (std::size_t f = 0; f < r.folds.size(); ++f) {
    const auto & fold = r.folds[f];
    std::string subjects;
    for (int s : fold.test_subjects) {subjects += (subjects.empty() ? "" : ",") + std::to_string(s);}
    out += fmt::format("fold {}: test subjects {:<6} train {:4}  test {:4}  iterations {:2}{}  mean class {:6.2f} %  overall {:6.2f} %\n",
        f + 1, subjects, fold.training_samples, fold.test_samples, fold.iterations, fold.converged ? "" : " (limit)",
        fold.confusion.mean_class_accuracy(), fold.confusion.overall_accuracy());
    if (fold.selection) {
      out += fmt::format("        selected by inner cross-validation ({} candidates): {} (inner mean class accuracy {:.2f} %)\n",
          fold.selection->candidates, selection_text(*fold.selection), fold.selection->inner_accuracy);
    }
  }
  out += fmt::format("pooled: mean class accuracy {:.2f} %, overall accuracy {:.2f} %\n",
      r.confusion.mean_class_accuracy(), r.confusion.overall_accuracy());
  std::size_t width = 5;
  for (const auto & n : r.class_names) {width = std::max(width, n.size());}
  out += "confusion (rows: true class, columns: predicted, row-normalised %):\n";
  out += fmt::format("{:>{}}", "", width + 3);
  for (std::size_t c = 0; c < r.class_names.size(); ++c) {out += fmt::format(" {:>5}", c + 1);}
  out += "\n";
  const Eigen::MatrixXd n = r.confusion.row_normalized();
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    out += fmt::format("{:<{}}", fmt::format("{:>2} {}", i + 1, r.class_names[static_cast<std::size_t>(i)]), width + 3);
    for (Eigen::Index j = 0; j < n.cols(); ++j) {out += fmt::format(" {:5.1f}", 100.0 * n(i, j));}
    out += "\n";
  }
  return out;
}

}  // namespace fabl_cli
