#pragma once
// `fabl eval --report DIR`: a Markdown summary with the accuracy table and SVG pictures.

#include <string>
#include <vector>

#include "fabl_core/evaluation/evaluation.hpp"
#include "fabl_core/model/fabl_model.hpp"

namespace fabl_cli
{

struct ReportRun
{
  std::string name;
  fabl_core::Dataset dataset;            // the sequences the run used (for the drawing pose)
  fabl_core::EvaluationResult result;
  fabl_core::FablModel model;            // trained on all of the run's sequences, for the importance pictures
};

/// Creates DIR (and its parents) if need be, so that a report that could not be written fails before the
/// evaluation rather than after it. @throws fabl_core::FablError when DIR cannot be made or written.
void prepare_report_folder(const std::string & dir);

/// Writes DIR/summary.md and per run confusion_<run>.svg, joints_<run>.svg, modalities_<run>.svg.
/// @throws fabl_core::FablError when DIR cannot be written.
void write_report(const std::string & dir, const std::string & heading, const std::vector<ReportRun> & runs);

}  // namespace fabl_cli
