// fapbayes animate: key frames of emotions -> an MPEG-4 .fap animation.
#include <cmath>

#include "common.hpp"
#include "measure/neutral_face.hpp"
#include "synth/sequence_synth.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "model/model_io.hpp"
#include "mpeg4/faps.hpp"
#include "plot/plot.hpp"
#include "synth/animation.hpp"
#include "synth/fap_file.hpp"

namespace fapbayes::cli {

namespace {
CurvePlot AnimationPlot(const Animation& a, const std::string& title) {
  CurvePlot plot;
  plot.title = title;
  plot.x_label = "time (s)";
  plot.y_label = "FAP value (FAPU)";
  for (Eigen::Index f = 0; f < a.values.rows(); ++f) plot.x.push_back(static_cast<double>(f) / a.fps);
  for (std::size_t k = 0; k < a.faps.size(); ++k) {
    const Eigen::VectorXd column = a.values.col(static_cast<Eigen::Index>(k));
    if (column.cwiseAbs().maxCoeff() < 0.5) continue;  // FAPs that never move are left out of the picture
    plot.curves.push_back({FapColumnName(a.faps[k]), std::vector<double>(column.data(), column.data() + column.size())});
  }
  for (std::size_t k = 0; k < a.key_times.size(); ++k) plot.markers.push_back({a.key_times[k], a.key_labels[k]});
  return plot;
}
po::options_description Options() {
  po::options_description options("animate options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("keys", po::value<std::vector<std::string>>()->multitoken(), "key frames emotion[:intensity]@seconds (or neutral@seconds)")
      ("script", po::value<std::string>(), "a file of key frames (whitespace separated; # starts a comment)")
      ("output,o", po::value<std::string>(), "the .fap file to write")
      ("model", po::value<std::string>()->default_value(DefaultModelPath()), "the model whose means (or cells) make the key frames")
      ("gender", po::value<std::string>()->default_value(""), "female or male: that gender's cells where the model has them")
      ("sample", "draw each key frame from the model's cells instead of taking their means")
      ("seed", po::value<std::uint64_t>()->default_value(1), "random seed for --sample")
      ("fps", po::value<double>()->default_value(25.0), "frames per second")
      ("slope", po::value<double>()->default_value(8.0), "sigmoid slope a of y = 1 / (1 + exp(-a (x + b))), x in [-1, 1] over a transition")
      ("delay", po::value<double>()->default_value(0.0), "sigmoid delay b (shifts the steepest point; 0 = the middle)")
      ("name", po::value<std::string>()->default_value("fapbayes"), "the animation's name in the .fap header (one token)")
      ("plot", po::value<std::string>(), "also draw the FAP curves over time to this PNG file")
      ("landmarks", po::value<std::string>(), "also write the animation as a landmark sequence (an OpenFace-style CSV with the true label of each frame): a synthetic face, head motion and noise")
      ("noise", po::value<double>()->default_value(0.5), "--landmarks: landmark noise (pixels)")
      ("no-motion", "--landmarks: no head motion");
  return options;
}

// The key frames of --script or of the command line (malformed ones there: a usage error, exit 2).
std::vector<KeyFrame> KeysFrom(const po::variables_map& vm) {
  std::vector<KeyFrame> keys;
  if (vm.count("script")) {
    const std::string path = vm["script"].as<std::string>();
    keys = ParseScript(ReadTextFile(path, std::size_t{1} << 20), path);
  } else {
    std::string text;
    for (const auto& k : vm["keys"].as<std::vector<std::string>>()) text += k + " ";
    // Key frames on the command line are arguments: malformed ones are a usage error (exit 2).
    try {
      keys = ParseScript(text, "key frames");
    } catch (const InputError& e) {
      throw UsageError(e.message());
    }
  }
  return keys;
}

// The frame rate, the sigmoid, gender and sampling, each checked; options that would change nothing are errors.
AnimationOptions AnimationOptionsFrom(const po::variables_map& vm, const std::vector<KeyFrame>& keys) {
  AnimationOptions o;
  o.fps = vm["fps"].as<double>();
  o.sigmoid = {vm["slope"].as<double>(), vm["delay"].as<double>()};
  RequireFlag(o.fps > 0 && o.fps <= 1000, "--fps", "in (0, 1000]");
  // The .fap header holds a whole frame rate.
  if (vm.count("output")) RequireFlag(o.fps >= 1 && o.fps == std::floor(o.fps), "--fps", "a whole number of frames per second (the .fap header holds an integer)");
  // At most 10,000,000 frames (checked before the arithmetic can overflow).
  if (!(keys.back().time * o.fps <= 1e7)) throw UsageError("the key frame " + keys.back().text + " lies beyond 10000000 frames at " + FormatNumber(o.fps) + " fps");
  // Every key frame is a frame of its own: two keys on one frame would drop one silently.
  for (std::size_t k = 1; k < keys.size(); ++k) {
    if (std::lround(keys[k].time * o.fps) == std::lround(keys[k - 1].time * o.fps)) {
      throw UsageError("the key frames " + keys[k - 1].text + " and " + keys[k].text + " fall on the same frame at " + FormatNumber(o.fps) +
                       " fps: put them at least " + FormatNumber(1.0 / o.fps) + " s apart, or raise --fps");
    }
  }
  // Options that would change nothing are errors, not silently ignored.
  if (!vm.count("landmarks")) {
    if (!vm["noise"].defaulted()) throw UsageError("--noise is landmark noise of --landmarks; this run writes no landmarks");
    if (vm.count("no-motion")) throw UsageError("--no-motion is for --landmarks; this run writes no landmarks");
  }
  if (!vm["seed"].defaulted() && !vm.count("sample") && !vm.count("landmarks")) throw UsageError("--seed is for --sample (or the noise of --landmarks); nothing here is random");
  RequireFlag(o.sigmoid.slope > 0, "--slope", "> 0");
  const auto gender = ParseGender(vm["gender"].as<std::string>());
  if (!gender) throw UsageError("unknown --gender \"" + vm["gender"].as<std::string>() + "\": expected female or male");
  o.gender = *gender;
  o.sample = vm.count("sample") > 0;
  o.seed = vm["seed"].as<std::uint64_t>();
  return o;
}
}  // namespace

int RunAnimate(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::positional_options_description positional;
  positional.add("keys", -1);
  po::variables_map vm;
  if (ParseArgs(args, options, positional, vm, out,
                "usage: fapbayes animate neutral@0 joy:strong@1 surprise:mild@2.5 neutral@4 -o out.fap [--plot out.png]\n"
                "       fapbayes animate --script keys.txt -o out.fap\n\n"
                "Writes an ASCII MPEG-4 .fap animation (as Xface and Greta read) whose key frames are the model's FAP means\n"
                "for each emotion, joined by sigmoid transitions (the paper's equation 3), rescaled to start and end\n"
                "exactly at the key values. Neutral is all zeros.")) {
    return 0;
  }
  if (!vm.count("output") && !vm.count("landmarks")) throw UsageError("animate needs -o OUT.fap or --landmarks SEQUENCE.csv");
  if (vm.count("keys") == vm.count("script")) throw UsageError("give the key frames either on the command line or with --script FILE");
  const std::vector<KeyFrame> keys = KeysFrom(vm);
  const AnimationOptions o = AnimationOptionsFrom(vm, keys);
  const std::string model_path = vm["model"].as<std::string>();
  const Model model = ReadModel(model_path);
  if (model.provenance.reference != Reference::kOwnNeutral) {
    throw UsageError("--model " + model_path + " holds " + std::string(Name(model.provenance.reference)) +
                     " statistics (FAPs against the mean neutral face); key frames are FAPs against the face's own neutral, from an own-neutral model");
  }
  NoteGenderFallback("animate", vm, model, model_path, err);
  const Animation animation = Animate(model, keys, o, model_path);
  const std::string name = vm["name"].as<std::string>();
  // The animation, its landmarks and its plot are written together, or none; the first two streamed frame by frame.
  OutputSet files;
  std::string first;
  if (vm.count("output")) {
    first = vm["output"].as<std::string>();
    WriteFapFile(files.Add(first).stream(), "2.1", name, animation.fps, static_cast<std::size_t>(animation.values.rows()),
                 [&](std::size_t f) { return ToFapFrame(animation, f); });
  }
  if (vm.count("landmarks")) {
    SequenceSynthOptions so;
    so.noise = vm["noise"].as<double>();
    RequireFlag(so.noise >= 0, "--noise", ">= 0");
    so.head_motion = vm.count("no-motion") == 0;
    so.seed = o.seed;
    if (first.empty()) first = vm["landmarks"].as<std::string>();
    WriteSequenceCsv(files.Add(vm["landmarks"].as<std::string>()).stream(), animation, ReadNeutralFace(DefaultNeutralFacePath()), so);
  }
  if (vm.count("plot")) files.Add(vm["plot"].as<std::string>()).stream() << RenderCurves(AnimationPlot(animation, "fapbayes animate: " + name), vm["plot"].as<std::string>());
  files.Commit();
  const bool more = vm.count("output") + vm.count("landmarks") + vm.count("plot") > 1;
  err << "fapbayes animate: wrote " << Counted(static_cast<std::size_t>(animation.values.rows()), "frame") << " at " << o.fps << " fps to " << first << (more ? " (and more)" : "") << "\n";
  return 0;
}

}  // namespace fapbayes::cli
