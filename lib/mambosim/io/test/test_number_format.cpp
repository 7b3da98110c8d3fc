// FormatShortest writes every double exactly as fmt::format("{}", v) does (docs/design.md §8's shortest
// round-trip form of the CSV outputs), and the text parses back to the same double.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <mambosim/io/number_format.h>

namespace mambosim {
namespace {

double FromBits(uint64_t bits) {
  double v = 0.0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

uint64_t Bits(double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

std::string Shortest(double v) {
  char buf[kFormatShortestBufferSize];
  return std::string(buf, FormatShortest(buf, v));
}

// Compares many values, reporting only the first few mismatches (a broken branch would otherwise
// print millions of lines).
class LikeFmt {
 public:
  void Check(double v) {
    ++checked_;
    const std::string ours = Shortest(v);
    const std::string expected = fmt::format("{}", v);
    if (ours != expected && ++failures_ <= 10) {
      ADD_FAILURE() << "bits 0x" << std::hex << Bits(v) << ": FormatShortest '" << ours << "', fmt '" << expected
                    << "'";
    }
  }
  // v and its neighbours up to `ulps` steps either way.
  void CheckAround(double v, int ulps) {
    Check(v);
    double up = v, down = v;
    for (int i = 0; i < ulps; ++i) {
      up = std::nextafter(up, std::numeric_limits<double>::infinity());
      down = std::nextafter(down, -std::numeric_limits<double>::infinity());
      Check(up);
      Check(down);
    }
  }
  ~LikeFmt() { EXPECT_EQ(failures_, 0) << "of " << checked_ << " values"; }

 private:
  long checked_ = 0;
  long failures_ = 0;
};

// strtod of the text gives back the same bits (NaN: the text is "nan" or "-nan").
void ExpectRoundTrip(double v) {
  const std::string s = Shortest(v);
  if (std::isnan(v)) {
    EXPECT_EQ(s, std::signbit(v) ? "-nan" : "nan");
    return;
  }
  char* end = nullptr;
  const double back = std::strtod(s.c_str(), &end);
  EXPECT_EQ(end, s.c_str() + s.size()) << s;
  EXPECT_EQ(Bits(back), Bits(v)) << s;
}

double Pow10(int k) { return std::strtod(("1e" + std::to_string(k)).c_str(), nullptr); }

TEST(FormatShortest, ZerosInfinitiesAndNans) {
  EXPECT_EQ(Shortest(0.0), "0");
  EXPECT_EQ(Shortest(-0.0), "-0");
  EXPECT_EQ(Shortest(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(Shortest(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(Shortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(Shortest(-std::numeric_limits<double>::quiet_NaN()), "-nan");
  LikeFmt like;
  for (double v : {0.0, -0.0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    like.Check(v);
  }
  // Quiet and signalling NaNs with assorted payloads, both signs.
  for (uint64_t payload :
       {uint64_t{1}, uint64_t{2}, uint64_t{0x8000000000000}, uint64_t{0xFFFFFFFFFFFFF}, uint64_t{0x123456789}}) {
    like.Check(FromBits(0x7FF0000000000000u | payload));
    like.Check(FromBits(0xFFF0000000000000u | payload));
  }
}

TEST(FormatShortest, Extremes) {
  EXPECT_EQ(Shortest(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(Shortest(DBL_MAX), "1.7976931348623157e+308");
  EXPECT_EQ(Shortest(DBL_MIN), "2.2250738585072014e-308");
  LikeFmt like;
  for (double v : {std::numeric_limits<double>::denorm_min(), FromBits(0x000FFFFFFFFFFFFFu), DBL_MIN, DBL_MAX,
                   DBL_EPSILON, 1.0, 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0, 3.141592653589793, 2.718281828459045}) {
    like.CheckAround(v, 4);
    like.CheckAround(-v, 1);
  }
  // Every subnormal significand below 2^12 and the top of the subnormal range.
  for (uint64_t f = 1; f < 4096; ++f) {
    like.Check(FromBits(f));
    like.Check(FromBits(0x0010000000000000u - f));
  }
}

TEST(FormatShortest, PowersOfTenAndNeighbours) {
  LikeFmt like;
  for (int k = -323; k <= 308; ++k) like.CheckAround(Pow10(k), 3);
}

// Significand 2^52 exactly takes Dragonbox's shorter-interval path.
TEST(FormatShortest, PowersOfTwoAndNeighbours) {
  LikeFmt like;
  for (int e = -1074; e <= 1023; ++e) like.CheckAround(std::ldexp(1.0, e), 2);
}

// Each binary exponent uses one entry of the powers-of-ten table: all of them, with a spread of
// significands (first, last and random), so every entry is exercised.
TEST(FormatShortest, EveryBinaryExponent) {
  LikeFmt like;
  std::mt19937_64 rng(7);
  for (uint64_t biased = 0; biased <= 2046; ++biased) {
    for (uint64_t f : {uint64_t{0}, uint64_t{1}, uint64_t{2}, uint64_t{0xFFFFFFFFFFFFF}, uint64_t{0x8000000000000}}) {
      like.Check(FromBits(biased << 52 | f));
    }
    for (int i = 0; i < 64; ++i) like.Check(FromBits(biased << 52 | (rng() & 0xFFFFFFFFFFFFFu)));
  }
}

TEST(FormatShortest, Integers) {
  EXPECT_EQ(Shortest(1.0), "1");
  EXPECT_EQ(Shortest(-1809.0), "-1809");
  EXPECT_EQ(Shortest(100000.0), "100000");
  LikeFmt like;
  for (int i = 0; i <= 300000; ++i) like.Check(i);
  // Up to and beyond 2^53, where consecutive doubles are 2 apart.
  const double two53 = 9007199254740992.0;
  for (int i = -2000; i <= 2000; ++i) like.Check(two53 + i);
  for (int e = 0; e <= 63; ++e) like.CheckAround(std::ldexp(1.0, e) - 1.0, 1);
  // Around 10^15, 10^16, 10^17: the end of fixed notation is 10^16.
  for (int k = 14; k <= 18; ++k) {
    for (int i = -1000; i <= 1000; ++i) like.Check(Pow10(k) + i);
    like.CheckAround(Pow10(k), 50);
  }
}

// fmt uses fixed notation when the exponent x of the first digit is in [−4, 16).
TEST(FormatShortest, FixedExponentSwitch) {
  EXPECT_EQ(Shortest(1e-5), "1e-05");
  EXPECT_EQ(Shortest(1.5e-5), "1.5e-05");
  EXPECT_EQ(Shortest(9.999999999999999e-5), "9.999999999999999e-05");
  EXPECT_EQ(Shortest(1e-4), "0.0001");
  EXPECT_EQ(Shortest(-0.00012345678901234567), "-0.00012345678901234567");
  EXPECT_EQ(Shortest(1e15), "1000000000000000");
  EXPECT_EQ(Shortest(9999999999999998.0), "9999999999999998");
  EXPECT_EQ(Shortest(1e16), "1e+16");
  EXPECT_EQ(Shortest(1.2345678901234568e16), "1.2345678901234568e+16");
  EXPECT_EQ(Shortest(1234567890123456.8), "1234567890123456.8");
  EXPECT_EQ(Shortest(1e100), "1e+100");
  EXPECT_EQ(Shortest(1e-100), "1e-100");
  LikeFmt like;
  for (int k = -7; k <= 18; ++k) like.CheckAround(Pow10(k), 200);
  for (double v :
       {9.999999999999999e-5, 9.9999999999999e-5, 9.999999999999999e15, 9.9999999999999e15, 0.000099999, 9.99e-5}) {
    like.CheckAround(v, 20);
  }
  // d-digit decimals at every exponent around the switch: 1 ≤ d ≤ 17, x ∈ [−8, 20].
  std::mt19937_64 rng(11);
  for (int d = 1; d <= 17; ++d) {
    for (int x = -8; x <= 20; ++x) {
      for (int i = 0; i < 40; ++i) {
        std::string digits = std::to_string(1 + rng() % 9);
        for (int j = 1; j < d; ++j) digits += static_cast<char>('0' + rng() % 10);
        const std::string text = digits.substr(0, 1) + "." + digits.substr(1) + "e" + std::to_string(x);
        like.Check(std::strtod(text.c_str(), nullptr));
      }
    }
  }
}

TEST(FormatShortest, RandomBitPatterns) {
  LikeFmt like;
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 3000000; ++i) like.Check(FromBits(rng()));
}

// What a flight log holds: positions, speeds, commands, small errors.
TEST(FormatShortest, SimulationRanges) {
  LikeFmt like;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(-1e4, 1e4);
  std::uniform_real_distribution<double> log_magnitude(-12.0, 12.0);
  for (int i = 0; i < 1000000; ++i) {
    like.Check(uniform(rng));
    const double v = std::pow(10.0, log_magnitude(rng));
    like.Check(rng() % 2 ? v : -v);
  }
  // Short decimals (set points, time stamps): k / 1000 and k * 0.005.
  for (int k = -20000; k <= 20000; ++k) {
    like.Check(k / 1000.0);
    like.Check(k * 0.005);
  }
}

TEST(FormatShortest, ParsesBackToTheSameDouble) {
  for (int k = -323; k <= 308; ++k) ExpectRoundTrip(Pow10(k));
  for (int e = -1074; e <= 1023; ++e) ExpectRoundTrip(std::ldexp(1.0, e));
  ExpectRoundTrip(-0.0);
  ExpectRoundTrip(DBL_MAX);
  ExpectRoundTrip(std::numeric_limits<double>::denorm_min());
  ExpectRoundTrip(std::numeric_limits<double>::infinity());
  ExpectRoundTrip(-std::numeric_limits<double>::quiet_NaN());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1e4, 1e4);
  for (int i = 0; i < 200000; ++i) {
    ExpectRoundTrip(FromBits(rng()));
    ExpectRoundTrip(uniform(rng));
  }
}

// The documented bound holds: nothing is written past kFormatShortestBufferSize.
TEST(FormatShortest, StaysInsideItsBuffer) {
  constexpr std::size_t kCanary = 16;
  std::vector<double> values = {-0.0, -std::numeric_limits<double>::quiet_NaN(), -DBL_MAX, -DBL_MIN,
                                -std::numeric_limits<double>::denorm_min(), -1234567890123456.8,
                                -0.00012345678901234567, -1.2345678901234567e-300};
  std::mt19937_64 rng(9);
  for (int i = 0; i < 100000; ++i) values.push_back(FromBits(rng()));
  for (int k = -323; k <= 308; ++k) values.push_back(-Pow10(k) * 1.2345678901234567);
  std::size_t longest = 0;
  for (double v : values) {
    char buf[kFormatShortestBufferSize + kCanary];
    std::memset(buf, 0x5A, sizeof buf);
    const char* end = FormatShortest(buf, v);
    longest = std::max(longest, static_cast<std::size_t>(end - buf));
    for (std::size_t i = kFormatShortestBufferSize; i < kFormatShortestBufferSize + kCanary; ++i) {
      ASSERT_EQ(buf[i], 0x5A) << fmt::format("{}", v);
    }
  }
  EXPECT_LE(longest, 24u);
}

// The std::string form that resolved.yaml, summary.csv, baselines and sweep values are written with.
TEST(FormatShortestString, IsFmtsText) {
  std::mt19937_64 rng(11);
  std::vector<double> values = {0.0, -0.0, 0.005, 1e-7, 1e22, 236.50877578648803, DBL_MAX,
                                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  for (int i = 0; i < 100000; ++i) values.push_back(FromBits(rng()));
  for (double v : values) ASSERT_EQ(FormatShortestString(v), fmt::format("{}", v));
}

TEST(FormatShortestList, JoinsValuesWithTheSeparator) {
  char buf[25 * 6 + kFormatShortestBufferSize];
  const double values[] = {0.005, -1.0, 1809.1981353695671, 1e-7, -0.0, 236.50877578648803};
  const char* end = FormatShortestList(buf, values, 6, ',');
  EXPECT_EQ(std::string(static_cast<const char*>(buf), end), "0.005,-1,1809.1981353695671,1e-07,-0,236.50877578648803");
  EXPECT_EQ(FormatShortestList(buf, values, 0, ','), buf);
  std::mt19937_64 rng(13);
  std::vector<double> row(42);
  std::vector<char> out(25 * row.size() + kFormatShortestBufferSize);
  for (int i = 0; i < 2000; ++i) {
    std::string expected;
    for (double& v : row) {
      v = FromBits(rng());
      expected += (expected.empty() ? "" : ";") + fmt::format("{}", v);
    }
    ASSERT_EQ(std::string(out.data(), FormatShortestList(out.data(), row.data(), row.size(), ';')), expected);
  }
}

}  // namespace
}  // namespace mambosim
