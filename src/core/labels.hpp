// The labels of a sample: the six archetypal emotions and the neutral
// class, gender, intensity, and the reference a sample's FAPs are measured
// against.
//
// One table each; every stage reads names and codes from here. Emotion names
// are the paper's (anger, disgust, fear, joy, sadness, surprise) and
// "neutral", the class of a face without expression (intensity none; only
// models measured against the mean neutral face have it). CK+ codes are
// those of CK+'s Emotion/ files (1 anger, 2 contempt, 3 disgust, 4 fear,
// 5 happy, 6 sadness, 7 surprise). Contempt is not one of the six.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fapbayes {

enum class Emotion { kAnger, kDisgust, kFear, kJoy, kSadness, kSurprise, kNeutral };
inline constexpr int kNumEmotions = 7;     // the six and neutral
inline constexpr int kNumExpressions = 6;  // the six archetypal emotions (the first six of the enum)
inline bool IsExpression(Emotion e) { return e != Emotion::kNeutral; }

struct EmotionInfo {
  Emotion emotion;
  std::string_view name;   // canonical name, as written in every output
  int ckplus_code;         // code in CK+ Emotion/*.txt files; -1 for neutral (CK+ labels only peak frames)
};

// The table, in the order of the enum (index = static_cast<int>(emotion)).
const std::array<EmotionInfo, kNumEmotions>& Emotions();
std::string_view Name(Emotion e);
// Canonical names and the synonyms of EmotionSynonyms, case-insensitive.
// nullopt for anything else.
std::optional<Emotion> ParseEmotion(std::string_view text);
// The one table of synonyms every reader accepts: angry, disgusted,
// fearful, scared, afraid, happy, happiness, joyful, sad, surprised.
const std::vector<std::pair<std::string_view, Emotion>>& EmotionSynonyms();
// The one rule for unknown labels (emotion, gender, intensity): an empty
// field or "unknown", case-insensitive. An unknown emotion is an unlabelled sample.
bool IsUnknownLabel(std::string_view text);
// nullopt for codes that are not one of the six (contempt = 2, 0, ...).
std::optional<Emotion> EmotionFromCkplusCode(int code);
// The classes that outputs give a posterior column each: the six, and
// neutral after them when the classifier has it (outputs of six-class
// models keep their six columns).
std::vector<Emotion> PosteriorColumns(bool with_neutral);
// "anger, disgust, fear, joy, sadness, surprise, neutral", for error messages.
std::string EmotionNameList();

// Gender of a sample. A model's cells are per female, male and "mixt" (every
// sample whatever its gender); a sample of unknown gender only counts in mixt.
enum class Gender { kFemale, kMale, kUnknown };
enum class CellGender { kFemale, kMale, kMixt };
inline constexpr std::array<CellGender, 3> kCellGenders = {CellGender::kFemale, CellGender::kMale, CellGender::kMixt};

std::string_view Name(Gender g);       // female, male, unknown
std::string_view Name(CellGender g);   // female, male, mixt
// female/f, male/m, unknown or empty; case-insensitive.
std::optional<Gender> ParseGender(std::string_view text);
std::optional<CellGender> ParseCellGender(std::string_view text);  // female, male, mixt
CellGender ToCellGender(Gender g);  // unknown -> mixt

// Intensity of an expression: mild (the first frame where the emotion is
// unambiguous) or strong (the peak frame), as in the paper's section 4.2;
// none for the neutral class (its cells have intensity none and serve every
// intensity).
enum class Intensity { kMild, kStrong, kNone, kUnknown };
inline constexpr std::array<Intensity, 2> kCellIntensities = {Intensity::kMild, Intensity::kStrong};
std::string_view Name(Intensity i);   // mild, strong, none, unknown
std::optional<Intensity> ParseIntensity(std::string_view text);  // mild, strong, none, unknown or empty

// What a sample's FAPs are measured against: the same person's neutral
// frame (own-neutral, the paper's and the default) or, for a face without
// a neutral picture, the mean neutral face (mean-neutral). A model's
// statistics hold for one reference only.
enum class Reference { kOwnNeutral, kMeanNeutral };
std::string_view Name(Reference r);  // own-neutral, mean-neutral
std::optional<Reference> ParseReference(std::string_view text);

}  // namespace fapbayes
