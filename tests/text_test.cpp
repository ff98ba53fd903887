#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "measure/fap_source.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

// Every line of `text` through a LineReader: the lines, or "error N: message".
std::vector<std::string> ReadLines(const std::string& text) {
  std::istringstream in(text);
  LineReader reader(in, "t.csv");
  std::vector<std::string> out;
  while (true) {
    try {
      std::string_view line;
      if (!reader.Next(line)) break;
      out.emplace_back(line);
    } catch (const InputError& e) {
      out.push_back("error " + std::to_string(e.line()) + ": " + e.message());
    }
  }
  return out;
}

// `parse` reads `text` as std::from_chars does: the same end, the same
// error, the same bits.
void ExpectAsFromChars(const char* (*parse)(const char*, const char*, double&, std::errc&), const std::string& text) {
  const char* const b = text.data();
  const char* const e = b + text.size();
  double want = 12345, got = 12345;
  const auto [want_end, want_ec] = std::from_chars(b, e, want);
  std::errc got_ec{};
  const char* const got_end = parse(b, e, got, got_ec);
  ASSERT_EQ(got_end - b, want_end - b) << '"' << text << '"';
  ASSERT_EQ(got_ec, want_ec) << '"' << text << '"';
  if (want_ec == std::errc()) {
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << '"' << text << "\": " << got << " against " << want;
  }
}

// The fast path of FromCharsDouble against std::from_chars itself (the
// specification: the same bits, the same end, the same error) on numbers
// as data files write them, on the fast path's edges (2^53, 10^22, 19 and
// 20 digits) and on what is no number at all.
TEST(FromCharsDouble, EqualsStdFromCharsBitForBit) {
  std::vector<std::string> cases = {"0", "-0", "0.0", "-0.000", "5.", ".5", "-.5", ".", "-", "", "e5", "1e", "1e+", "1e-", "1E5", "1e22", "1e23", "1e-22",
                                    "1e-23", "9007199254740992", "9007199254740993", "9007199254740992e3", "12345678901234567890", "1234567890123456789",
                                    "0.1234567890123456789", "00000000000000000000000001.5", "1.5x", "1.2.3", "inf", "-inf", "nan", "0x1p3", "1e0000000000005",
                                    "1e99999", "1e-99999", "123.456e-7", "4.9406564584124654e-324", "1.7976931348623157e308", "2.2250738585072014e-308",
                                    "0.30000000000000004", "1e+0", "3.14159,2", "7 ", "-12.5e-3"};
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> len(0, 21), digit(0, 9), coin(0, 3), exp_len(0, 3);
  for (int k = 0; k < 200000; ++k) {
    std::string t;
    if (coin(rng) == 0) t += '-';
    for (int i = len(rng); i > 0; --i) t += static_cast<char>('0' + digit(rng));
    if (coin(rng) != 0) {
      t += '.';
      for (int i = len(rng); i > 0; --i) t += static_cast<char>('0' + digit(rng));
    }
    if (coin(rng) == 0) {
      t += coin(rng) ? 'e' : 'E';
      if (coin(rng) == 0) t += coin(rng) ? '-' : '+';
      for (int i = exp_len(rng); i > 0; --i) t += static_cast<char>('0' + digit(rng));
    }
    if (coin(rng) == 0) t += ", 1.5";
    cases.push_back(t);
  }
  int fast_or_not = 0;
  for (const std::string& t : cases) {
    const char* const e = t.data() + t.size();
    double want = 12345;
    const auto [want_end, want_ec] = std::from_chars(t.data(), e, want);
    ASSERT_NO_FATAL_FAILURE(ExpectAsFromChars(FromCharsDouble, t));
    fast_or_not += want_ec == std::errc();
    // ParseDouble (whole tokens; long ones go straight to fast_float): the number when from_chars reads all of it, finite; else an error.
    const bool whole = want_ec == std::errc() && want_end == e && !t.empty() && std::isfinite(want);
    try {
      const double v = ParseDouble(t, {"t.csv", 1});
      ASSERT_TRUE(whole) << '"' << t << "\" parsed as " << v;
      ASSERT_EQ(std::memcmp(&v, &want, sizeof v), 0) << '"' << t << '"';
    } catch (const InputError&) {
      ASSERT_FALSE(whole) << '"' << t << "\" refused";
    }
  }
  EXPECT_GT(fast_or_not, 100000);
}

// FromCharsDouble against std::from_chars on numbers inside a long line
// (what follows a number must not change it): long numbers (15-17
// significant digits, 1-3 before the point), random digit strings, and
// edges (8 and 9 digits before the point, 19 and 20 in all, 2^53,
// exponents, a second point, the end of the line right after the number).
TEST(FromCharsDouble, LongNumbersInLinesEqualStdFromChars) {
  std::vector<std::string> cases = {"-120.75240348082758", "47.899931645594634", "0.0", "-0.0", "12345678.5", "123456789.5", "1.234567890123456789",
                                    "1.2345678901234567890", "9007199254740992.0", "9007199254740993.0", "0.9007199254740993", "1.5e3", "1.5E-3",
                                    "1.2.3", "1.", ".5", "-", "-.5", "00000000.1", "1.000000000000000000", "99999999.99999999999", "5.x"};
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> len(0, 21), digit(0, 9), coin(0, 3), integer(1, 3), sig(15, 17);
  for (int k = 0; k < 100000; ++k) {
    std::string t = coin(rng) == 0 ? "-" : "";
    const int a = integer(rng), b = sig(rng) - a;
    for (int i = 0; i < a; ++i) t += static_cast<char>('0' + (i == 0 ? 1 + digit(rng) % 9 : digit(rng)));
    t += '.';
    for (int i = 0; i < b; ++i) t += static_cast<char>('0' + digit(rng));
    cases.push_back(t);
  }
  for (int k = 0; k < 100000; ++k) {
    std::string t = coin(rng) == 0 ? "-" : "";
    for (int i = len(rng); i > 0; --i) t += static_cast<char>('0' + digit(rng));
    if (coin(rng) != 0) t += '.';
    for (int i = len(rng); i > 0; --i) t += static_cast<char>('0' + digit(rng));
    if (coin(rng) == 0) t += "e-5";
    cases.push_back(t);
  }
  for (const std::string& t : cases) {
    for (const std::string& after : {std::string(",-1.5,2.25,3.125,4.0625,5.03125,6,7,8"), std::string(40, ' ') + "x", std::string()}) {
      ASSERT_NO_FATAL_FAILURE(ExpectAsFromChars(FromCharsDouble, t + after));
    }
  }
}

// AppendGeneral against printf's "%.*g" (the specification it names), on
// posteriors as classify writes them (1e-300..1), numbers of every size,
// the rounding edges (x.5 at the last digit, 9.99..95, powers of ten) and
// what the short path leaves to std::to_chars (0, -0, inf, nan, subnormals).
TEST(AppendGeneral, EqualsPrintfG) {
  std::vector<double> cases = {0.0, -0.0, 1.0, -1.0, 0.5, 0.25, 0.125, 1e-5, 1e-4, 9.9999949999999e-5, 9.99995e-5, 0.000099999951, 1e5, 99999.95,
                               999999.5, 1e15, 1e16, 1e21, 1e22, 1e23, 1e-300, 1e-280, 1e280, 1e300, 5e-324, 2.2250738585072014e-308,
                               1.7976931348623157e308, 123456.5, 1234565, 0.1234565, 2.5, 3.5, 0.15, 0.35, 1.45, 1.55,
                               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), std::nan("")};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log10_value(-320, 309), unit(0, 1);
  std::uniform_int_distribution<int> bits_digits(1, 9), sign(0, 1);
  for (int k = 0; k < 100000; ++k) cases.push_back((sign(rng) ? -1 : 1) * std::pow(10.0, log10_value(rng)));
  for (int k = 0; k < 100000; ++k) cases.push_back(std::exp(-700 * unit(rng) * unit(rng)));  // posteriors
  for (int k = 0; k < 30000; ++k) {  // decimals at a midpoint of some precision: d.ddd5 x 10^e
    const int n = bits_digits(rng);
    const double mantissa = std::floor(unit(rng) * std::pow(10.0, n)) * 10 + 5;
    cases.push_back(mantissa * std::pow(10.0, std::floor(log10_value(rng) / 10)));
  }
  for (double v : cases) {
    for (int precision = 1; precision <= 17; ++precision) {
      char want[64];
      std::snprintf(want, sizeof want, "%.*g", precision, v);
      std::string got;
      AppendGeneral(got, v, precision);
      std::string expected = want;
      if (std::isnan(v)) expected = std::signbit(v) ? "-nan" : "nan";  // printf's nan is to_chars' nan
      ASSERT_EQ(got, expected) << "precision " << precision << ", value " << std::hexfloat << v;
    }
  }
  std::string two;
  AppendGeneral(two, 0.25, 6);
  AppendGeneral(two, 1e-7, 3);
  EXPECT_EQ(two, "0.251e-07");  // appended, not replaced
}

TEST(LineReader, LinesAcrossChunksAreWholeAndNumbered) {
  // Lines of random lengths (0 to 3 chunks long), some with CRLF, the last
  // without a newline: what comes out is what went in, in order.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::size_t> length(0, 3 * LineReader::kChunkBytes), small(0, 40);
  std::vector<std::string> lines;
  std::string text;
  for (int k = 0; k < 120; ++k) {
    const std::size_t n = k % 3 == 0 ? length(rng) : small(rng);
    std::string line(n, 'a');
    for (std::size_t i = 0; i < n; ++i) line[i] = static_cast<char>('a' + (i * 7 + static_cast<std::size_t>(k)) % 26);
    lines.push_back(line);
    text += line + (k % 5 == 1 ? "\r\n" : "\n");
  }
  text += "last";
  lines.push_back("last");
  EXPECT_EQ(ReadLines(text), lines);
  EXPECT_EQ(ReadLines(""), std::vector<std::string>{});
  EXPECT_EQ(ReadLines("\n\n"), (std::vector<std::string>{"", ""}));
  EXPECT_EQ(ReadLines("a\r\nb\r"), (std::vector<std::string>{"a", "b"}));
}

TEST(LineReader, LongLinesAndNulBytesAreErrorsNamingTheLineAndReadingGoesOn) {
  const std::string huge(LineReader::kMaxLineBytes + 10, 'x');
  const std::string exact(LineReader::kMaxLineBytes, 'y');
  const auto got = ReadLines("one\n" + huge + "\nthree\nfo" + std::string(1, '\0') + "ur\n" + exact + "\nsix\n");
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(got[0], "one");
  EXPECT_EQ(got[1], "error 2: line longer than 1 MiB");
  EXPECT_EQ(got[2], "three");
  EXPECT_EQ(got[3], "error 4: expected text, found binary data (a NUL byte)");
  EXPECT_EQ(got[4], exact);  // exactly the limit is allowed
  EXPECT_EQ(got[5], "six");
  // A NUL in a line that spans chunks, and a long last line without a newline.
  const std::string spanning = std::string(LineReader::kChunkBytes - 3, 'z') + std::string(1, '\0') + "zzzzzz";
  EXPECT_EQ(ReadLines("a\n" + spanning + "\nb\n" + huge),
            (std::vector<std::string>{"a", "error 2: expected text, found binary data (a NUL byte)", "b", "error 4: line longer than 1 MiB"}));
}

TEST(Csv, FieldsReuseTheirStringsAndMatchTheAllocatingSplit) {
  std::vector<std::string> fields;
  SplitCsvLine("a long enough field to leave SSO,b,\"c, d\",  e  ", {"x", 1}, fields);
  EXPECT_EQ(fields, (std::vector<std::string>{"a long enough field to leave SSO", "b", "c, d", "e"}));
  SplitCsvLine("1,,\"q\"\"q\"", {"x", 2}, fields);
  EXPECT_EQ(fields, (std::vector<std::string>{"1", "", "q\"q"}));
  EXPECT_EQ(fields, SplitCsvLine("1,,\"q\"\"q\"", {"x", 2}));
  EXPECT_THROW(SplitCsvLine("\"open", {"x", 3}, fields), InputError);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// A FAP table read in parallel blocks gives the rows and the errors of a
// one-by-one read, in the table's order, with their line numbers, across
// block boundaries (blocks of 2,048 lines, a ring of 8: 20,000 lines go
// round it), with 1 and 2 threads.
// Plain lines take the one-pass parser, odd ones the general splitter: the
// values typed here either way (spaces, a leading +, empty cells as NaN,
// CRLF, 17 digits, quotes), and the same errors for what is no number.
TEST(FapTableSource, EveryFormOfALineGivesTheTypedValues) {
  test::TempDir dir;
  const std::string header = "id,subject,emotion,intensity,gender,reference,f3_open_jaw,f31_raise_l_i_eyebrow,f32_raise_r_i_eyebrow\n";
  test::WriteText(dir / "t.csv", header +
                                     "a,s,joy,strong,female,own-neutral,1.5,\"-2\",3e2\n"
                                     "b,s,Happy,mild,male,mean-neutral, +1.25 ,\t-0.5 ,\r\n"
                                     "c,s,,unknown,unknown,own-neutral,,-120.75240348082758,73.60635961778792\n"
                                     "\"d\",s,anger,strong,female,own-neutral,7,8,\"9\"\n"
                                     "e,s,joy,strong,female,own-neutral,+-5,1,2\n"
                                     "f,s,joy,strong,female,own-neutral,1,2\n"
                                     "g,s,joy,strong,female,own-neutral,1,2,inf\n"
                                     "h,s,bored,strong,female,own-neutral,1,2,3\n"
                                     "i,s,joy,strong,female,own-neutral,1,2,3,4\n");
  std::vector<FapRow> rows;
  std::vector<std::string> errors;
  BatchOptions o;
  o.on_error = [&](const InputError& e) { errors.push_back(e.what()); };
  FapSource::Open(dir / "t.csv", MeasureOptions{})->ForEach(o, [&](const FapRow& r) { rows.push_back(r); });
  std::string ids;
  for (const FapRow& r : rows) ids += r.id + " ";
  ASSERT_EQ(rows.size(), 4u) << ids;
  const auto values = [](const FapRow& r) { return std::vector<double>(r.values.data(), r.values.data() + r.values.size()); };
  EXPECT_EQ(values(rows[0]), (std::vector<double>{1.5, -2, 300}));
  EXPECT_EQ(rows[0].emotion, Emotion::kJoy);
  EXPECT_EQ(rows[1].values[0], 1.25);
  EXPECT_EQ(rows[1].values[1], -0.5);
  EXPECT_TRUE(std::isnan(rows[1].values[2]));
  EXPECT_EQ(rows[1].emotion, Emotion::kJoy);  // happy: joy's synonym
  EXPECT_EQ(rows[1].reference, Reference::kMeanNeutral);
  EXPECT_EQ(rows[1].gender, Gender::kMale);
  EXPECT_FALSE(rows[2].emotion.has_value());
  EXPECT_TRUE(std::isnan(rows[2].values[0]));
  EXPECT_EQ(rows[2].values[1], -120.75240348082758);
  EXPECT_EQ(rows[2].values[2], 73.60635961778792);
  EXPECT_EQ(rows[3].id, "d");
  EXPECT_EQ(values(rows[3]), (std::vector<double>{7, 8, 9}));
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_NE(errors[0].find(":6: expected a value of f3_open_jaw, found \"+-5\""), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find(":7: expected 9 fields as in the header, found 8"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find(":8: expected a value of f32_raise_r_i_eyebrow (a finite number), found \"inf\""), std::string::npos) << errors[2];
  EXPECT_NE(errors[3].find(":9: expected an emotion"), std::string::npos) << errors[3];
  EXPECT_NE(errors[4].find(":10: expected 9 fields as in the header, found 10"), std::string::npos) << errors[4];
}

TEST(FapTableSource, ParallelBlocksKeepRowsErrorsAndLineNumbersInOrder) {
  test::TempDir dir;
  std::string text = "id,subject,emotion,intensity,gender,f3_open_jaw,f31_raise_l_i_eyebrow\n";
  const std::set<int> bad = {5, 8192, 8193, 8194, 16386, 19999};  // data row numbers (file line = row + 1)
  for (int r = 1; r <= 20000; ++r) {
    if (r == 8193) {
      text += "long," + std::string(LineReader::kMaxLineBytes + 10, 'x') + "\n";  // too long for the line reader
    } else if (bad.count(r)) {
      text += "r" + std::to_string(r) + ",s,joy,strong,female,1,not-a-number\n";
    } else if (r == 12000) {
      text += "\n";  // a blank line is no row
    } else {
      text += "\"r" + std::to_string(r) + "\",s" + std::to_string(r % 7) + ",joy,strong,female," + std::to_string(r) + ",-0.5\n";
    }
  }
  test::WriteText(dir / "t.csv", text);
  const auto events = [&](int threads) {
    std::vector<std::string> out;
    BatchOptions o;
    o.threads = threads;
    o.on_error = [&](const InputError& e) { out.push_back(std::string("error ") + e.what()); };
    const auto source = FapSource::Open(dir / "t.csv", MeasureOptions{});
    const BatchSummary s = source->ForEach(o, [&](const FapRow& row) {
      if (row.values[0] != std::stod(row.id.substr(1))) out.push_back("wrong value in " + row.id);
      out.push_back(row.id);
    });
    out.push_back("processed " + std::to_string(s.processed) + " failed " + std::to_string(s.failed));
    return out;
  };
  const auto one = events(1), two = events(2);
  EXPECT_EQ(one, two);
  ASSERT_EQ(one.back(), "processed 19993 failed 6");
  EXPECT_EQ(one[4].rfind("error " + (dir / "t.csv") + ":6: expected a value of f31_raise_l_i_eyebrow, found \"not-a-number\"", 0), 0u) << one[4];
  std::vector<std::string> errors;
  for (const auto& e : one) {
    if (e.rfind("error ", 0) == 0) errors.push_back(e);
  }
  ASSERT_EQ(errors.size(), 6u);
  EXPECT_NE(errors[1].find(":8193: "), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find(":8194: "), std::string::npos) << errors[2];  // the long line
  EXPECT_NE(errors[3].find(":8195: "), std::string::npos) << errors[3];
  EXPECT_NE(errors[5].find(":20000: "), std::string::npos) << errors[5];
  EXPECT_EQ(std::count(one.begin(), one.end(), "r12000"), 0);
  std::vector<std::string> ids, expected;
  for (const auto& e : one) {
    if (e[0] == 'r') ids.push_back(e);
  }
  for (int r = 1; r <= 20000; ++r) {
    if (!bad.count(r) && r != 12000) expected.push_back("r" + std::to_string(r));
  }
  EXPECT_EQ(ids, expected) << "every good row once, in the table's order";
  const auto after = std::find(one.begin(), one.end(), "r8191") + 1;  // then the errors of rows 8192-8194, then r8195
  ASSERT_LT(after + 3, one.end());
  EXPECT_EQ(after[0].rfind("error ", 0), 0u);
  EXPECT_EQ(after[3], "r8195");
  // Strict: the first bad row stops the batch with its error.
  BatchOptions strict;
  strict.strict = true;
  strict.threads = 2;
  std::size_t seen = 0;
  test::ExpectInputError([&] { FapSource::Open(dir / "t.csv", MeasureOptions{})->ForEach(strict, [&](const FapRow&) { ++seen; }); }, {":6: "});
  EXPECT_EQ(seen, 4u);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// Outputs through links: the standard streams' names write to the streams
// (a rename over /dev/stdout would replace the link with a file), and a
// link elsewhere keeps being a link to the replaced file.
TEST(AtomicOutputLinks, DevStdoutIsStandardOutputAndOtherLinksAreKept) {
  std::ostringstream standard;
  {
    AtomicOutput out("/dev/stdout", &standard);
    out.stream() << "to standard output\n";
    out.Commit();
  }
  EXPECT_EQ(standard.str(), "to standard output\n");
  EXPECT_TRUE(std::filesystem::is_symlink("/dev/stdout"));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fapbayes_links_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "real");
  const auto target = dir / "real" / "file.csv", link = dir / "link.csv";
  { std::ofstream(target) << "old\n"; }
  std::filesystem::create_symlink(target, link);
  WriteFileAtomically(link.string(), "new\n");
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  std::ifstream in(target);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "new");
  std::filesystem::remove_all(dir);
}


// One escaping for every writer (issue 29): what CsvField writes, the reader
// gives back, blanks at either end and a carriage return included (the
// reader trims unquoted fields; a bare \r would end the line).
TEST(CsvEscaping, EveryFieldReadsBackAsItWasWritten) {
  const std::vector<std::string> fields = {"plain", " leading", "trailing ", "\ttab", "a\rb", "a,b", "say \"hi\"", "", " ", "x\"", "\"", "c:\\path"};
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) line += (k ? "," : "") + CsvField(fields[k]);
  EXPECT_EQ(SplitCsvLine(line, {"t.csv", 1}), fields) << line;
  // Fields that need nothing are written as they are.
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("clip 01.avi"), "clip 01.avi");
}

// Temporary names are unique across threads (a copy of the helper without
// its atomic counter raced under --threads).
TEST(TemporaryNames, ManyThreadsNeverGetTheSameName) {
  constexpr int kThreads = 8, kEach = 2000;
  std::vector<std::vector<std::string>> names(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&names, t] {
      for (int k = 0; k < kEach; ++k) names[static_cast<std::size_t>(t)].push_back(TemporaryPathBeside("/tmp/out/clip.avi", t % 2 == 0));
    });
  }
  for (auto& th : threads) th.join();
  std::set<std::string> all;
  for (const auto& v : names) all.insert(v.begin(), v.end());
  EXPECT_EQ(all.size(), static_cast<std::size_t>(kThreads * kEach));
  const std::string kept = TemporaryPathBeside("/tmp/out/clip.avi", true);
  EXPECT_EQ(kept.substr(0, 14), "/tmp/out/.clip");
  EXPECT_EQ(kept.substr(kept.size() - 4), ".avi");
}

}  // namespace
}  // namespace fapbayes
