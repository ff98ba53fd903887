// ASCII MPEG-4 FAP animation files (.fap), as Xface and Greta read and write
// them (../shared/reference/mpeg4-facts.md section 4):
//
//   # comment lines
//   2.1 <name> <fps> <frames>                   the header
//   <68 flags, 0 or 1>                          per frame: the mask line,
//   <frame number> <a value per masked FAP>     then the value line
//
// Low-level values are integers in FAPU counts; a masked FAP 1 (viseme)
// takes 4 tokens and FAP 2 (expression) 6. Lines may end in CRLF and carry
// trailing spaces.
#pragma once

#include <array>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace fapbayes {

struct FapFrame {
  long long number = 0;                 // the frame number of the value line
  std::array<bool, 68> mask{};          // index = FAP number - 1
  std::array<double, 68> values{};      // low-level values of masked FAPs (FAPs 1, 2: the first token)
  std::array<double, 4> viseme{};       // FAP 1's tokens when masked
  std::array<double, 6> expression{};   // FAP 2's tokens when masked
};

struct FapAnimation {
  std::string version = "2.1";
  std::string name = "fapbayes";
  double fps = 25;
  std::vector<FapFrame> frames;
};

// Throws InputError naming `where` and the line: a malformed header, a mask
// of the wrong length or with flags other than 0/1, too few or too many
// values, a frame number out of order, fewer or more frames than the header says.
FapAnimation ParseFapFile(const std::string& text, const std::string& where);
FapAnimation ReadFapFile(const std::string& path);
// Values are written rounded to integers (FAPU counts). The name must be a
// single token (Xface reads it with >>); spaces become '_'.
std::string FormatFapFile(const FapAnimation& animation);
// The same, streamed: `frames` frames, the i-th made by frame(i) when it is
// written (an animation of millions of frames is never held).
void WriteFapFile(std::ostream& out, const std::string& version, const std::string& name, double fps, std::size_t frames,
                  const std::function<FapFrame(std::size_t)>& frame);

}  // namespace fapbayes
