#include "cli_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "fabl_core/datasets/baxter_reader.hpp"
#include "fabl_core/datasets/cad60_reader.hpp"
#include "fabl_core/datasets/generic_reader.hpp"
#include "fabl_core/datasets/msr_reader.hpp"
#include "fabl_core/datasets/utkinect_reader.hpp"
#include "fabl_core/errors.hpp"

namespace fabl_cli
{

bool g_quiet = false;

void progress(const std::string & line)
{
  if (!g_quiet) {std::cerr << "fabl: " << line << std::endl;}
}

void add_data_options(CLI::App & app, DataOptions & o)
{
  app.add_option("--dataset", o.dataset,
    "Data set format: baxter (FABL robot data), msr (MSR Action3D), cad60 (Cornell CAD-60), utkinect "
    "(UTKinect-Action3D), generic (manifest CSV)")
  ->check(CLI::IsMember({"baxter", "msr", "cad60", "utkinect", "generic"}))->capture_default_str();
  app.add_option("--subjects", o.subjects,
    "Use only these subjects' recordings, e.g. 1,3,5 (eval: a development protocol on training subjects only)");
  app.add_option("--actions", o.actions,
    "Use only these actions (classes), by name or 1-based number in the data set's list, e.g. 2,3,5 or "
    "wave,clap; they are renumbered in the order given (eval: e.g. MSR's AS1 subset on training subjects only)");
  app.add_option("--map-to", o.map_to,
    "Down-sample every sequence onto this layout (e.g. openni15) by the recorded layout's maps_to entry");
  app.add_option("--data", o.data,
    "Recordings (baxter: folder of s{S}_a{A}_e{E}.txt; msr: the msr_action3d folder or its "
    "MSRAction3DSkeletonReal3D folder; cad60: the folder holding data1..data4; utkinect: the folder of joints_sSS_eEE.txt and actionLabel.txt; "
    "generic: the manifest CSV)")->required();
  app.add_option("--layout", o.layout,
    "Joint layout: a YAML file or a name in config/layouts (default: openni15 for baxter, kinect_v1_20 for msr, "
    "cad60_15 for cad60, kinect_sdk_20 for utkinect; generic: the layout of the manifest's first row that names one, "
    "else openni15)");
  app.add_flag("--drop-nan-frames", o.drop_nan_frames,
    "generic: drop frames with a NaN or infinite coordinate (a tracker that lost the body), counted per file, "
    "instead of refusing the file (MSR's all-zero frames are always dropped)");
  app.add_option("--sequences", o.sequences, "msr: 'all' usable files, or '557' (files_557.txt, the list most papers use)")
  ->check(CLI::IsMember({"all", "557"}))->capture_default_str();
}

void add_model_options(CLI::App & app, ModelOptions & o)
{
  app.add_option("--recipe", o.recipe,
    "Feature recipe: 'paper' (the authors' histograms), 'pyramid' (body-size-normalised temporal-pyramid "
    "statistics of the same four modalities, standardised) or 'default': the pyramid, unless an inner "
    "cross-validation on the training subjects finds the paper's histograms better by more than the standard "
    "error of the fold-by-fold differences (not with --second-moments, --mirror true or --keep-joints given)")
  ->check(CLI::IsMember({"paper", "pyramid", "default"}))->capture_default_str();
  app.add_option("--levels", o.levels, "Temporal pyramid levels of the pyramid recipe (2: the whole and its halves; "
    "3: and its quarters)")
  ->check(CLI::Range(1, 6))->capture_default_str();
  app.add_option("--second-moments", o.second_moments, "Pyramid recipe: also the products of each joint's axes "
    "(xy, xz, yz) of its pose and of its velocity, as two more modalities, whose means are the joint's second "
    "moments: the direction of a movement, which the per-axis statistics miss; and a third, the angular momentum "
    "(pose - its mean) x velocity, segment means only: whether a joint turns (a circle) or goes to and fro (see "
    "--angular-momentum); and the direction histograms, how long each joint moves in each direction (see "
    "--direction-histograms). true or false. Default: chosen "
    "by an inner cross-validation on the training subjects, one fit with and one without per inner fold, kept "
    "if better by more than the standard error of the fold-by-fold differences")
  ->check(CLI::IsMember({"true", "false"}));
  app.add_option("--angular-momentum", o.angular_momentum, "Pyramid recipe: whether the second moments include "
    "the angular momentum (false: the products alone, as models before 2026-12-22). true or false")
  ->check(CLI::IsMember({"true", "false"}))->capture_default_str();
  app.add_option("--direction-histograms", o.direction_histograms, "Pyramid recipe: whether the second moments "
    "include the direction histograms: per joint and plane (xy, xz, yz), the velocity's length split between the "
    "nearest two of 8 directions, segment means only (a histogram of oriented displacements: a tick, an X and a "
    "circle move in different directions). true or false (false: the second moments before 2026-12-22, 14:15)")
  ->check(CLI::IsMember({"true", "false"}))->capture_default_str();
  app.add_option("--couplings", o.couplings, "Pyramid recipe: the left-right couplings, one more modality: per "
    "pair of mirrored joints (the layout's), the products of the right and left joints' pose (about the torso) "
    "and of their velocities, axis by axis, with each segment's mean and deviation: whether two limbs move "
    "together (a clap, a two-handed push) or against each other (walking, a throw). None for a layout without "
    "mirrored joints. true or false (false: the recipe before 2026-12-22, 11:00)")
  ->check(CLI::IsMember({"true", "false"}))->capture_default_str();
  app.add_option("--extremes", o.extremes, "Pyramid recipe: each temporal segment's minimum and maximum of every "
    "value besides its mean and standard deviation (how high a hand rises, how far a foot reaches; doubles the "
    "features). true or false")
  ->check(CLI::IsMember({"true", "false"}))->capture_default_str();
  app.add_option("--keep-joints", o.keep_joints,
    "Body-part selection (pyramid recipe): keep the torso and the K-1 joints FABL's joint norms rank highest, "
    "retrain on them; the model then ignores the others (faster streaming). 0: all joints")
  ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--ranges", o.ranges_csv,
    "Histogram ranges from a CSV in the authors' format; default: fitted on the training subjects only")
  ->check(CLI::ExistingFile);
  // The solver minimises 1/2 |X^T W + 1 b^T - Y|^2 + gamma sum |w_g|; the paper writes |.|^2 + lambda sum |w_g|
  // (its IRLS weights 1/(2|w_g|)): the same solution for lambda = 2 gamma. Said where the option is.
  app.add_option("--gamma-modality", o.gamma_modality, "Weight of the norm over feature modalities, in this solver's "
    "convention: the objective is 1/2 |X'W + 1b' - Y|^2 + gamma sum |w_g|, so gamma is HALF the paper's lambda "
    "(the paper's lambda_view = 2 x this). Default: " + fmt::format("{}", kDefaultRecipeGammaModality) +
    " for the default recipe (the choice --select makes most often on the four data sets), " +
    fmt::format("{}", kPaperRecipeGammaModality) + " for the paper recipe (the authors')")
  ->check(CLI::NonNegativeNumber);
  app.add_option("--gamma-joint", o.gamma_joint, "Weight of the norm over body parts (joints), in the same convention: "
    "half the paper's lambda_joint. Default: " + fmt::format("{}", kDefaultRecipeGammaJoint) + " for the default "
    "recipe, " + fmt::format("{}", kPaperRecipeGammaJoint) + " for the paper recipe")
  ->check(CLI::NonNegativeNumber);
  app.add_option("--temporal-crop", o.temporal_crop, "Training augmentation: each training sequence also trains "
    "without its first and, again, without its last F of frames (0 <= F < 0.5; 0: whole sequences only), so that "
    "a gesture framed a little differently, as a streaming window frames it, is still the same gesture. Default: " +
    fmt::format("{}", kDefaultRecipeTemporalCrop) + " for the default recipe, 0 for the paper recipe")
  ->check(CLI::Range(0.0, 0.4999));
  app.add_option("--feature-clip", o.feature_clip, "Clamp every standardised feature of the default recipe to "
    "[-C, C] standard deviations of the training data, in training and in recognition (0: no clamping), so that "
    "no single value far outside what the training subjects showed (a tracker glitch, an unusual build or "
    "style) outweighs the rest of a linear score. Stored in the model file (standardization.clip). Default: " +
    fmt::format("{}", kDefaultFeatureClip) + " for the default recipe; the paper recipe's histograms are not "
    "standardised and take none")
  ->check(CLI::NonNegativeNumber);
  app.add_option("--speed-exponent", o.speed_exponent, "Pyramid recipe: speed normalisation. Every feature made "
    "of the velocities is computed from the velocities divided by the sequence's (in streaming, the window's) "
    "mean joint speed to this power: 0 keeps absolute speeds (the recipe before 2026-12-24, 17:00), 1 divides "
    "the speed out entirely; between, a fast or slow performer of an action looks more like the others while "
    "speed still tells a jog from a walk. Stored in the model file (recipe.speed_exponent). Default: " +
    fmt::format("{}", kDefaultSpeedExponent) + " for the default recipe; the paper recipe's histograms take none")
  ->check(CLI::Range(0.0, 1.0));
  app.add_option("--mirror", o.mirror, "Training augmentation: each training sequence (not its crops) also trains "
    "mirrored through the body's plane of symmetry, left and right joints swapped, as if done with the other "
    "hand, for people of either handedness (needs a layout with left and right joints). 'auto': chosen by an "
    "inner cross-validation on the training subjects, kept if better by more than the standard error of the "
    "fold-by-fold differences (the default; it chooses the mirror where the training subjects' own folds gain by "
    "it, e.g. when they include both handednesses). --recipe paper chooses it only with --select, and otherwise "
    "trains without")
  ->check(CLI::IsMember({"false", "true", "auto"}))->capture_default_str();
  app.add_option("--intercept", o.intercept,
    "'fitted' (centre X, b = mean(Y) - W^T mean(X)) or 'paper' (b = class frequencies, X not centred)")
  ->check(CLI::IsMember({"fitted", "paper"}))->capture_default_str();
  app.add_option("--max-iterations", o.max_iterations, "IRLS iteration limit")
  ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--tolerance", o.tolerance, "Stop when the objective changes by at most this")
  ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--solve-form", o.form,
    "Linear systems: 'samples' (n x n), 'features' (d x d) or 'automatic' (the cheaper of the two that fits in "
    "half the machine's memory); all give the same model")
  ->check(CLI::IsMember({"automatic", "samples", "features"}))->capture_default_str();
  app.add_option("--threads", o.threads,
    "Solver threads (over classes and blocks of samples); 0: every core. The model does not depend on it")
  ->check(CLI::NonNegativeNumber)->capture_default_str();
}

std::vector<std::string> layout_search_dirs()
{
  std::vector<std::string> dirs;
  if (const char * env = std::getenv("FABL_LAYOUT_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':'); ) {
      if (!d.empty()) {dirs.push_back(d);}
    }
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {dirs.push_back((exe.parent_path().parent_path() / FABL_SHARE_DIR / "layouts").string());}
  dirs.push_back(std::string(FABL_CONFIG_SOURCE_DIR) + "/layouts");
  return dirs;
}

fabl_core::JointLayout resolve_layout(const std::string & name_or_path)
{
  return fabl_core::find_joint_layout(name_or_path, layout_search_dirs());
}

fabl_core::Dataset load_dataset(const DataOptions & o)
{
  const bool msr = o.dataset == "msr";
  std::string default_layout = msr ? "kinect_v1_20" : o.dataset == "cad60" ? "cad60_15" :
    o.dataset == "utkinect" ? "kinect_sdk_20" : "openni15";
  if (o.dataset == "generic" && o.layout.empty()) {
    const auto named = fabl_core::generic_manifest_layout(o.data);
    if (!named.empty()) {default_layout = named;}
  }
  const auto layout = resolve_layout(!o.layout.empty() ? o.layout : default_layout);
  progress("reading " + o.dataset + " recordings from " + o.data);
  fabl_core::Dataset ds;
  if (msr) {
    namespace fs = std::filesystem;
    const fs::path root(o.data);
    const fs::path skeletons = fs::is_directory(root / "MSRAction3DSkeletonReal3D") ? root / "MSRAction3DSkeletonReal3D" : root;
    std::string list;
    if (o.sequences == "557") {
      list = (fs::is_regular_file(root / "files_557.txt") ? root : skeletons.parent_path()) / "files_557.txt";
    }
    std::vector<std::string> skipped;
    ds = fabl_core::read_msr_dataset(skeletons.string(), layout, list, &skipped);
    for (const auto & id : skipped) {progress("skipped " + id + ": no frame with data (all zeros)");}
  } else if (o.dataset == "cad60") {
    std::vector<std::string> skipped;
    ds = fabl_core::read_cad60_dataset(o.data, layout, {}, &skipped);
    for (const auto & s : skipped) {progress("skipped " + s);}
  } else if (o.dataset == "utkinect") {
    std::vector<std::string> skipped;
    ds = fabl_core::read_utkinect_dataset(o.data, layout, "", &skipped);
    for (const auto & s : skipped) {progress("skipped " + s);}
  } else if (o.dataset == "generic") {
    fabl_core::GenericReadOptions read;
    read.drop_nan_frames = o.drop_nan_frames;
    std::vector<std::string> notes;
    ds = fabl_core::read_generic_dataset(o.data, layout, [](const std::string & name) {return resolve_layout(name);},
        read, &notes);
    for (const auto & n : notes) {progress(n);}
  } else {
    ds = fabl_core::read_baxter_dataset(o.data, layout);
  }
  if (!o.subjects.empty()) {
    const auto keep = parse_subject_list(o.subjects, "--subjects");
    ds.sequences.erase(std::remove_if(ds.sequences.begin(), ds.sequences.end(), [&](const auto & s) {
        return std::find(keep.begin(), keep.end(), s.subject) == keep.end();}), ds.sequences.end());
    if (ds.sequences.empty()) {throw fabl_core::ConfigError("--subjects " + o.subjects + ": no recordings of these subjects");}
  }
  if (!o.actions.empty()) {
    ds = subset(ds, parse_action_list(o.actions, ds, "--actions"));
    if (ds.sequences.empty()) {throw fabl_core::ConfigError("--actions " + o.actions + ": no recordings of these actions");}
  }
  if (!o.map_to.empty()) {
    const auto target = resolve_layout(o.map_to);
    for (auto & s : ds.sequences) {
      s.skeleton = fabl_core::map_to_layout(s.skeleton, ds.layout, target);
      ds.note_mapping(ds.layout.name, target.name);
    }
    progress("mapped " + std::to_string(ds.sequences.size()) + " sequences from " + ds.layout.name + " onto " + target.name);
    ds.layout = target;
  }
  for (const auto & s : ds.sequences) {
    // Velocities and the temporal pyramid of one frame are degenerate: legal, but rarely what was meant.
    if (s.skeleton.frames() == 1) {progress("warning: " + s.id + " has one frame only");}
  }
  for (const auto & m : ds.mappings) {
    progress("layout: " + std::to_string(m.sequences) + " sequences recorded in " + m.from + ", mapped onto " + m.to);
  }
  progress("read " + std::to_string(ds.sequences.size()) + " sequences of " +
    std::to_string(ds.subjects().size()) + " subjects");
  return ds;
}

std::optional<fabl_core::HyperparameterGrid> selection_grid(const ModelOptions & o, const fabl_core::TrainingOptions & t,
  bool select)
{
  fabl_core::HyperparameterGrid grid;
  if (o.second_moments) {grid.second_moments = {*o.second_moments};}
  grid.mirror = o.mirror == "auto" ? std::vector<bool>{false, true} : std::vector<bool>{o.mirror == "true"};
  if (o.recipe == "default" && !o.second_moments && o.mirror != "true" && o.keep_joints == 0) {
    // No recipe named and nothing asked that only the pyramid recipe has: the paper's histograms, without
    // crops, compete too (no data set suits one recipe alone).
    ModelOptions paper = o;
    paper.recipe = "paper";
    paper.gamma_modality = kHistogramCandidateGammaModality;
    paper.gamma_joint = kHistogramCandidateGammaJoint;
    paper.temporal_crop.reset();
    paper.feature_clip.reset();
    paper.speed_exponent.reset();
    paper.ranges_csv.clear();   // then the layout is not needed; t holds the ranges read from the file
    grid.other_recipes.push_back(make_training_options(paper, fabl_core::JointLayout{}));
    grid.other_recipes.back().fixed_ranges = t.fixed_ranges;
  }
  if (select) {
    // The depth is --levels' (2 unless given): when 3 levels were candidates too, the selection chose 2 in
    // all 16 outer folds of the four data sets before the extremes and in all 11 that took the pyramid
    // after, and the 3-level fits (twice the features with the extremes) took MSR Action3D cs20's
    // selection past its minute.
    grid.levels = {o.levels};
    return grid;
  }
  if (t.kind != fabl_core::FeatureKind::pyramid || (o.second_moments && o.mirror != "auto")) {return std::nullopt;}
  grid.gamma_modality = {t.solver.gamma_modality};
  grid.gamma_joint = {t.solver.gamma_joint};
  grid.levels = {t.pyramid.levels};
  grid.keep_joints = {};
  return grid;
}

fabl_core::TrainingOptions make_training_options(const ModelOptions & o, const fabl_core::JointLayout & layout)
{
  fabl_core::TrainingOptions t;
  t.recipe = fabl_core::HistogramRecipe{};
  t.recipe.name = o.recipe == "default" ? "pyramid" : o.recipe;
  if (t.recipe.name == "pyramid") {
    t.kind = fabl_core::FeatureKind::pyramid;
    t.pyramid.levels = o.levels;
    // Unset: the first-order features, the simpler candidate of the choice selection_grid() asks for.
    t.pyramid.second_moments = o.second_moments.value_or(false);
    t.pyramid.extremes = o.extremes;
    t.pyramid.angular_momentum = o.angular_momentum;   // with the second moments, whenever they are in
    t.pyramid.direction_histograms = o.direction_histograms;   // likewise
    t.pyramid.speed_exponent = o.speed_exponent.value_or(kDefaultSpeedExponent);
    t.couplings = o.couplings;
    t.standardize = true;
    t.feature_clip = o.feature_clip.value_or(kDefaultFeatureClip);
  } else if (o.feature_clip.value_or(0.0) > 0.0) {
    throw fabl_core::ConfigError("--feature-clip: recipe '" + o.recipe + "' does not standardise its features, so "
      "there is nothing to clamp (use the default recipe, or leave the option out)");
  } else if (o.speed_exponent.value_or(0.0) > 0.0) {
    throw fabl_core::ConfigError("--speed-exponent: recipe '" + o.recipe + "' is the paper's histograms, which "
      "take no speed normalisation (use the default recipe, or leave the option out)");
  }
  t.keep_joints = o.keep_joints;
  t.mirror = o.mirror == "true";   // auto: the simpler candidate of selection_grid()'s choice
  const bool paper = t.recipe.name == "paper";
  t.solver.gamma_modality = o.gamma_modality.value_or(paper ? kPaperRecipeGammaModality : kDefaultRecipeGammaModality);
  t.solver.gamma_joint = o.gamma_joint.value_or(paper ? kPaperRecipeGammaJoint : kDefaultRecipeGammaJoint);
  t.temporal_crop = o.temporal_crop.value_or(paper ? 0.0 : kDefaultRecipeTemporalCrop);
  t.solver.intercept = o.intercept == "paper" ? fabl_core::InterceptMode::paper : fabl_core::InterceptMode::fitted;
  t.solver.max_iterations = o.max_iterations;
  t.solver.tolerance = o.tolerance;
  t.solver.form = o.form == "samples" ? fabl_core::SolveForm::samples :
    o.form == "features" ? fabl_core::SolveForm::features : fabl_core::SolveForm::automatic;
  t.solver.threads = o.threads;
  if (!o.ranges_csv.empty()) {
    t.fixed_ranges = fabl_core::load_histogram_ranges_csv(o.ranges_csv, layout.size());
  }
  return t;
}

std::vector<int> parse_subject_list(const std::string & text, const std::string & option)
{
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string tok; std::getline(ss, tok, ','); ) {
    try {
      std::size_t used = 0;
      out.push_back(std::stoi(tok, &used));
      if (used != tok.size()) {throw std::invalid_argument(tok);}
    } catch (const std::exception &) {
      throw fabl_core::ConfigError(option + ": '" + tok + "' is not a subject number (expected e.g. 1,3,5)");
    }
  }
  if (out.empty()) {throw fabl_core::ConfigError(option + ": no subjects given");}
  return out;
}

fabl_core::Dataset subset(const fabl_core::Dataset & ds, const std::vector<int> & actions)
{
  fabl_core::Dataset out = ds;
  out.sequences.clear();
  out.class_names.clear();
  for (int a : actions) {out.class_names.push_back(ds.class_names[static_cast<std::size_t>(a - 1)]);}
  for (const auto & s : ds.sequences) {
    const auto it = std::find(actions.begin(), actions.end(), s.label + 1);
    if (it == actions.end()) {continue;}
    auto copy = s;
    copy.label = static_cast<int>(it - actions.begin());
    out.sequences.push_back(std::move(copy));
  }
  return out;
}

std::vector<int> parse_action_list(const std::string & text, const fabl_core::Dataset & ds, const std::string & option)
{
  const auto & names = ds.class_names;
  const auto listing = [&] {
    std::string all;
    for (std::size_t c = 0; c < names.size(); ++c) {all += fmt::format("{}{} {}", c ? ", " : "", c + 1, names[c]);}
    return all;
  };
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string tok; std::getline(ss, tok, ','); ) {
    int number = 0;
    const auto named = std::find(names.begin(), names.end(), tok);
    if (named != names.end()) {
      number = static_cast<int>(named - names.begin()) + 1;
    } else {
      std::size_t used = 0;
      try {number = std::stoi(tok, &used);} catch (const std::exception &) {used = 0;}
      if (used == 0 || used != tok.size() || number < 1 || number > static_cast<int>(names.size())) {
        throw fabl_core::ConfigError(option + ": '" + tok + "' is neither an action of the data set nor its number "
                "(the actions: " + listing() + ")");
      }
    }
    if (std::find(out.begin(), out.end(), number) != out.end()) {
      throw fabl_core::ConfigError(option + ": action '" + tok + "' is given twice");
    }
    out.push_back(number);
  }
  if (out.empty()) {throw fabl_core::ConfigError(option + ": no actions given");}
  return out;
}

}  // namespace fabl_cli
