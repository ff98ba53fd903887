#include "model/model_io.hpp"

#include <cmath>
#include <filesystem>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/output.hpp"
#include "core/paths.hpp"
#include "core/text.hpp"
#include "core/version.hpp"
#include "mpeg4/faps.hpp"

#ifndef FAPBAYES_SOURCE_TREE
#define FAPBAYES_SOURCE_TREE "."
#endif

namespace fapbayes {

using nlohmann::json;

std::string DefaultModelPath() { return ShippedFile("models/ckplus.json", FAPBAYES_SOURCE_TREE); }
std::string DefaultMeanNeutralModelPath() { return ShippedFile("models/ckplus-mean-neutral.json", FAPBAYES_SOURCE_TREE); }
std::string DefaultModelPath(Reference reference) { return reference == Reference::kMeanNeutral ? DefaultMeanNeutralModelPath() : DefaultModelPath(); }

std::string FormatModel(const Model& model) {
  std::string out = "{\n";
  out += "  \"format\": \"fapbayes-model\",\n  \"version\": " + std::to_string(kModelFormatVersion) + ",\n";
  const json provenance = {{"source", model.provenance.source},
                           {"created", model.provenance.created},
                           {"measurement", model.provenance.measurement},
                           {"notes", model.provenance.notes},
                           {"reference", Name(model.provenance.reference)},
                           {"software", model.provenance.software.empty() ? "fapbayes " + std::string(Version()) : model.provenance.software}};
  out += "  \"provenance\": " + provenance.dump(-1, ' ', false, json::error_handler_t::replace) + ",\n";
  json faps = json::array();
  for (int f : model.faps()) faps.push_back(FapColumnName(f));
  out += "  \"faps\": " + faps.dump() + ",\n";
  out += "  \"counts\": [";
  bool first = true;
  for (const auto& [key, n] : model.counts()) {
    out += std::string(first ? "\n" : ",\n") + "    " +
           json{{"emotion", Name(key.first)}, {"intensity", Name(key.second)}, {"n", n}}.dump();
    first = false;
  }
  out += first ? "],\n" : "\n  ],\n";
  out += "  \"cells\": [";
  first = true;
  for (const auto& [key, cell] : model.cells()) {
    out += std::string(first ? "\n" : ",\n") + "    {\"emotion\": " + json(Name(key.emotion)).dump() +
           ", \"gender\": " + json(Name(key.gender)).dump() + ", \"intensity\": " + json(Name(key.intensity)).dump() +
           ", \"stats\": {";
    first = false;
    bool first_stat = true;
    for (std::size_t c = 0; c < cell.size(); ++c) {
      if (!cell[c]) continue;
      const FapStats& s = *cell[c];
      json stat = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}};
      if (s.has_counts()) stat["m2"] = s.m2;
      out += std::string(first_stat ? "\n" : ",\n") + "      " + json(FapColumnName(model.faps()[c])).dump() + ": " + stat.dump();
      first_stat = false;
    }
    out += first_stat ? "}" : "\n    }";
    if (const Eigen::MatrixXd* scatter = model.FindScatter(key)) {
      out += ", \"scatter\": [";
      for (Eigen::Index r = 0; r < scatter->rows(); ++r) {
        json row = json::array();
        for (Eigen::Index c = r; c < scatter->cols(); ++c) row.push_back((*scatter)(r, c));
        out += std::string(r ? ",\n" : "\n") + "      " + row.dump();
      }
      out += "\n    ]";
    }
    out += "}";
  }
  out += first ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

namespace {

class Checker {
 public:
  explicit Checker(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(where_, field + ": " + message);
  }
  const json& Member(const json& obj, const std::string& field, const char* name, json::value_t type, const char* what) const {
    if (!obj.is_object() || !obj.contains(name)) Fail(field + (field.empty() ? "" : ".") + name, std::string("expected ") + what + ", found nothing");
    const json& v = obj.at(name);
    if (v.type() != type && !(type == json::value_t::number_float && v.is_number())) {
      Fail(field + (field.empty() ? "" : ".") + name, std::string("expected ") + what + ", found " + Quote(v.dump(), 30));
    }
    return v;
  }
  std::string String(const json& obj, const std::string& field, const char* name) const {
    return Member(obj, field, name, json::value_t::string, "a string").get<std::string>();
  }
  double Number(const json& obj, const std::string& field, const char* name) const {
    const double v = Member(obj, field, name, json::value_t::number_float, "a number").get<double>();
    if (!std::isfinite(v)) Fail(field + "." + name, "expected a finite number");
    return v;
  }

 private:
  std::string where_;
};

std::size_t LineOfByte(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// The upper triangle of a cell's scatter matrix, checked against its statistics.
Eigen::MatrixXd ParseScatter(const Checker& check, const json& cell, const std::string& field, const Model& model, const CellKey& key) {
  const std::string sfield = field + ".scatter";
  const json& rows = check.Member(cell, field, "scatter", json::value_t::array, "an array of rows (the upper triangle)");
  const Eigen::Index F = model.num_faps();
  if (static_cast<Eigen::Index>(rows.size()) != F) {
    check.Fail(sfield, "expected " + std::to_string(F) + " rows (one per FAP), found " + std::to_string(rows.size()));
  }
  const Model::Cell& stats = *model.FindCell(key);
  const double n = model.CellCount(key);
  for (Eigen::Index f = 0; f < F; ++f) {
    const auto& st = stats[static_cast<std::size_t>(f)];
    if (!st || !st->has_counts() || st->n != n) {
      check.Fail(sfield, "a cell with a scatter matrix needs counted statistics of the same n for every FAP; " + FapColumnName(model.faps()[static_cast<std::size_t>(f)]) +
                             (st ? " has n " + FormatNumber(st->n) + ", others " + FormatNumber(n) : " has none"));
    }
  }
  Eigen::MatrixXd S(F, F);
  for (Eigen::Index r = 0; r < F; ++r) {
    const std::string rfield = sfield + "[" + std::to_string(r) + "]";
    const json& row = rows[static_cast<std::size_t>(r)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != F - r) {
      check.Fail(rfield, "expected " + std::to_string(F - r) + " numbers (row " + std::to_string(r) + " of the upper triangle), found " + Quote(row.dump(), 30));
    }
    for (Eigen::Index c = r; c < F; ++c) {
      const json& v = row[static_cast<std::size_t>(c - r)];
      if (!v.is_number() || !std::isfinite(v.get<double>())) check.Fail(rfield + "[" + std::to_string(c - r) + "]", "expected a finite number, found " + Quote(v.dump(), 30));
      S(r, c) = S(c, r) = v.get<double>();
    }
    const double m2 = stats[static_cast<std::size_t>(r)]->m2;
    if (std::abs(S(r, r) - m2) > 1e-9 * std::max(std::abs(m2), 1e-300) && !(m2 == 0 && S(r, r) == 0)) {
      check.Fail(rfield + "[0]", "the diagonal must equal m2 of " + FapColumnName(model.faps()[static_cast<std::size_t>(r)]) + " (" + FormatNumber(m2) +
                                      ") within a relative 1e-9, found " + FormatNumber(S(r, r)));
    }
  }
  return S;
}

// Every intensity's pooled mixt scatter positive semi-definite; counts consistent.
void CheckScatters(const Checker& check, const Model& model) {
  for (Intensity i : kCellIntensities) {
    Eigen::MatrixXd pooled = Eigen::MatrixXd::Zero(model.num_faps(), model.num_faps());
    std::string names;
    for (const auto& [key, cell] : model.cells()) {
      const Eigen::MatrixXd* S = model.FindScatter(key);
      if (!S || !PooledAt(key, i)) continue;
      pooled += *S;
      names += (names.empty() ? "" : ", ") + ToString(key);
      const auto count = model.counts().find({key.emotion, key.intensity});
      if (model.has_counts() && (count == model.counts().end() || count->second != model.CellCount(key))) {
        check.Fail("counts", "the cell " + ToString(key) + " has " + FormatNumber(model.CellCount(key)) + " samples, the counts say " +
                                 (count == model.counts().end() ? std::string("none") : FormatNumber(count->second)));
      }
    }
    if (names.empty()) continue;
    // The eigenvalues, not an LDLT: a pooled matrix of few samples is singular
    // (rank = samples - cells), and Eigen's LDLT reports a singular matrix as a
    // numerical issue although it is positive semi-definite.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(pooled, Eigen::EigenvaluesOnly);
    const double scale = std::max(pooled.diagonal().maxCoeff(), 1e-300);
    if (eigen.info() != Eigen::Success || eigen.eigenvalues().minCoeff() < -1e-9 * scale) {
      check.Fail("cells", "the pooled scatter matrix of the " + std::string(Name(i)) + " cells (" + names + ") is not positive semi-definite");
    }
  }
}

}  // namespace

namespace {

// The text as JSON; InputError naming the line of a syntax error.
json ParseJson(const std::string& text, const std::string& where) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto pos = what.find("parse error");
    throw InputError(where, LineOfByte(text, e.byte), "expected a JSON model file (truncated or malformed?): " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {  // e.g. out_of_range: a number too large for a double ("15e463")
    const std::string what = e.what();
    const auto pos = what.find("] ");
    throw InputError(where, "expected a JSON model file with finite numbers: " + (pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

Emotion EmotionOf(const Checker& check, const json& obj, const std::string& field) {
    const std::string name = check.String(obj, field, "emotion");
    const auto e = ParseEmotion(name);
    if (!e || ToLower(name) != Name(*e)) check.Fail(field + ".emotion", "expected one of " + EmotionNameList() + ", found " + Quote(name));
    return *e;
  }

// The neutral class has intensity none, and only it.
Intensity IntensityOf(const Checker& check, const json& obj, const std::string& field, Emotion e) {
    const std::string name = check.String(obj, field, "intensity");
    const auto i = ParseIntensity(name);
    if (e == Emotion::kNeutral) {
      if (i != Intensity::kNone) check.Fail(field + ".intensity", "expected none (the neutral class has no intensity), found " + Quote(name));
    } else if (!i || *i == Intensity::kUnknown || *i == Intensity::kNone || name.empty()) {
      check.Fail(field + ".intensity", "expected mild or strong, found " + Quote(name));
    }
    return *i;
  }

// A cell's statistics of one FAP: n, mean and sd, and m2 (sd = sqrt(m2 / (n - 1))) when it has counts.
FapStats ParseStats(const Checker& check, const json& stat, const std::string& sfield) {
  FapStats s;
  s.n = check.Number(stat, sfield, "n");
  if (s.n < 0 || s.n != std::floor(s.n)) check.Fail(sfield + ".n", "expected a whole number >= 0, found " + stat["n"].dump());
  s.mean = check.Number(stat, sfield, "mean");
  s.sd = check.Number(stat, sfield, "sd");
  if (s.has_counts()) {
    s.m2 = check.Number(stat, sfield, "m2");
    if (s.sd < 0) check.Fail(sfield + ".sd", "expected a number >= 0, found " + stat["sd"].dump());
    if (s.m2 < 0) check.Fail(sfield + ".m2", "expected a number >= 0, found " + stat["m2"].dump());
    const double expected = s.n >= 2 ? std::sqrt(s.m2 / (s.n - 1)) : 0.0;
    if (std::abs(expected - s.sd) > 1e-6 * std::max(1.0, s.sd)) {
      check.Fail(sfield + ".sd", "expected sqrt(m2 / (n - 1)) = " + FormatNumber(expected) + ", found " + stat["sd"].dump());
    }
  } else if (!(s.sd > 0)) {
    check.Fail(sfield + ".sd", "expected a number > 0, found " + stat["sd"].dump());
  }
  return s;
}

// The format, version, FAPs and provenance: an empty model of those FAPs.
Model ParseModelHeader(const Checker& check, const json& doc, long long& file_version) {
  if (!doc.is_object()) check.Fail("(top level)", "expected a JSON object");
  if (check.String(doc, "", "format") != "fapbayes-model") check.Fail("format", "expected \"fapbayes-model\", found " + Quote(doc["format"].get<std::string>()));
  const json& version = check.Member(doc, "", "version", json::value_t::number_unsigned, "a whole version number");
  file_version = version.get<long long>();
  if (file_version < kOldestModelFormatVersion || file_version > kModelFormatVersion) {
    check.Fail("version", "expected version " + std::to_string(kOldestModelFormatVersion) + " to " + std::to_string(kModelFormatVersion) +
                              " (this fapbayes), found " + version.dump() +
                              " (unknown version: made by another fapbayes?)");
  }
  const json& prov = check.Member(doc, "", "provenance", json::value_t::object, "an object");
  std::vector<int> faps;
  const json& fap_names = check.Member(doc, "", "faps", json::value_t::array, "an array of FAP names");
  for (std::size_t k = 0; k < fap_names.size(); ++k) {
    const std::string field = "faps[" + std::to_string(k) + "]";
    if (!fap_names[k].is_string()) check.Fail(field, "expected a FAP name such as \"f31_raise_l_i_eyebrow\"");
    const auto fap = ParseFapColumnName(fap_names[k].get<std::string>());
    if (!fap) check.Fail(field, "expected a FAP name such as \"f31_raise_l_i_eyebrow\", found " + Quote(fap_names[k].get<std::string>()));
    if (std::find(faps.begin(), faps.end(), *fap) != faps.end()) check.Fail(field, "FAP given twice");
    faps.push_back(*fap);
  }
  if (faps.empty()) check.Fail("faps", "expected at least one FAP");
  Model model(faps);
  model.provenance = {check.String(prov, "provenance", "source"), check.String(prov, "provenance", "created"),
                      check.String(prov, "provenance", "measurement"), check.String(prov, "provenance", "notes")};
  if (prov.contains("software")) model.provenance.software = check.String(prov, "provenance", "software");
  if (prov.contains("reference")) {  // absent in files written before there were two: own-neutral
    const std::string name = check.String(prov, "provenance", "reference");
    const auto reference = ParseReference(name);
    if (!reference) check.Fail("provenance.reference", "expected own-neutral or mean-neutral, found " + Quote(name));
    model.provenance.reference = *reference;
  }
  return model;
}

void ParseCounts(const Checker& check, const json& doc, Model& model) {
  const json& counts = check.Member(doc, "", "counts", json::value_t::array, "an array");
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const std::string field = "counts[" + std::to_string(k) + "]";
    const double n = check.Number(counts[k], field, "n");
    if (n < 0 || n != std::floor(n)) check.Fail(field + ".n", "expected a whole number >= 0, found " + counts[k]["n"].dump());
    const Emotion e = EmotionOf(check, counts[k], field);
    model.SetCount(e, IntensityOf(check, counts[k], field, e), n);
  }
}

void ParseCells(const Checker& check, const json& doc, long long file_version, Model& model) {
  const json& cells = check.Member(doc, "", "cells", json::value_t::array, "an array of cells");
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const std::string field = "cells[" + std::to_string(k) + "]";
    const std::string gender_name = check.String(cells[k], field, "gender");
    const auto gender = ParseCellGender(gender_name);
    if (!gender) check.Fail(field + ".gender", "expected female, male or mixt, found " + Quote(gender_name));
    const Emotion e = EmotionOf(check, cells[k], field);
    const CellKey key{e, *gender, IntensityOf(check, cells[k], field, e)};
    if (model.FindCell(key)) check.Fail(field, "cell " + ToString(key) + " given twice");
    model.MutableCell(key);
    const json& stats = check.Member(cells[k], field, "stats", json::value_t::object, "an object of FAP statistics");
    for (const auto& [name, stat] : stats.items()) {
      const std::string sfield = field + ".stats." + name;
      const auto fap = ParseFapColumnName(name);
      if (!fap) check.Fail(sfield, "expected a FAP name such as \"f31_raise_l_i_eyebrow\"");
      const int column = model.Column(*fap);
      if (column < 0) check.Fail(sfield, "FAP not in the model's \"faps\" list");
      const FapStats s = ParseStats(check, stat, sfield);
      model.SetStats(key, column, s);
    }
    if (cells[k].is_object() && cells[k].contains("scatter")) {
      if (file_version < 2) check.Fail(field + ".scatter", "scatter matrices need version 2, the file says version " + std::to_string(file_version));
      model.SetScatter(key, ParseScatter(check, cells[k], field, model, key));
    }
  }
}

}  // namespace

Model ParseModel(const std::string& text, const std::string& where) {
  const json doc = ParseJson(text, where);
  const Checker check(where);
  long long file_version = 0;
  Model model = ParseModelHeader(check, doc, file_version);
  ParseCounts(check, doc, model);
  ParseCells(check, doc, file_version, model);
  CheckScatters(check, model);
  return model;
}

Model ReadModel(const std::string& path) { return ParseModel(ReadTextFile(path), path); }

void WriteModel(const Model& model, const std::string& path) { WriteFileAtomically(path, FormatModel(model)); }

}  // namespace fapbayes
