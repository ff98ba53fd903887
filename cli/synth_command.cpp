// fapbayes synth: labelled synthetic datasets drawn from a model.
#include <filesystem>

#include "common.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "model/model_io.hpp"
#include "synth/dataset_synth.hpp"

namespace fapbayes::cli {

namespace {
std::optional<Gender> GenderOption(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const auto g = ParseGender(text);
  if (!g || text.empty()) throw UsageError("unknown --gender \"" + text + "\": expected female, male or unknown");
  return g;
}
std::optional<Intensity> IntensityOption(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const auto i = ParseIntensity(text);
  if (!i || *i == Intensity::kUnknown) throw UsageError("unknown --intensity \"" + text + "\": expected mild or strong");
  return i;
}
}  // namespace

int RunSynth(const Args& args, std::ostream& out, std::ostream& err) {
  po::options_description options("synth options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("model", po::value<std::string>(), "the model to draw from (default: models/ckplus.json; with --reference mean-neutral, models/ckplus-mean-neutral.json)")
      ("reference", po::value<std::string>()->default_value("own-neutral"), "own-neutral (pairs of frames) or mean-neutral (single frames, measured against the mean neutral face; needs a mean-neutral model)")
      ("out,o", po::value<std::string>(), "the dataset folder to write; with --format fapcsv, the FAP table file (either appears whole or not at all)")
      ("format", po::value<std::string>()->default_value("pts"), "landmark files: ckplus, pts or fp; or fapcsv for a FAP table")
      ("per-class", po::value<int>()->default_value(10), "samples per emotion")
      ("subjects", po::value<int>()->default_value(5), "synthetic subjects (each with a face of their own)")
      ("gender", po::value<std::string>()->default_value(""), "female, male or unknown (default: alternate when the model has gender cells)")
      ("intensity", po::value<std::string>()->default_value(""), "mild or strong (default: every intensity of the model, in turn)")
      ("noise", po::value<double>()->default_value(0.0), "landmark noise, sd in pixels")
      ("pose", "a random head pose (similarity transform) per frame")
      ("range", "draw FAPs within the variation ranges of the paper's equations 1 and 2 (truncated Gaussians)")
      ("seed", po::value<std::uint64_t>()->default_value(1), "random seed; the same seed gives the same dataset anywhere")
      ("face", po::value<std::string>()->default_value(DefaultNeutralFacePath()), "the neutral face model (point,x,y,sd_x,sd_y)")
      ("face-size", po::value<double>()->default_value(200.0), "face size in pixels (eye distance = size / 2.3)")
      ("force", "replace an existing dataset that synth made (a folder with synth's synth-info.txt; any other folder is never replaced), or an existing FAP table file");
  po::variables_map vm;
  if (ParseArgs(args, options, {}, vm, out,
                "usage: fapbayes synth --out DIR [--model M] [--per-class N] [--subjects S] [--format ckplus|pts|fp|fapcsv]\n"
                "                      [--gender g] [--intensity i] [--noise PX] [--pose] [--range] [--seed K]\n\n"
                "Draws FAP vectors from the model's cells and turns them into landmark pairs of synthetic subjects\n"
                "(the inverse of the measurement), written with a manifest (synthetic-manifest.csv) that every\n"
                "command reads as a dataset; or, with --format fapcsv, a FAP table file (--out FILE.csv). With --reference mean-neutral,\n"
                "single frames (no neutral frame) whose FAPs against the mean neutral face are the drawn ones, and the\n"
                "neutral class of the model.")) {
    return 0;
  }
  if (!vm.count("out")) throw UsageError("synth needs --out DIR (with --format fapcsv: --out FILE.csv)");
  SynthOptions o;
  o.format = ForFlag("--format", [&] { return ParseSynthFormat(vm["format"].as<std::string>()); });
  o.per_class = vm["per-class"].as<int>();
  o.subjects = vm["subjects"].as<int>();
  o.gender = GenderOption(vm["gender"].as<std::string>());
  o.intensity = IntensityOption(vm["intensity"].as<std::string>());
  o.noise = vm["noise"].as<double>();
  RequireFlag(o.per_class >= 1, "--per-class", "at least 1");
  RequireFlag(o.subjects >= 1, "--subjects", "at least 1");
  RequireFlag(o.noise >= 0, "--noise", ">= 0 pixels");
  o.pose = vm.count("pose") > 0;
  o.within_range = vm.count("range") > 0;
  o.seed = vm["seed"].as<std::uint64_t>();
  o.face_size = vm["face-size"].as<double>();
  if (!(o.face_size >= 20 && o.face_size <= 1e5)) throw UsageError("--face-size must be between 20 and 100000 pixels");
  const auto reference = ParseReference(vm["reference"].as<std::string>());
  if (!reference) throw UsageError("unknown --reference \"" + vm["reference"].as<std::string>() + "\": expected own-neutral or mean-neutral");
  o.reference = *reference;
  const std::string model_path = vm.count("model") ? vm["model"].as<std::string>() : DefaultModelPath(o.reference);
  const Model model = ReadModel(model_path);
  NoteGenderFallback("synth", vm, model, model_path, err);
  const NeutralFace face = ReadNeutralFace(vm["face"].as<std::string>());
  const std::string out_dir = vm["out"].as<std::string>();
  std::error_code ec;
  if (o.format == SynthFormat::kFapCsv) {  // a FAP table is a file
    // Options of landmark files would change nothing in a table of FAPs: errors, not silently ignored.
    for (const char* flag : {"noise", "pose", "face-size", "face"}) {
      if (vm.count(flag) && !vm[flag].defaulted()) throw UsageError(std::string("--") + flag + " shapes landmark files; --format fapcsv writes FAPs only");
    }
    const std::string problem = OutputFileProblem(out_dir);
    if (!problem.empty()) throw UsageError("--out: cannot write " + out_dir + ": " + problem);
    if (!vm.count("force") && std::filesystem::is_regular_file(out_dir, ec)) {
      throw UsageError(out_dir + " exists: choose another --out, or --force to replace it");
    }
    const std::size_t n = WriteSyntheticFapTable(model, face, o, model_path, out_dir);
    err << "fapbayes synth: wrote " << Counted(n, "synthetic sample") << " (FAPs) to " << out_dir << "\n";
    return 0;
  }
  const std::string folder_problem = OutputFolderProblem(out_dir);
  if (!folder_problem.empty()) throw UsageError("--out: cannot write " + out_dir + ": " + folder_problem);
  const std::string problem = SyntheticDatasetProblem(out_dir, vm.count("force") > 0);
  if (!problem.empty()) throw UsageError("--out " + out_dir + " " + problem + (vm.count("force") ? "" : ": choose another --out, or --force to replace a dataset synth made"));
  const std::size_t n = WriteSyntheticDataset(model, face, o, model_path, vm["out"].as<std::string>(), vm.count("force") > 0);
  err << "fapbayes synth: wrote " << Counted(n, "synthetic sample") << " to " << vm["out"].as<std::string>() << "\n";
  return 0;
}

}  // namespace fapbayes::cli
