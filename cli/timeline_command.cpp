// fapbayes timeline: landmark sequences (OpenFace CSVs, folders of landmark files) -> per-frame emotion timelines.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "common.hpp"
#include "core/text.hpp"
#include "core/output.hpp"
#include "codec/video.hpp"
#include "core/parallel.hpp"
#include "detect/detect.hpp"
#include "detect/image_io.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/neutral_face.hpp"
#include "model/model_io.hpp"
#include "plot/plot.hpp"
#include "timeline/timeline.hpp"
#include "timeline/timeline_io.hpp"
#include "render/render.hpp"
#include "track/track.hpp"

namespace fapbayes::cli {

namespace fs = std::filesystem;

namespace {

// Files and folders; a folder holding CSV files stands for each of them
// (in name order), any other folder for one sequence of landmark files.
std::vector<std::string> SequenceInputs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::error_code ec;
    if (!fs::is_directory(a, ec)) {
      out.push_back(a);
      continue;
    }
    std::vector<std::string> csvs;
    for (const auto& e : fs::directory_iterator(a, ec)) {
      if (e.is_regular_file() && e.path().extension() == ".csv") csvs.push_back(e.path().string());
    }
    std::sort(csvs.begin(), csvs.end());
    if (csvs.empty()) {
      out.push_back(a);
    } else {
      out.insert(out.end(), csvs.begin(), csvs.end());
    }
  }
  return out;
}

// The picture of timelines: the filtered posteriors stacked, the events above.
BandPlot TimelinesPlot(const std::vector<const Timeline*>& timelines) {
  BandPlot plot;
  plot.title = "fapbayes timeline: filtered posteriors and events";
  plot.x_label = "time (s)";
  const std::vector<Emotion> columns = PosteriorColumns(true);
  for (Emotion e : columns) plot.bands.emplace_back(Name(e));
  for (const Timeline* t : timelines) {
    BandPanel panel;
    panel.title = t->source + " (face " + std::to_string(t->face_id) + ")";
    panel.values.resize(static_cast<Eigen::Index>(t->frames.size()), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < t->frames.size(); ++k) {
      panel.x.push_back(t->frames[k].time);
      for (std::size_t c = 0; c < columns.size(); ++c) {
        panel.values(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = t->frames[k].filtered[static_cast<std::size_t>(columns[c])];
      }
    }
    for (const TimelineEvent& e : t->events) {
      const auto band = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), e.emotion) - columns.begin());
      panel.spans.push_back({t->frames[e.onset].time, t->frames[e.offset].time, t->frames[e.apex].time, band, std::string(Name(e.emotion))});
    }
    plot.panels.push_back(std::move(panel));
  }
  return plot;
}

// The photographs of a folder, in name order (none: not a folder of image frames).
std::vector<std::string> ImageFrames(const std::string& path) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return out;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    if (e.is_regular_file() && IsImagePath(e.path().filename().string())) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Result {
  std::vector<Timeline> timelines;
  std::string error;
  std::size_t frames = 0;        // rows: every face's frames
  std::size_t video_frames = 0;  // frames of the input
  std::vector<std::string> unreadable;  // image frames that could not be read (lost frames)
  std::string damage;                   // a damaged or cut video (its readable frames are in the timelines)
};

// What a run does, checked before any work.
struct Plan {
  TimelineOptions timeline;
  TimelineFormat format = TimelineFormat::kCsv;
  std::vector<std::string> inputs;  // with a camera, "camera N" last
  bool per_input = false;           // --out-dir
  std::string out_dir;
  double fps = 25;
  int frames_wanted = 0;                               // --camera
  std::vector<std::vector<std::string>> image_frames;  // per input: its image frames (none: not a folder of them)
  std::vector<std::string> drawn_videos;               // per input: where its drawn video goes ("" none)
  TrackOptions track;
  bool any_images = false;  // faces to track (videos, image frames, a camera)
};

po::options_description Options() {
  po::options_description options("timeline options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("inputs", po::value<std::vector<std::string>>()->multitoken(), "OpenFace CSVs, folders of landmark files (one sequence each) or folders of CSVs")
      ("output,o", po::value<std::string>()->default_value("-"), "the timeline of every input, one file (written whole or not at all); - = stdout")
      ("out-dir", po::value<std::string>(), "instead: one timeline file per input, named after it, and timelines.csv mapping inputs to files")
      ("events", po::value<std::string>(), "also write the events (runs of one emotion: onset, apex, offset) to this CSV file")
      ("format", po::value<std::string>()->default_value("csv"), "csv or jsonl")
      ("faps", "add the measured FAPs to every frame")
      ("plot", po::value<std::string>(), "also draw the timelines (stacked filtered posteriors, events above) to this PNG file, one panel per input and face (at most 16)")
      ("neutral", po::value<std::string>()->default_value("auto"), "the neutral face: auto (estimated from the sequence), first, first:K (median of the first K frames), mean (the mean neutral face) or a landmark file")
      ("stay", po::value<double>()->default_value(0.5), "probability of keeping the same emotion over one second (the filter's stickiness), in (0, 1)")
      ("lag", po::value<int>()->default_value(-1), "-1: smooth over the whole sequence (offline); N >= 0: as a stream would, with a delay of N frames")
      ("fps", po::value<double>()->default_value(25.0), "frame rate of inputs without timestamps (folders)")
      ("model", po::value<std::string>()->default_value(DefaultModelPath()), "the own-neutral model (frames against the person's neutral)")
      ("mean-model", po::value<std::string>()->default_value(DefaultMeanNeutralModelPath()), "the mean-neutral model (--neutral mean and auto)")
      ("measurement", po::value<std::string>()->default_value("ckplus-reference"), "the FAP measurement")
      ("threads", po::value<int>()->default_value(0), "inputs processed at once (0 = every core)")
      ("camera", po::value<int>(), "also a camera (0 = the first), read for --frames frames, filtered with a bounded delay (--lag, 0 by default)")
      ("frames", po::value<int>()->default_value(250), "--camera: the number of frames to read")
      ("redetect", po::value<int>()->default_value(0), "videos and folders of image frames: detect the face again every N frames (0 = only when the track is lost)")
      ("predictor", po::value<std::string>()->default_value(kDefaultPredictorPath), "folders of image frames: dlib's 68-point shape predictor")
      ("upsample", po::value<int>()->default_value(1), "folders of image frames: upsample this many times to find small faces")
      ("faces", po::value<std::string>()->default_value("one"), "videos and image frames: one (the largest face) or all (every face, each with its own face_id)")
      ("draw", po::value<std::string>(), "videos and image frames: write the frames with the landmarks and the filtered label drawn, as an MJPG AVI (one input: this file; several: this folder, one <input>.avi each)")
      ("shard", po::value<std::string>(), "k/N: only the k-th of N interleaved parts of the inputs (1 <= k <= N), for clusters")
      ("force", "with --out-dir or --draw DIR: write into a folder that is not empty, removing the previous run's files first (those its timelines.csv lists; drawn .avi)");
  AddClassifierOptions(options);
  return options;
}

// The options of the inputs, the filter and the outputs.
Plan PlanRun(const po::variables_map& vm) {
  Plan p;
  TimelineOptions& o = p.timeline;
  std::vector<std::string>& inputs = p.inputs;
  if (!vm.count("inputs") && !vm.count("camera")) throw UsageError("timeline needs at least one input (an OpenFace CSV, a video, a folder) or --camera N");
  o.neutral = ParseNeutralSpec(vm["neutral"].as<std::string>());
  if (o.neutral.kind == NeutralSpec::Kind::kFile) ReadLandmarkFile(o.neutral.file);  // a bad neutral file is its own error, before any input
  o.filter.stay = vm["stay"].as<double>();
  RequireFlag(o.filter.stay > 0 && o.filter.stay < 1, "--stay", "in (0, 1)");
  o.lag = vm["lag"].as<int>();
  RequireFlag(o.lag >= -1, "--lag", "-1 or a number of frames >= 0");
  p.fps = vm["fps"].as<double>();
  RequireFlag(p.fps > 0 && p.fps <= 10000, "--fps", "in (0, 10000]");
  o.measure = MeasureOptionsByName(vm["measurement"].as<std::string>());
  const std::string fmt = vm["format"].as<std::string>();
  if (fmt != "csv" && fmt != "jsonl") throw UsageError("--format must be csv or jsonl, found \"" + fmt + "\"");
  p.format = fmt == "csv" ? TimelineFormat::kCsv : TimelineFormat::kJsonl;
  inputs = SequenceInputs(vm.count("inputs") ? vm["inputs"].as<std::vector<std::string>>() : std::vector<std::string>{});
  p.frames_wanted = vm["frames"].as<int>();
  RequireFlag(p.frames_wanted >= 1, "--frames", ">= 1");
  if (vm.count("camera")) {
    RequireFlag(vm["camera"].as<int>() >= 0, "--camera", "a camera index >= 0");
    if (vm["lag"].defaulted()) o.lag = 0;  // a stream: forward filtering
  }
  if (vm.count("shard")) inputs = Shard(inputs, vm["shard"].as<std::string>());
  if (vm.count("plot") && inputs.size() > 16) throw UsageError("--plot draws at most 16 timelines, " + std::to_string(inputs.size()) + " inputs given");
  p.per_input = vm.count("out-dir") > 0;
  if (p.per_input && !vm["output"].defaulted()) throw UsageError("give -o FILE or --out-dir DIR, not both");
  if (p.per_input) {
    const std::string& out_dir = p.out_dir = vm["out-dir"].as<std::string>();
    // The previous run's files: its index and the files it lists.
    std::set<std::string> previous = {"timelines.csv"};
    const fs::path index = fs::path(out_dir) / "timelines.csv";
    std::error_code ec;
    if (fs::is_regular_file(index, ec) && vm.count("force")) {
      bool header = true;
      const std::string text = ReadTextFile(index.string());  // kept alive: the lines are views into it
      for (std::string_view line : SplitLines(text)) {
        if (std::exchange(header, false) || Trim(line).empty()) continue;
        const auto fields = SplitCsvLine(line, {index.string(), 0});
        if (fields.size() > 1 && !fields[1].empty()) previous.insert(fs::path(fields[1]).filename().string());
      }
    }
    PrepareOutputFolder("--out-dir", out_dir, vm.count("force") > 0, [&](const std::string& name) { return previous.count(name) > 0; });
  }
  return p;
}

// The options of face tracking and drawing.
void PlanTracking(const po::variables_map& vm, Plan& p) {
  const std::vector<std::string>& inputs = p.inputs;
  // Folders of image frames are tracked with one landmarker, loaded only when there are some.
  std::vector<std::vector<std::string>>& image_frames = p.image_frames;
  image_frames.assign(inputs.size(), {});
  bool& any_images = p.any_images;
  any_images = vm.count("camera") > 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    image_frames[i] = ImageFrames(inputs[i]);
    any_images = any_images || !image_frames[i].empty() || IsVideoPath(inputs[i]);
  }
  // Options of face tracking would change nothing for landmark inputs: errors, not silently ignored.
  if (!vm.count("camera") && !vm["frames"].defaulted()) throw UsageError("--frames is the number of frames read from --camera; no camera is read");
  if (!any_images) {
    for (const char* flag : {"redetect", "faces", "upsample", "predictor"}) {
      if (!vm[flag].defaulted()) throw UsageError(std::string("--") + flag + " is for videos and folders of image frames (faces tracked); these inputs are landmarks already");
    }
  }
  TrackOptions& track = p.track;
  track.redetect = vm["redetect"].as<int>();
  RequireFlag(track.redetect >= 0, "--redetect", "a number of frames >= 0");
  const std::string faces = vm["faces"].as<std::string>();
  RequireFlag(faces == "one" || faces == "all", "--faces", "one or all");
  track.all_faces = faces == "all";
  // --draw: one file for one input, else a folder; checked before any work.
  std::vector<std::string>& drawn_videos = p.drawn_videos;
  drawn_videos.assign(inputs.size(), "");
  if (vm.count("draw")) {
    const std::string draw = vm["draw"].as<std::string>();
    if (vm.count("camera")) throw UsageError("--draw redraws the frames of video files and folders of image frames, not of a camera");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      if (image_frames[i].empty() && !IsVideoPath(inputs[i])) throw UsageError("--draw: " + inputs[i] + " is neither a video nor a folder of image frames");
    }
    if (inputs.size() == 1) {
      const std::string problem = OutputFileProblem(draw);
      if (!problem.empty()) throw UsageError("--draw " + draw + ": " + problem);
      if (fs::path(draw).extension() != ".avi") throw UsageError("--draw " + draw + ": the drawn video is an MJPG AVI; name it .avi");
      drawn_videos[0] = draw;
    } else {
      if (fs::path(draw).extension() == ".avi") throw UsageError("--draw " + draw + ": several inputs are drawn into a folder, one .avi each; name a folder, not a video");
      PrepareOutputFolder("--draw", draw, vm.count("force") > 0, [](const std::string& name) { return EndsWith(name, ".avi"); });
      const std::vector<std::string> stems = UniqueStems(inputs);
      for (std::size_t i = 0; i < inputs.size(); ++i) drawn_videos[i] = (fs::path(draw) / (stems[i] + ".avi")).string();
    }
  }
}

// One input's sequences (read, or faces tracked through its frames), each filtered into a timeline, and its video drawn.
Result RunInput(const Plan& p, std::size_t i, const po::variables_map& vm, const TimelineClassifiers& models, const FaceLandmarker* landmarker,
                const std::function<void()>& on_frame, const std::function<void(std::size_t)>& add_frames) {
  const std::vector<std::string>& inputs = p.inputs;
  const std::vector<std::vector<std::string>>& image_frames = p.image_frames;
  const double fps = p.fps;
  Result result;
  try {
    std::vector<Sequence> sequences;
    if (vm.count("camera") && i + 1 == inputs.size()) {
      const auto camera = VideoReader::OpenCamera(vm["camera"].as<int>());
      sequences = TrackVideo(*camera, *landmarker, p.track, fps, static_cast<std::size_t>(p.frames_wanted), on_frame);
    } else if (!image_frames[i].empty()) {
      sequences = TrackImageFrames(inputs[i], image_frames[i], *landmarker, p.track, fps, on_frame,
                                   [&](const InputError& e) { result.unreadable.push_back(std::string(e.what()) + " (the frame is counted as lost)"); });
    } else if (IsVideoPath(inputs[i])) {
      const auto video = VideoReader::OpenFile(inputs[i]);
      sequences = TrackVideo(*video, *landmarker, p.track, fps, std::numeric_limits<std::size_t>::max(), on_frame,
                             [&](const InputError& e) { result.damage = e.what(); });
    } else {
      sequences = ReadSequences(inputs[i], fps);
      std::size_t n = 0;
      for (const Sequence& s : sequences) n += s.frames.size();
      add_frames(n);
    }
    for (const Sequence& s : sequences) {
      result.timelines.push_back(RunTimeline(s, models.own.get(), models.mean.get(), models.mean_face, p.timeline));
      result.frames += s.frames.size();  // rows: frames of each face
      result.video_frames = std::max(result.video_frames, s.frames.size());
    }
    if (!p.drawn_videos[i].empty()) DrawTimelineVideo(inputs[i], image_frames[i], sequences, result.timelines, fps, p.drawn_videos[i]);
  } catch (const InputError& e) {
    result.error = e.what();
  }
  return result;
}

// The timelines, the events, the index and the plot, written together (all
// or none), and the summary. Each input is written as soon as it and those
// before it are done (in the inputs' order) and its timelines dropped (kept
// only for --plot, at most 16 inputs), so memory does not grow with the
// number of inputs.
class OrderedOutputs {
 public:
  // `mutex` also guards `progress` (updated by the inputs' threads).
  OrderedOutputs(const Plan& p, const po::variables_map& vm, std::ostream& out, std::ostream& err, Progress& progress, std::mutex& mutex)
      : p_(p), vm_(vm), err_(err), progress_(progress), mutex_(mutex), files_(&out), pending_(p.inputs.size()),
        // An input named timelines.csv must not have its timeline replaced by the index.
        stems_(UniqueStems(p.inputs, p.format == TimelineFormat::kCsv ? std::set<std::string>{"timelines"} : std::set<std::string>{})) {
    faps_ = vm.count("faps") ? &p.timeline.measure.faps : nullptr;
    if (!p.per_input) {
      all_ = &files_.Add(vm["output"].as<std::string>()).stream();
      WriteTimelineHeader(*all_, p.format, faps_);
    }
    if (vm.count("events")) {
      events_ = &files_.Add(vm["events"].as<std::string>()).stream();
      WriteEventsHeader(*events_, p.format);
    }
    mapping_ << "input,output,faces,frames,events,status\n";
  }

  // Input i is done (any thread).
  void Done(std::size_t i, Result result) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_[i] = std::move(result);
    for (; next_ < pending_.size() && pending_[next_]; ++next_) {
      Write(next_, *pending_[next_]);
      if (vm_.count("plot")) {
        for (Timeline& t : pending_[next_]->timelines) plotted_.push_back(std::move(t));
      }
      pending_[next_].reset();
    }
  }

  int Finish() {
    const std::size_t n = p_.inputs.size();
    if (n == 0) {
      // An empty shard of a cluster job: its outputs are empty (headers only), and that is no error.
      err_ << "fapbayes timeline: " << (vm_.count("shard") ? "shard " + vm_["shard"].as<std::string>() + " has no inputs" : std::string("no inputs")) << "\n";
    } else if (failed_ == n) {
      err_ << "fapbayes timeline: no input could be read: nothing was written\n";
      return 1;
    }
    if (p_.per_input) {
      AtomicOutput& index = files_.Add((fs::path(p_.out_dir) / "timelines.csv").string());
      index.stream() << mapping_.str();
    }
    if (vm_.count("plot")) {
      if (plotted_.size() > 16) {
        throw UsageError("--plot draws at most 16 timelines, these inputs have " + std::to_string(plotted_.size()) + ": plot fewer inputs at a time");
      }
      std::vector<const Timeline*> drawn;
      for (const Timeline& t : plotted_) drawn.push_back(&t);
      files_.Add(vm_["plot"].as<std::string>()).stream() << RenderBands(TimelinesPlot(drawn), vm_["plot"].as<std::string>());
    }
    files_.Commit();  // all of them or none
    // Frames of the inputs; with several faces, also how many faces and rows (one per face and frame).
    err_ << "fapbayes timeline: " << Counted(n - failed_, "input") << ", " << Counted(video_frames_, "frame");
    if (faces_tracked_ > n - failed_) err_ << " (" << Counted(faces_tracked_, "face") << ", " << Counted(frames_, "row") << ")";
    err_ << ", " << Counted(events_count_, "event");
    if (failed_) err_ << "; " << failed_ << " of " << Counted(n, "input") << " failed (see above)";
    if (unreadable_) err_ << "; " << Counted(unreadable_, "image frame") << " could not be read (see above)";
    if (damaged_) err_ << "; " << Counted(damaged_, "video") << " damaged or cut (see above)";
    err_ << "\n";
    return failed_ || unreadable_ || damaged_ ? 1 : 0;
  }

 private:
  void Write(std::size_t i, const Result& r) {
    const std::string& input = p_.inputs[i];
    if (!r.unreadable.empty() || !r.error.empty() || !r.damage.empty()) progress_.Clear();
    for (const std::string& message : r.unreadable) err_ << "fapbayes timeline: " << message << "\n";
    unreadable_ += r.unreadable.size();
    if (!r.damage.empty()) {
      err_ << "fapbayes timeline: " << r.damage << "\n";
      ++damaged_;
    }
    if (!r.error.empty()) {
      err_ << "fapbayes timeline: " << r.error << "\n";
      ++failed_;
      mapping_ << input << ",,0,0,0,failed\n";
      return;
    }
    std::ostream* timeline = all_;
    AtomicOutput* one = nullptr;
    std::string path;
    if (p_.per_input) {
      path = (fs::path(p_.out_dir) / (stems_[i] + (p_.format == TimelineFormat::kCsv ? ".csv" : ".jsonl"))).string();
      one = &files_.Add(path);
      timeline = &one->stream();
      WriteTimelineHeader(*timeline, p_.format, faps_);
    }
    std::size_t n_events = 0;
    for (const Timeline& t : r.timelines) {
      WriteTimeline(*timeline, t, p_.format, faps_);
      if (events_) WriteEvents(*events_, t, p_.format);
      n_events += t.events.size();
    }
    if (one) one->Finish();  // its file closed: a run of thousands of inputs holds no more than a few open
    frames_ += r.frames;
    video_frames_ += r.video_frames;
    faces_tracked_ += r.timelines.size();
    events_count_ += n_events;
    if (p_.per_input) {
      mapping_ << input << ',' << path << ',' << r.timelines.size() << ',' << r.frames << ',' << n_events << (r.damage.empty() ? ",ok\n" : ",damaged\n");
    }
  }

  const Plan& p_;
  const po::variables_map& vm_;
  std::ostream& err_;
  Progress& progress_;
  std::mutex& mutex_;
  OutputSet files_;
  std::vector<std::optional<Result>> pending_;  // done, not yet written (waiting for an input before them)
  const std::vector<std::string> stems_;
  const std::vector<int>* faps_ = nullptr;
  std::ostream* all_ = nullptr;     // -o (one file for every input)
  std::ostream* events_ = nullptr;  // --events
  std::ostringstream mapping_;      // --out-dir's index: one line per input
  std::vector<Timeline> plotted_;
  std::size_t next_ = 0, failed_ = 0, frames_ = 0, events_count_ = 0, video_frames_ = 0, faces_tracked_ = 0, unreadable_ = 0, damaged_ = 0;
};

}  // namespace

int RunTimeline(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::positional_options_description positional;
  positional.add("inputs", -1);
  po::variables_map vm;
  if (ParseArgs(args, options, positional, vm, out,
                "usage: fapbayes timeline VIDEO.csv|FRAMES_DIR|CSV_DIR ... [-o FILE | --out-dir DIR] [--events FILE]\n"
                "                         [--neutral auto|first|first:K|mean|FILE] [--stay P] [--lag N] [--faps] [--shard k/N]\n"
                "                         [--faces one|all] [--draw OUT.avi|DIR] [--redetect N]\n\n"
                "Per-frame emotion timelines of landmark sequences: each frame is measured against the neutral face,\n"
                "classified (the six emotions and neutral), and the posteriors are smoothed over time by a hidden Markov\n"
                "model with sticky transitions. One row per frame: source, face_id, frame, time, status, fit, the filtered\n"
                "emotion and intensity, the filtered posteriors p_*, the classifier's raw_*, and with --faps the FAPs.\n"
                "Exit status: 0 all good, 1 some inputs failed (each reported on stderr), 2 usage error.")) {
    return 0;
  }
  Plan p = PlanRun(vm);
  // The models, checked before any work.
  const std::string own_path = vm["model"].as<std::string>(), mean_path = vm["mean-model"].as<std::string>();
  const TimelineClassifiers models = MakeTimelineClassifiers(p.timeline.neutral, {[&] { return ReadModel(own_path); }, own_path},
                                                             {[&] { return ReadModel(mean_path); }, mean_path}, "", ClassifierOptionsFrom(vm));
  PlanTracking(vm, p);
  std::unique_ptr<FaceLandmarker> landmarker;
  if (p.any_images) landmarker = std::make_unique<FaceLandmarker>(DetectOptionsFrom(vm));
  if (vm.count("camera")) p.inputs.push_back("camera " + std::to_string(vm["camera"].as<int>()));
  p.image_frames.resize(p.inputs.size());
  p.drawn_videos.resize(p.inputs.size());
  // Progress in frames (and frames per second), over every input.
  Progress progress(err, "timeline", "frame");
  std::mutex mutex;
  OrderedOutputs outputs(p, vm, out, err, progress, mutex);
  std::size_t frames_done = 0;
  const std::function<void(std::size_t)> add_frames = [&](std::size_t n) {
    std::lock_guard<std::mutex> lock(mutex);
    progress.Update(frames_done += n);
  };
  const std::function<void()> on_frame = [&] { add_frames(1); };
  ParallelFor(p.inputs.size(), vm["threads"].as<int>(), [&](std::size_t i) { outputs.Done(i, RunInput(p, i, vm, models, landmarker.get(), on_frame, add_frames)); });
  progress.Clear();
  return outputs.Finish();
}

}  // namespace fapbayes::cli
