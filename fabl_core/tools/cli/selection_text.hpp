#pragma once
/// @file selection_text.hpp
/// How the fabl tool prints a hyperparameter choice (eval's per-fold lines, its report, train --select).

#include <string>

#include <fmt/format.h>

#include "fabl_core/evaluation/evaluation.hpp"

namespace fabl_cli
{

/// "gamma_modality G, gamma_joint G, levels L, second moments yes|no, mirrored yes|no, joints K|all", or for
/// another recipe
/// "recipe R, gamma_modality G, gamma_joint G".
inline std::string selection_text(const fabl_core::Selection & s)
{
  if (s.other_recipe) {
    return fmt::format("recipe {}, gamma_modality {}, gamma_joint {}", s.other_recipe->recipe.name,
      s.other_recipe->solver.gamma_modality, s.other_recipe->solver.gamma_joint);
  }
  return fmt::format("gamma_modality {}, gamma_joint {}, levels {}, second moments {}, mirrored {}, joints {}",
    s.gamma_modality, s.gamma_joint, s.levels, s.second_moments ? "yes" : "no", s.mirror ? "yes" : "no",
    s.keep_joints == 0 ? std::string("all") : std::to_string(s.keep_joints));
}

}  // namespace fabl_cli
