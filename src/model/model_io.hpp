// Model files: JSON, human-readable and diff-friendly (one line per FAP of
// a cell), read and written with nlohmann-json.
//
//   {"format": "fapbayes-model", "version": 1,
//    "provenance": {"source", "created", "measurement", "notes"},
//    "faps": ["f3_open_jaw", ...],
//    "counts": [{"emotion", "intensity", "n"}, ...],          (may be empty)
//    "cells": [{"emotion", "gender", "intensity",
//               "stats": {"f3_open_jaw": {"n", "mean", "sd", "m2"}, ...}}, ...]}
//
// Loading checks the format name and version, the structure and every
// number (finite; n >= 0 and whole; sd > 0, or sd >= 0 when counts are
// given; m2 consistent with sd); an error names the file and the field,
// e.g. "models/x.json: cells[3].stats.f31_raise_l_i_eyebrow.sd: expected a
// number > 0, found -2".
#pragma once

#include <string>

#include "model/model.hpp"

namespace fapbayes {

inline constexpr int kModelFormatVersion = 1;

std::string FormatModel(const Model& model);
Model ParseModel(const std::string& text, const std::string& where);
Model ReadModel(const std::string& path);
void WriteModel(const Model& model, const std::string& path);  // atomically

// models/ckplus-strong.json in the source tree (the default model).
std::string DefaultModelPath();

}  // namespace fapbayes
