#pragma once
// JSON and text renderings of evaluation results.

#include <string>

#include <nlohmann/json.hpp>

#include "fabl_core/evaluation/evaluation.hpp"

namespace fabl_cli
{

nlohmann::json confusion_to_json(const fabl_core::ConfusionMatrix & c);
nlohmann::json evaluation_to_json(const fabl_core::EvaluationResult & r, const fabl_core::TrainingOptions & options);
/// A human-readable summary: per-fold and pooled accuracy and the confusion matrix with class names.
std::string evaluation_to_text(const fabl_core::EvaluationResult & r);

}  // namespace fabl_cli
