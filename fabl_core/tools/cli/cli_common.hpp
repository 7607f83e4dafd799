#pragma once
// Options and loading shared by the fabl subcommands.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fabl_core/datasets/dataset.hpp"
#include "fabl_core/evaluation/evaluation.hpp"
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
  std::string actions;            // empty: all; else keep only these classes (names or 1-based numbers)
  bool drop_nan_frames{false};    // generic: drop frames with NaN coordinates instead of refusing the file
};

/// The default recipe's settings when none is given. They are what `--select` (training subjects only)
/// chose most often over the 16 outer folds of the Baxter, MSR Action3D (cs20, AS1-3) and UTKinect (leave one
/// subject out) evaluations: 2 levels in all 16, gamma_modality 10 in 12; gamma_joint 10 and 1 six times
/// each as a pair, and of those the one-standard-error rule's simpler, the larger. In the solver's
/// convention (fabl_solver.hpp), half the paper's lambdas.
constexpr int kDefaultRecipeLevels = 2;
constexpr double kDefaultRecipeGammaModality = 10.0;
constexpr double kDefaultRecipeGammaJoint = 10.0;
/// The default recipe's temporal crops (TrainingOptions::temporal_crop): 10 % off either end, the first
/// and only size tried; the paper recipe trains on whole sequences, as the authors did.
constexpr double kDefaultRecipeTemporalCrop = 0.1;
/// The default recipe's clamp of every standardised feature (TrainingOptions::feature_clip), at 1.5
/// standard deviations. Chosen on training subjects only (scripts/dev_protocols.sh, 2026-12-24): of the
/// clips 1, 1.5, 2, 3, 4 and 5 tried, 1.5 was the best on the six protocols together and better than none on
/// five of them, as good on the sixth.
constexpr double kDefaultFeatureClip = 1.5;
/// The default recipe's PyramidRecipe::speed_exponent: decided on training subjects only (0, 0.25, 0.5,
/// 0.75 and 1 measured; fabl_core/README.md).
constexpr double kDefaultSpeedExponent = 0.25;
/// The paper recipe's, the authors' settings of the Baxter reproduction.
constexpr double kPaperRecipeGammaModality = 1.0;
constexpr double kPaperRecipeGammaJoint = 0.1;
/// The gammas of the paper's histograms when they compete in the default recipe's inner cross-validation
/// (selection_grid()). Chosen on training subjects only (leave one of MSR cs20's 5 training subjects out,
/// and of either half of UTKinect's 10): 65.7 / 89.0 / 92.7 % with gamma_joint 1, against 61.7 / 87.0 /
/// 86.7 % with the authors' 0.1; the best mean of the eight pairs tried (gamma_modality 0.1 to 10,
/// gamma_joint 0.01 to 3).
constexpr double kHistogramCandidateGammaModality = 1.0;
constexpr double kHistogramCandidateGammaJoint = 1.0;

/// How a model is trained; the defaults are the project's own: fitted ranges and intercept, and the
/// recipe's gammas (above) unless given.
struct ModelOptions
{
  std::string recipe{"default"};
  int levels{kDefaultRecipeLevels};
  std::optional<bool> second_moments;     // unset: chosen by inner cross-validation (selection_grid())
  bool extremes{true};                    // PyramidRecipe::extremes
  bool angular_momentum{true};            // PyramidRecipe::angular_momentum (with the second moments)
  bool direction_histograms{true};        // PyramidRecipe::direction_histograms (with the second moments)
  bool couplings{true};                   // TrainingOptions::couplings
  std::optional<double> speed_exponent;   // unset: kDefaultSpeedExponent (PyramidRecipe::speed_exponent)
  int keep_joints{0};
  std::string ranges_csv;
  std::optional<double> gamma_modality;   // unset: the recipe's
  std::optional<double> gamma_joint;
  std::optional<double> temporal_crop;    // unset: the recipe's
  std::optional<double> feature_clip;     // unset: the recipe's (TrainingOptions::feature_clip)
  std::string mirror{"auto"};             // false, true, or auto: chosen by inner cross-validation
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
/// The inner cross-validation that `eval` runs per fold and `train` on its sequences: with --select the
/// whole grid; without it, for the pyramid recipe, whether to add the second moments (unless given) and the
/// mirror augmentation (--mirror auto), the gammas and levels as given, and for the default recipe (no
/// --second-moments, --mirror true or --keep-joints) whether the paper's histograms do better; otherwise
/// none (nullopt).
std::optional<fabl_core::HyperparameterGrid> selection_grid(const ModelOptions & o, const fabl_core::TrainingOptions & t,
  bool select);

/// Progress goes to stderr so that --json output on stdout stays machine-readable.
void progress(const std::string & line);
extern bool g_quiet;

/// Parses "1,3,5" into subjects.
std::vector<int> parse_subject_list(const std::string & text, const std::string & option);

/// The classes of @p ds listed in @p actions (1-based, in that order), relabelled 0..k-1.
fabl_core::Dataset subset(const fabl_core::Dataset & ds, const std::vector<int> & actions);

/// The 1-based class numbers that @p text names (comma-separated class names or numbers) in @p ds; a name or
/// number the data set does not have, or one given twice, is a ConfigError naming @p option.
std::vector<int> parse_action_list(const std::string & text, const fabl_core::Dataset & ds, const std::string & option);

}  // namespace fabl_cli
