// What a command reads: datasets, pairs, photographs, FAP tables, lists of
// images, and a cluster's share of a list.
#pragma once

#include <boost/program_options.hpp>

#include <istream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "detect/detect.hpp"
#include "landmarks/dataset.hpp"
#include "measure/fap_source.hpp"
#include "measure/measure.hpp"

namespace fapbayes::cli {

namespace po = boost::program_options;

// Dataset (positional) or a pair (--neutral/--expressive with optional labels).
// Also --measurement (for landmark data), --strict and --threads.
// `pairs`: also the options of a single pair or photograph (--neutral,
// --expressive, --image, ...; not for train and evaluate, which need datasets).
void AddDatasetOptions(po::options_description& options, bool pairs = true);
std::unique_ptr<DatasetReader> OpenDataset(const po::variables_map& vm);
// The rows to work on: the pair, the dataset or the FAP table named in vm,
// with --gender and --intensity (when given) replacing every row's labels.
// `keep_unlabelled`: CK+ sequences without an emotion file too (for classify).
std::unique_ptr<FapSource> OpenFapSource(const po::variables_map& vm, const MeasureOptions& measurement, bool keep_unlabelled = false);
// The same for the dataset or FAP table at `path` (evaluate's --train and --test).
std::unique_ptr<FapSource> OpenFapSourceAt(const std::string& path, const po::variables_map& vm, const MeasureOptions& measurement, bool keep_unlabelled = false);

// A FAP table's rows against models of another measurement would be scored
// wrongly: InputError naming `input` and both measurements when `source`
// (a table that says its measurement, or the default when it does not) and
// `measurement` (the models') differ. Landmark data is measured with the
// models' measurement, so it always agrees.
void CheckTableMeasurement(const FapSource& source, const std::string& measurement, const std::string& input);

// The photographs named by args: files, folders (their photographs, in name
// order) and "-" (one path per line of `in`). InputError for a folder without photographs.
std::vector<std::string> ImageList(const std::vector<std::string>& args, std::istream& in);

// The k-th of N interleaved parts of a list ("k/N", 1 <= k <= N): items
// k - 1, k - 1 + N, ... (UsageError otherwise), so that N processes of a
// cluster share a list and their outputs together are the whole.
std::vector<std::string> Shard(const std::vector<std::string>& items, const std::string& spec);

// --predictor and --upsample (checked), for the commands that detect faces.
DetectOptions DetectOptionsFrom(const po::variables_map& vm);

// Output names from the images' stems; images of the same stem (in other
// folders) get -2, -3, ... in the order given, so none overwrites another;
// nor does any take a name in `reserved` (the command's own files).
std::vector<std::string> UniqueStems(const std::vector<std::string>& images, const std::set<std::string>& reserved = {});

}  // namespace fapbayes::cli
