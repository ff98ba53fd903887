// fapbayes face: import a mean neutral face for synthesis.
#include <filesystem>

#include "common.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "measure/neutral_face.hpp"

namespace fapbayes::cli {

int RunFace(const Args& args, std::ostream& out, std::ostream& /*err*/) {
  po::options_description options("face options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("action", po::value<std::string>(), "import")
      ("input", po::value<std::string>(), "CSV with header point,x,y,sd_x,sd_y (68 rows, ES0 = 100 frame)")
      ("output,o", po::value<std::string>()->default_value("-"), "output file; - = stdout")
      ("modes", po::value<std::string>(), "principal modes of the face (mode,variance,x0,y0,...), written beside the output as <stem>-modes.csv")
      ("note", po::value<std::string>()->default_value(""), "a provenance line to record in the file");
  po::positional_options_description positional;
  positional.add("action", 1).add("input", 1);
  po::variables_map vm;
  if (ParseArgs(args, options, positional, vm, out,
                "usage: fapbayes face import SHAPE.csv -o data/neutral-face.csv [--modes MODES.csv] [--note TEXT]\n\n"
                "Checks a mean neutral 68-point face (point,x,y,sd_x,sd_y) and writes it with its provenance,\n"
                "for `synth` to start from.")) {
    return 0;
  }
  if (!vm.count("action") || vm["action"].as<std::string>() != "import") throw UsageError("expected the action import");
  if (!vm.count("input")) throw UsageError("expected the CSV to import");
  const std::string input = vm["input"].as<std::string>();
  NeutralFace face = ReadNeutralFace(input);
  std::string provenance = "Mean neutral 68-point face; x right, y down; eye-centre midpoint at the origin, ES0 = 100.\n";
  if (!vm["note"].as<std::string>().empty()) provenance += vm["note"].as<std::string>() + "\n";
  provenance += "Imported from " + std::filesystem::path(input).filename().string() + " by `fapbayes face import`.\n";
  face.provenance = provenance + face.provenance;
  const std::string output_path = vm["output"].as<std::string>();
  if (vm.count("modes")) {
    std::error_code ec;
    const auto status = std::filesystem::status(output_path, ec);
    const bool device = output_path == "-" || output_path.rfind("/dev/", 0) == 0 || output_path.rfind("/proc/", 0) == 0 ||
                        (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status));
    if (device) throw UsageError("--modes needs -o FILE, a file of its own: the modes are written beside it, found " + output_path);
    ParseNeutralFaceModes(ReadTextFile(vm["modes"].as<std::string>()), vm["modes"].as<std::string>(), face);
  }
  std::vector<std::pair<std::string, std::string>> files = {{output_path, FormatNeutralFace(face)}};
  if (vm.count("modes")) files.emplace_back(ModesPathFor(output_path), FormatNeutralFaceModes(face));
  WriteFilesAtomically(files, &out);  // both or neither
  return 0;
}

}  // namespace fapbayes::cli
