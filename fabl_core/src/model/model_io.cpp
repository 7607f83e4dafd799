#include "fabl_core/model/model_io.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "fabl_core/errors.hpp"
#include "skeleton/joint_layout_yaml.hpp"
#include "common/yaml_helpers.hpp"

namespace fabl_core
{

namespace
{

/// 17 significant digits make every double round-trip through its decimal text exactly.
constexpr int kRoundTripDigits = 17;
constexpr const char * kFormatName = "fabl_model";

void emit_row(YAML::Emitter & out, const Eigen::Ref<const Eigen::RowVectorXd> & v)
{
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) {out << v(i);}
  out << YAML::EndSeq;
}

Eigen::RowVectorXd read_row(const std::string & src, const YAML::Node & node, const std::string & key, Eigen::Index size)
{
  const auto values = detail::as_doubles(src, node, key);
  if (static_cast<Eigen::Index>(values.size()) != size) {
    detail::fail(src, node, "key '" + key + "': expected " + std::to_string(size) + " numbers, found " +
      std::to_string(values.size()));
  }
  Eigen::RowVectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    if (!std::isfinite(values[static_cast<std::size_t>(i)])) {
      detail::fail(src, node[static_cast<std::size_t>(i)], "key '" + key + "[" + std::to_string(i) + "]': not finite");
    }
    v(i) = values[static_cast<std::size_t>(i)];
  }
  return v;
}

}  // namespace

std::string model_to_yaml(const FablModel & m)
{
  m.validate();
  YAML::Emitter out;
  out.SetDoublePrecision(kRoundTripDigits);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatName;
  out << YAML::Key << "format_version" << YAML::Value << kModelFormatVersion;
  out << YAML::Key << "layout" << YAML::Value;
  detail::emit_joint_layout(out, m.layout);

  out << YAML::Key << "recipe" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << m.recipe.name;
  out << YAML::Key << "kind" << YAML::Value << to_string(m.kind);
  if (m.kind == FeatureKind::histogram) {
    out << YAML::Key << "bins" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int b : m.recipe.bins) {out << b;}
    out << YAML::EndSeq;
    out << YAML::Key << "shrink_bins" << YAML::Value << m.recipe.shrink_bins;
  } else {
    out << YAML::Key << "levels" << YAML::Value << m.pyramid.levels;
    out << YAML::Key << "second_moments" << YAML::Value << m.pyramid.second_moments;
    out << YAML::Key << "extremes" << YAML::Value << m.pyramid.extremes;
    out << YAML::Key << "angular_momentum" << YAML::Value << m.pyramid.has_angular_momentum();
    out << YAML::Key << "direction_histograms" << YAML::Value << m.pyramid.has_direction_histograms();
    out << YAML::Key << "couplings" << YAML::Value << m.pyramid.has_couplings();   // of the layout's mirrored pairs
    out << YAML::Key << "speed_exponent" << YAML::Value << m.pyramid.speed_exponent;
  }
  out << YAML::EndMap;
  if (!m.feature_joints.empty()) {
    out << YAML::Key << "feature_joints" << YAML::Value << YAML::Flow << YAML::BeginSeq;   // body-part selection
    for (int j : m.feature_joints) {out << m.layout.joints[static_cast<std::size_t>(j)].name;}
    out << YAML::EndSeq;
  }

  if (m.feature_mean.size() > 0) {
    out << YAML::Key << "standardization" << YAML::Value << YAML::BeginMap;
    out << YAML::Comment("x <- (x - mean) / scale, per feature, fitted on the training data");
    out << YAML::Key << "mean" << YAML::Value;
    emit_row(out, m.feature_mean.transpose());
    out << YAML::Key << "scale" << YAML::Value;
    emit_row(out, m.feature_scale.transpose());
    if (m.feature_clip > 0.0) {
      out << YAML::Key << "clip" << YAML::Value << m.feature_clip;
      out << YAML::Comment("then x <- min(max(x, -clip), clip)");
    }
    out << YAML::EndMap;
  }

  if (m.kind == FeatureKind::histogram) {
  out << YAML::Key << "ranges" << YAML::Value << YAML::BeginMap;
  out << YAML::Comment("raw [lo, hi] per joint (rows, layout order) and axis, before the shrink");
  for (int mod = 0; mod < kModalityCount; ++mod) {
    out << YAML::Key << modality_name(mod) << YAML::Value << YAML::BeginMap;
    for (const char * which : {"lo", "hi"}) {
      const auto & M = std::string(which) == "lo" ? m.ranges.lo[static_cast<std::size_t>(mod)] :
        m.ranges.hi[static_cast<std::size_t>(mod)];
      out << YAML::Key << which << YAML::Value << YAML::BeginSeq;
      for (Eigen::Index j = 0; j < M.rows(); ++j) {emit_row(out, M.row(j));}
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  }

  out << YAML::Key << "solver" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "gamma_modality" << YAML::Value << m.solver.gamma_modality;
  out << YAML::Key << "gamma_joint" << YAML::Value << m.solver.gamma_joint;
  out << YAML::Key << "intercept" << YAML::Value << to_string(m.solver.intercept);
  out << YAML::Key << "max_iterations" << YAML::Value << m.solver.max_iterations;
  out << YAML::Key << "tolerance" << YAML::Value << m.solver.tolerance;
  out << YAML::Key << "epsilon" << YAML::Value << m.solver.epsilon;
  out << YAML::Key << "ridge" << YAML::Value << m.solver.ridge;
  out << YAML::EndMap;

  out << YAML::Key << "classes" << YAML::Value << YAML::Flow << m.class_names;
  out << YAML::Key << "bias" << YAML::Value;
  emit_row(out, m.bias.transpose());
  out << YAML::Key << "weights" << YAML::Value;
  // The feature order of the model's recipe: histograms by modality, joint, axis, bin; temporal pyramids
  // by modality, joint coordinate, segment, then mean and deviation (then minimum and maximum).
  const std::string statistics = m.pyramid.extremes ? "mean|deviation|minimum|maximum" : "mean|deviation";
  out << YAML::Comment("one row per class, " + std::to_string(m.feature_dimension()) + " values in feature order (" +
    (m.kind == FeatureKind::pyramid ? "modality, joint, axis, segment, " + statistics : "modality, joint, axis, bin") + ")");
  out << YAML::BeginSeq;
  for (Eigen::Index c = 0; c < m.weights.cols(); ++c) {emit_row(out, m.weights.col(c).transpose());}
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace
{

FablModel parse_model_unguarded(const std::string & text, const std::string & src)
{
  using namespace detail;
  const YAML::Node root = load_yaml_text(text, src);
  if (!root.IsMap()) {throw ParseError(src, 0, "not a FABL model file (expected a YAML mapping)");}
  if (get<std::string>(src, root, "format", "a string") != kFormatName) {
    fail(src, root["format"], std::string("key 'format': expected '") + kFormatName + "'");
  }
  const int version = get<int>(src, root, "format_version", "an integer");
  if (version != kModelFormatVersion && version != 1) {
    fail(src, root["format_version"], "key 'format_version': version " + std::to_string(version) +
      " is not supported (this build reads versions 1 and " + std::to_string(kModelFormatVersion) + ")");
  }
  reject_unknown_keys(src, root,
    {"format", "format_version", "layout", "recipe", "feature_joints", "ranges", "standardization", "solver",
      "classes", "bias", "weights"}, "model");

  FablModel m;
  m.layout = joint_layout_from_yaml(require(src, root, "layout"), src);
  const int J = m.layout.size();

  const YAML::Node recipe = require(src, root, "recipe");
  reject_unknown_keys(src, recipe, {"name", "kind", "bins", "shrink_bins", "levels", "second_moments", "extremes",
    "angular_momentum", "direction_histograms", "couplings", "speed_exponent"}, "recipe");
  m.recipe.name = get<std::string>(src, recipe, "name", "a string");
  if (recipe["kind"]) {
    const auto kind = get<std::string>(src, recipe, "kind", "histogram or pyramid");
    if (kind == "pyramid") {m.kind = FeatureKind::pyramid;} else if (kind != "histogram") {
      fail(src, recipe["kind"], "key 'recipe.kind': '" + kind + "' is not histogram or pyramid");
    }
  }
  const int J0 = m.layout.size();
  if (m.kind == FeatureKind::pyramid) {
    m.pyramid.levels = get<int>(src, recipe, "levels", "an integer");
    // Absent in the files of models trained before the key existed, which had none.
    m.pyramid.second_moments = recipe["second_moments"] && get<bool>(src, recipe, "second_moments", "true or false");
    m.pyramid.extremes = recipe["extremes"] && get<bool>(src, recipe, "extremes", "true or false");
    m.pyramid.angular_momentum = recipe["angular_momentum"] && get<bool>(src, recipe, "angular_momentum", "true or false");
    if (m.pyramid.angular_momentum && !m.pyramid.second_moments) {
      fail(src, recipe["angular_momentum"], "key 'recipe.angular_momentum': true needs 'second_moments: true' (it is one of the second moments)");
    }
    m.pyramid.direction_histograms = recipe["direction_histograms"] &&
      get<bool>(src, recipe, "direction_histograms", "true or false");
    if (m.pyramid.direction_histograms && !m.pyramid.second_moments) {
      fail(src, recipe["direction_histograms"], "key 'recipe.direction_histograms': true needs 'second_moments: true' "
        "(they are chosen with the second moments)");
    }
    if (recipe["speed_exponent"]) {m.pyramid.speed_exponent = get<double>(src, recipe, "speed_exponent", "a number in 0..1");}
    try {
      m.pyramid.validate();
    } catch (const ConfigError & e) {fail(src, recipe, e.what());}
    m.ranges.joint_count = J0;
  } else {
  const YAML::Node bins = require(src, recipe, "bins");
  if (!bins.IsSequence() || bins.size() != kModalityCount) {fail(src, bins, "key 'recipe.bins': expected 4 bin counts");}
  for (std::size_t i = 0; i < kModalityCount; ++i) {
    m.recipe.bins[i] = as<int>(src, bins[i], "recipe.bins[" + std::to_string(i) + "]", "an integer");
  }
  m.recipe.shrink_bins = get<double>(src, recipe, "shrink_bins", "a number");
  try {
    m.recipe.validate();
  } catch (const ConfigError & e) {fail(src, recipe, e.what());}

  const YAML::Node ranges = require(src, root, "ranges");
  m.ranges.joint_count = J;
  for (int mod = 0; mod < kModalityCount; ++mod) {
    const std::string key = std::string("ranges.") + modality_name(mod);
    const YAML::Node r = require(src, ranges, modality_name(mod));
    for (const char * which : {"lo", "hi"}) {
      const YAML::Node rows = require(src, r, which);
      if (!rows.IsSequence() || static_cast<int>(rows.size()) != J) {
        fail(src, rows, "key '" + key + "." + which + "': expected " + std::to_string(J) + " rows (one per joint)");
      }
      Eigen::MatrixXd M(J, axes_of(mod));
      for (int j = 0; j < J; ++j) {
        M.row(j) = read_row(src, rows[static_cast<std::size_t>(j)], key + "." + which + "[" + std::to_string(j) + "]", axes_of(mod));
      }
      (std::string(which) == "lo" ? m.ranges.lo : m.ranges.hi)[static_cast<std::size_t>(mod)] = M;
    }
  }
  }
  if (const YAML::Node fj = root["feature_joints"]) {
    if (!fj.IsSequence() || fj.size() == 0) {fail(src, fj, "key 'feature_joints': expected a list of joint names");}
    for (std::size_t k = 0; k < fj.size(); ++k) {
      const auto name = as<std::string>(src, fj[k], "feature_joints[" + std::to_string(k) + "]", "a joint name");
      const int j = m.layout.index_of(name);
      if (j < 0) {fail(src, fj[k], "key 'feature_joints': '" + name + "' is not a joint of layout '" + m.layout.name + "'");}
      m.feature_joints.push_back(j);
    }
    if (m.kind != FeatureKind::pyramid) {fail(src, fj, "key 'feature_joints': a joint selection needs the pyramid recipe");}
  }
  // Absent in files of models before the key existed, which had none.
  if (recipe["couplings"] && get<bool>(src, recipe, "couplings", "true or false")) {
    if (m.kind != FeatureKind::pyramid) {fail(src, recipe["couplings"], "key 'recipe.couplings': true needs the pyramid recipe");}
    m.pyramid.couplings = mirrored_joint_pairs(m.layout, m.feature_joints);
    if (m.pyramid.couplings.empty()) {
      fail(src, recipe["couplings"], "key 'recipe.couplings': true, but layout '" + m.layout.name +
        "' has no mirrored pair of joints among the feature joints");
    }
  }
  if (const YAML::Node st = root["standardization"]) {
    reject_unknown_keys(src, st, {"mean", "scale", "clip"}, "standardization");
    const Eigen::Index d0 = m.expected_dimension();
    m.feature_mean = read_row(src, require(src, st, "mean"), "standardization.mean", d0).transpose();
    m.feature_scale = read_row(src, require(src, st, "scale"), "standardization.scale", d0).transpose();
    // Absent in files of models before the key existed, which were not clamped.
    if (st["clip"]) {
      m.feature_clip = as<double>(src, st["clip"], "standardization.clip", "a number > 0");
      if (!(std::isfinite(m.feature_clip) && m.feature_clip > 0.0)) {
        fail(src, st["clip"], "key 'standardization.clip': expected a number > 0 (leave the key out for none)");
      }
    }
  }

  const YAML::Node solver = require(src, root, "solver");
  reject_unknown_keys(src, solver,
    {"gamma_modality", "gamma_joint", "intercept", "max_iterations", "tolerance", "epsilon", "ridge"}, "solver");
  m.solver.gamma_modality = get<double>(src, solver, "gamma_modality", "a number");
  m.solver.gamma_joint = get<double>(src, solver, "gamma_joint", "a number");
  const auto intercept = get<std::string>(src, solver, "intercept", "'fitted' or 'paper'");
  if (intercept == "fitted") {m.solver.intercept = InterceptMode::fitted;} else if (intercept == "paper") {
    m.solver.intercept = InterceptMode::paper;
  } else {fail(src, solver["intercept"], "key 'solver.intercept': '" + intercept + "' is not 'fitted' or 'paper'");}
  m.solver.max_iterations = get<int>(src, solver, "max_iterations", "an integer");
  m.solver.tolerance = get<double>(src, solver, "tolerance", "a number");
  m.solver.epsilon = get<double>(src, solver, "epsilon", "a number");
  m.solver.ridge = get<double>(src, solver, "ridge", "a number");

  const YAML::Node classes = require(src, root, "classes");
  if (!classes.IsSequence() || classes.size() < 2) {fail(src, classes, "key 'classes': expected a list of at least 2 names");}
  for (std::size_t i = 0; i < classes.size(); ++i) {
    m.class_names.push_back(as<std::string>(src, classes[i], "classes[" + std::to_string(i) + "]", "a string"));
  }
  const auto C = static_cast<Eigen::Index>(m.class_names.size());
  const Eigen::Index d = m.expected_dimension();
  m.bias = read_row(src, require(src, root, "bias"), "bias", C).transpose();
  const YAML::Node weights = require(src, root, "weights");
  if (!weights.IsSequence() || static_cast<Eigen::Index>(weights.size()) != C) {
    fail(src, weights, "key 'weights': expected " + std::to_string(C) + " rows (one per class)");
  }
  m.weights.resize(d, C);
  for (Eigen::Index c = 0; c < C; ++c) {
    m.weights.col(c) = read_row(src, weights[static_cast<std::size_t>(c)], "weights[" + std::to_string(c) + "]", d).transpose();
  }
  try {
    m.validate();
  } catch (const FablError & e) {throw ParseError(src, 0, e.what());}
  return m;
}

}  // namespace

FablModel parse_model(const std::string & text, const std::string & src)
{
  return detail::guarded(src, [&] {return parse_model_unguarded(text, src);});
}

void save_model(const FablModel & model, const std::string & path)
{
  const std::string text = model_to_yaml(model);
  std::ofstream out(path);
  if (!out) {throw FablError("cannot write model file '" + path + "'");}
  out << "# FABL model (fabl_core). Load with fabl_core::load_model() or `fabl predict --model`.\n" << text;
  if (!out) {throw FablError("failed writing model file '" + path + "'");}
}

FablModel load_model(const std::string & path)
{
  std::ifstream in(path);
  if (!in) {throw ParseError(path, 0, "cannot open model file");}
  std::stringstream text;
  text << in.rdbuf();
  return parse_model(text.str(), path);
}

}  // namespace fabl_core
