// The CLIP pieces on cases with known answers: text cleaning and pre-tokens, token ids, the
// bicubic resample's invariants, normalisation and the cosine score. Parity with the reference
// implementation is in test_tokenizer_parity.py and test_preprocess_parity.py.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/clip/clip_model.h"
#include "engine/clip/clip_preprocess.h"
#include "engine/clip/clip_score.h"
#include "engine/clip/clip_text.h"
#include "engine/clip/clip_tokenizer.h"

namespace atlas {
namespace {

TEST(ClipText, CleansAsTheReference) {
  EXPECT_EQ(clean_prompt("  A  Giraffe\t\tON one LEG  "), "a giraffe on one leg");
  EXPECT_EQ(clean_prompt("fish &amp;amp; chips"), "fish & chips");  // references resolved twice
  EXPECT_EQ(clean_prompt("\xEF\xAC\x81sh"), "fish");                // the fi ligature
  EXPECT_EQ(clean_prompt("\xE2\x80\x98it\xE2\x80\x99s\xE2\x80\x9C"), "'it's\"");
  EXPECT_EQ(clean_prompt("e\xCC\x81"), "\xC3\xA9");  // NFC: e + acute -> é
  EXPECT_EQ(clean_prompt("\xEF\xBC\xA1\xE3\x80\x80"
                         "B"),
            "a b");                                      // full-width A, ideographic space
  EXPECT_EQ(clean_prompt("\x1B[31mred\x1B[0m"), "red");  // terminal escapes
  EXPECT_EQ(clean_prompt("ΟΔΟΣ"), "οδος");               // final sigma
}

TEST(ClipText, RejectsTextThatIsNotUtf8) {
  EXPECT_THROW(clean_prompt("ab\xFF"), std::invalid_argument);
  EXPECT_THROW(clean_prompt("\xC3"), std::invalid_argument);
}

TEST(ClipText, PreTokensFollowClipsPattern) {
  const std::vector<std::string> expected{"it", "'s", "4", "2", "cats", "!!", "<|endoftext|>", "x", "'ll"};
  EXPECT_EQ(pre_tokenize("it's 42 cats!! <|endoftext|>x'll"), expected);
  EXPECT_EQ(pre_tokenize("caf\xC3\xA9\xE2\x98\x95"), (std::vector<std::string>{"caf\xC3\xA9", "\xE2\x98\x95"}));
}

class ClipTokens : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(default_clip_vocabulary_path()))
      GTEST_SKIP() << "no CLIP vocabulary at " << default_clip_vocabulary_path() << " (run scripts/setup.sh)";
  }
};

TEST_F(ClipTokens, KnownPromptGivesClipsIds) {
  const ClipTokenizer t;
  const std::vector<int64_t> ids = t.tokenize("a photo of a cat");
  ASSERT_EQ(ids.size(), 77u);
  const std::vector<int64_t> head{49406, 320, 1125, 539, 320, 2368, 49407, 0};
  EXPECT_EQ(std::vector<int64_t>(ids.begin(), ids.begin() + 8), head);
  EXPECT_EQ(t.tokenize("<|startoftext|>")[1], ClipTokenizer::kStart);
}

TEST_F(ClipTokens, LongPromptsKeepTheEndToken) {
  const ClipTokenizer t;
  std::string text;
  for (int i = 0; i < 100; ++i) text += "cat ";
  const std::vector<int64_t> ids = t.tokenize(text);
  ASSERT_EQ(ids.size(), 77u);
  EXPECT_EQ(ids.front(), ClipTokenizer::kStart);
  EXPECT_EQ(ids.back(), ClipTokenizer::kEnd);
  for (size_t i = 1; i + 1 < ids.size(); ++i) EXPECT_NE(ids[i], 0);
}

TEST(ClipVocabularyFile, MissingFileIsNamed) {
  try {
    ClipVocabulary::load("/nonexistent/vocab.txt.gz");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/vocab.txt.gz"), std::string::npos);
  }
}

Image8 constant(int w, int h, uint8_t v) { return {w, h, std::vector<uint8_t>(size_t(w) * h * 3, v)}; }

TEST(ClipResize, KeepsConstantsAndIdentity) {
  const Image8 grey = constant(37, 23, 173);
  for (auto [w, h] : {std::pair{10, 7}, std::pair{80, 51}, std::pair{37, 5}}) {
    const Image8 r = resize_bicubic(grey, w, h);
    ASSERT_EQ(r.width, w);
    ASSERT_EQ(r.height, h);
    for (uint8_t v : r.rgb) ASSERT_EQ(v, 173);  // normalised weights reproduce a constant
  }
  Image8 noise = constant(9, 4, 0);
  for (size_t i = 0; i < noise.rgb.size(); ++i) noise.rgb[i] = uint8_t((i * 97) % 251);
  EXPECT_EQ(resize_bicubic(noise, 9, 4).rgb, noise.rgb);
}

TEST(ClipResize, ShrinkingAveragesAndStaysInRange) {
  Image8 stripes = constant(64, 8, 0);  // alternating black and white columns
  for (int y = 0; y < 8; ++y)
    for (int x = 1; x < 64; x += 2)
      for (int c = 0; c < 3; ++c) stripes.rgb[(size_t(y) * 64 + x) * 3 + c] = 255;
  const Image8 r = resize_bicubic(stripes, 8, 8);  // the widened kernel covers 8 columns per tap
  for (int x = 1; x < 7; ++x) EXPECT_NEAR(r.rgb[size_t(3 * x)], 127.5, 1.0) << x;
}

TEST(ClipPreprocess, NormalisesWithClipsMeanAndStd) {
  const int side = 16;
  std::vector<float> out(size_t(3) * side * side);
  clip_preprocess(constant(40, 20, 128), side, out.data());
  for (int c = 0; c < 3; ++c)
    for (int p = 0; p < side * side; ++p)
      ASSERT_NEAR(out[size_t(c) * side * side + p], (128.f / 255.f - kClipMean[size_t(c)]) / kClipStd[size_t(c)], 1e-6);
  EXPECT_EQ(resized_size(40, 20, 16), (std::array<int, 2>{32, 16}));
  EXPECT_EQ(resized_size(450, 655, 224), (std::array<int, 2>{224, 326}));
}

TEST(ClipScore, IsHundredTimesTheCosine) {
  EXPECT_NEAR(clip_cosine_score({1, 2, 3}, {2, 4, 6}), 100.0, 1e-12);
  EXPECT_NEAR(clip_cosine_score({1, 0}, {0, 5}), 0.0, 1e-12);
  EXPECT_NEAR(clip_cosine_score({1, 1}, {-3, -3}), -100.0, 1e-12);
  EXPECT_NEAR(clip_cosine_score({1, 0}, {1, 1}), 100.0 / std::sqrt(2.0), 1e-12);
  EXPECT_THROW(clip_cosine_score({1}, {1, 2}), std::invalid_argument);
}

TEST(ClipModelFiles, AMissingModelIsNamed) {
  if (!clip_runtime_built()) GTEST_SKIP() << "this build has no ONNX Runtime";
  try {
    ClipModel m({"/nonexistent/clip.onnx", "", ""}, {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/clip.onnx"), std::string::npos);
  }
  EXPECT_THROW(ClipModel({"", "/a.onnx", ""}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
