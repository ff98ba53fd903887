#include <gtest/gtest.h>

#include "core/labels.hpp"

namespace fapbayes {

TEST(Labels, EmotionNamesAndCkplusCodes) {
  EXPECT_EQ(Name(Emotion::kJoy), "joy");
  EXPECT_EQ(ParseEmotion("Happy"), Emotion::kJoy);
  EXPECT_EQ(ParseEmotion("SURPRISE"), Emotion::kSurprise);
  EXPECT_FALSE(ParseEmotion("contempt").has_value());
  EXPECT_EQ(EmotionFromCkplusCode(1), Emotion::kAnger);
  EXPECT_EQ(EmotionFromCkplusCode(3), Emotion::kDisgust);
  EXPECT_EQ(EmotionFromCkplusCode(5), Emotion::kJoy);
  EXPECT_EQ(EmotionFromCkplusCode(7), Emotion::kSurprise);
  EXPECT_FALSE(EmotionFromCkplusCode(2).has_value());
  EXPECT_FALSE(EmotionFromCkplusCode(8).has_value());
}

TEST(Labels, GenderAndIntensity) {
  EXPECT_EQ(ParseGender(""), Gender::kUnknown);
  EXPECT_EQ(ParseGender("F"), Gender::kFemale);
  EXPECT_FALSE(ParseGender("x").has_value());
  EXPECT_EQ(ToCellGender(Gender::kUnknown), CellGender::kMixt);
  EXPECT_EQ(ParseIntensity("Strong"), Intensity::kStrong);
  EXPECT_FALSE(ParseIntensity("medium").has_value());
}

}  // namespace fapbayes
