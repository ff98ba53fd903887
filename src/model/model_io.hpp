// Model files: JSON, human-readable and diff-friendly (one line per FAP of
// a cell), read and written with nlohmann-json.
//
//   {"format": "fapbayes-model", "version": 2,
//    "provenance": {"source", "created", "measurement", "notes"},
//    "faps": ["f3_open_jaw", ...],
//    "counts": [{"emotion", "intensity", "n"}, ...],          (may be empty)
//    "cells": [{"emotion", "gender", "intensity",
//               "stats": {"f3_open_jaw": {"n", "mean", "sd", "m2"}, ...},
//               "scatter": [[S_00, S_01, ...], [S_11, ...], ...]}, ...]}
//
// "scatter" (version 2, optional per cell) is the upper triangle of the
// cell's scatter matrix, row k holding S_kk .. S_k,F-1 in the order of
// "faps" (stored as a triangle, so symmetric by construction). Version 1
// files (no scatter) still load.
//
// Loading checks the format name and version, the structure and every
// number (finite; n >= 0 and whole; sd > 0, or sd >= 0 when counts are
// given; m2 consistent with sd); an error names the file and the field,
// e.g. "models/x.json: cells[3].stats.f31_raise_l_i_eyebrow.sd: expected a
// number > 0, found -2". A scatter matrix must have one row per FAP of the
// right length, a cell with it counted statistics of one n for every FAP, a
// diagonal equal to each FAP's m2 (relative 1e-9); the mixt cells' scatter
// matrices of each intensity, pooled, must be positive semi-definite (its
// least eigenvalue >= -1e-9 times its largest diagonal entry: an LDLT
// fails on the singular matrices few samples give; the error names the
// cells). The counts of a model
// whose cells have scatter must equal its mixt cells' n.
#pragma once

#include <string>

#include "model/model.hpp"

namespace fapbayes {

inline constexpr int kModelFormatVersion = 2;
inline constexpr int kOldestModelFormatVersion = 1;

std::string FormatModel(const Model& model);
Model ParseModel(const std::string& text, const std::string& where);
Model ReadModel(const std::string& path);
void WriteModel(const Model& model, const std::string& path);  // atomically

// models/ckplus.json (the default model): an installed binary's
// ../share/fapbayes/models, else the source tree's (core/paths.hpp).
std::string DefaultModelPath();
// models/ckplus-mean-neutral.json: the default model of samples without a
// neutral frame (reference mean-neutral, with the neutral class).
std::string DefaultMeanNeutralModelPath();
// The default model of a reference.
std::string DefaultModelPath(Reference reference);

}  // namespace fapbayes
