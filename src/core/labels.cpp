#include "core/labels.hpp"

#include "core/text.hpp"

namespace fapbayes {

namespace {
bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (AsciiLower(a[i]) != AsciiLower(b[i])) return false;
  }
  return true;
}
}  // namespace

const std::array<EmotionInfo, kNumEmotions>& Emotions() {
  static const std::array<EmotionInfo, kNumEmotions> table = {{
      {Emotion::kAnger, "anger", 1},
      {Emotion::kDisgust, "disgust", 3},
      {Emotion::kFear, "fear", 4},
      {Emotion::kJoy, "joy", 5},
      {Emotion::kSadness, "sadness", 6},
      {Emotion::kSurprise, "surprise", 7},
      {Emotion::kNeutral, "neutral", -1},
  }};
  return table;
}

std::string_view Name(Emotion e) { return Emotions()[static_cast<int>(e)].name; }

const std::vector<std::pair<std::string_view, Emotion>>& EmotionSynonyms() {
  static const std::vector<std::pair<std::string_view, Emotion>> table = {
      {"angry", Emotion::kAnger},       {"disgusted", Emotion::kDisgust}, {"fearful", Emotion::kFear},   {"scared", Emotion::kFear},
      {"afraid", Emotion::kFear},       {"happy", Emotion::kJoy},         {"happiness", Emotion::kJoy}, {"joyful", Emotion::kJoy},
      {"sad", Emotion::kSadness},       {"surprised", Emotion::kSurprise},
  };
  return table;
}

bool IsUnknownLabel(std::string_view text) { return text.empty() || EqualsIgnoreCase(text, "unknown"); }

std::optional<Emotion> ParseEmotion(std::string_view text) {
  for (const auto& info : Emotions()) {
    if (EqualsIgnoreCase(text, info.name)) return info.emotion;
  }
  for (const auto& [synonym, emotion] : EmotionSynonyms()) {
    if (EqualsIgnoreCase(text, synonym)) return emotion;
  }
  return std::nullopt;
}

std::optional<Emotion> EmotionFromCkplusCode(int code) {
  for (const auto& info : Emotions()) {
    if (code >= 0 && info.ckplus_code == code) return info.emotion;
  }
  return std::nullopt;
}

std::vector<Emotion> PosteriorColumns(bool with_neutral) {
  std::vector<Emotion> out;
  for (const auto& info : Emotions()) {
    if (IsExpression(info.emotion) || with_neutral) out.push_back(info.emotion);
  }
  return out;
}

std::string EmotionNameList() {
  std::string out;
  for (const auto& info : Emotions()) {
    if (!out.empty()) out += ", ";
    out += info.name;
  }
  return out;
}

std::string_view Name(Gender g) {
  switch (g) {
    case Gender::kFemale: return "female";
    case Gender::kMale: return "male";
    case Gender::kUnknown: break;
  }
  return "unknown";
}

std::string_view Name(CellGender g) {
  switch (g) {
    case CellGender::kFemale: return "female";
    case CellGender::kMale: return "male";
    case CellGender::kMixt: break;
  }
  return "mixt";
}

std::optional<Gender> ParseGender(std::string_view text) {
  if (EqualsIgnoreCase(text, "female") || EqualsIgnoreCase(text, "f")) return Gender::kFemale;
  if (EqualsIgnoreCase(text, "male") || EqualsIgnoreCase(text, "m")) return Gender::kMale;
  if (text.empty() || EqualsIgnoreCase(text, "unknown")) return Gender::kUnknown;
  return std::nullopt;
}

std::optional<CellGender> ParseCellGender(std::string_view text) {
  for (CellGender g : kCellGenders) {
    if (EqualsIgnoreCase(text, Name(g))) return g;
  }
  return std::nullopt;
}

CellGender ToCellGender(Gender g) {
  switch (g) {
    case Gender::kFemale: return CellGender::kFemale;
    case Gender::kMale: return CellGender::kMale;
    case Gender::kUnknown: break;
  }
  return CellGender::kMixt;
}

std::string_view Name(Intensity i) {
  switch (i) {
    case Intensity::kMild: return "mild";
    case Intensity::kStrong: return "strong";
    case Intensity::kNone: return "none";
    case Intensity::kUnknown: break;
  }
  return "unknown";
}

std::optional<Intensity> ParseIntensity(std::string_view text) {
  if (EqualsIgnoreCase(text, "mild")) return Intensity::kMild;
  if (EqualsIgnoreCase(text, "strong")) return Intensity::kStrong;
  if (EqualsIgnoreCase(text, "none")) return Intensity::kNone;
  if (text.empty() || EqualsIgnoreCase(text, "unknown")) return Intensity::kUnknown;
  return std::nullopt;
}

std::string_view Name(Reference r) { return r == Reference::kMeanNeutral ? "mean-neutral" : "own-neutral"; }

std::optional<Reference> ParseReference(std::string_view text) {
  if (EqualsIgnoreCase(text, "own-neutral")) return Reference::kOwnNeutral;
  if (EqualsIgnoreCase(text, "mean-neutral")) return Reference::kMeanNeutral;
  return std::nullopt;
}

}  // namespace fapbayes
