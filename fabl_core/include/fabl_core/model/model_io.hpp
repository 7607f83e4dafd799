#pragma once
/// @file model_io.hpp
/// Model files: readable YAML, numbers with 17 significant digits so that a model round-trips exactly.

#include <string>

#include "fabl_core/model/fabl_model.hpp"

namespace fabl_core
{

/// Model file format written by this version. Loading accepts this version and version 1 (histogram
/// models without `kind`, `levels` and `standardization`).
constexpr int kModelFormatVersion = 2;

std::string model_to_yaml(const FablModel & model);
/// @throws ParseError naming @p source, the line and the key at fault.
FablModel parse_model(const std::string & yaml_text, const std::string & source);

/// @throws FablError when the file cannot be written.
void save_model(const FablModel & model, const std::string & path);
/// @throws ParseError naming the file, line and key for a missing, corrupt or inconsistent model.
FablModel load_model(const std::string & path);

}  // namespace fabl_core
