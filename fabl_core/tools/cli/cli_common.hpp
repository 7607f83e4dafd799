#pragma once
// Options and loading shared by the fabl subcommands.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/learning/training.hpp"

namespace fabl_cli
{

/// Where the recordings come from.
struct DataOptions
{
  std::string dataset{"baxter"};
  std::string data;
  std::string layout;     // empty: the dataset's own layout
  std::string sequences{"all"};   // msr: all, or 557 (the list most papers use)
  std::string map_to;             // empty: keep the recorded layout
  std::string subjects;           // empty: all; else keep only these subjects
  bool drop_nan_frames{false};    // generic: drop frames with NaN coordinates instead of refusing the file
};

/// How a model is trained; the defaults are the project's own: fitted ranges and intercept, and the gammas
/// of fabl_core::SolverSettings (gamma_mod 1, gamma_joint 0.1, in the solver's convention: fabl_solver.hpp).
struct ModelOptions
{
  std::string recipe{"default"};
  int levels{3};
  int keep_joints{0};
  std::string ranges_csv;
  double gamma_modality{1.0};
  double gamma_joint{0.1};
  std::string intercept{"fitted"};
  int max_iterations{50};
  double tolerance{1e-4};
  std::string form{"automatic"};
  int threads{0};   // 0: every core
};

void add_data_options(CLI::App & app, DataOptions & o);
void add_model_options(CLI::App & app, ModelOptions & o);

/// Folders searched for layouts named on the command line: $FABL_LAYOUT_PATH (colon-separated), the
/// installed share/fabl_core/layouts beside the executable, then the source tree's config/layouts.
std::vector<std::string> layout_search_dirs();
fabl_core::JointLayout resolve_layout(const std::string & name_or_path);

fabl_core::Dataset load_dataset(const DataOptions & o);
fabl_core::TrainingOptions make_training_options(const ModelOptions & o, const fabl_core::JointLayout & layout);

/// Progress goes to stderr so that --json output on stdout stays machine-readable.
void progress(const std::string & line);
extern bool g_quiet;

/// Parses "1,3,5" into subjects.
std::vector<int> parse_subject_list(const std::string & text, const std::string & option);

}  // namespace fabl_cli
