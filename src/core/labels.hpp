// The labels of a sample: the six archetypal emotions, gender and intensity.
//
// One table each; every stage reads names and codes from here. Emotion names
// are the paper's (anger, disgust, fear, joy, sadness, surprise); CK+ codes
// are those of CK+'s Emotion/ files (1 anger, 2 contempt, 3 disgust, 4 fear,
// 5 happy, 6 sadness, 7 surprise). Contempt is not one of the six.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace fapbayes {

enum class Emotion { kAnger, kDisgust, kFear, kJoy, kSadness, kSurprise };
inline constexpr int kNumEmotions = 6;

struct EmotionInfo {
  Emotion emotion;
  std::string_view name;   // canonical name, as written in every output
  int ckplus_code;         // code in CK+ Emotion/*.txt files
};

// The table, in the order of the enum (index = static_cast<int>(emotion)).
const std::array<EmotionInfo, kNumEmotions>& Emotions();
std::string_view Name(Emotion e);
// Canonical names; also "happy", "happiness" (= joy) and "sad" (= sadness).
// Case-insensitive. nullopt for anything else.
std::optional<Emotion> ParseEmotion(std::string_view text);
// nullopt for codes that are not one of the six (contempt = 2, 0, ...).
std::optional<Emotion> EmotionFromCkplusCode(int code);
// "anger, disgust, fear, joy, sadness, surprise", for error messages.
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
// unambiguous) or strong (the peak frame), as in the paper's section 4.2.
enum class Intensity { kMild, kStrong, kUnknown };
inline constexpr std::array<Intensity, 2> kCellIntensities = {Intensity::kMild, Intensity::kStrong};
std::string_view Name(Intensity i);   // mild, strong, unknown
std::optional<Intensity> ParseIntensity(std::string_view text);  // mild, strong, unknown or empty

}  // namespace fapbayes
