// The readers' number parsers (io/src/text_fields.hpp) against the
// std::from_chars versions they replaced: the same texts accepted, the same
// values and the same statuses, so that every reader's messages stay as they
// were. The references below are the replaced code, kept here as the oracle.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "text_fields.hpp"

namespace forcenet::io::detail {
namespace {

std::optional<double> reference_double(std::string_view text) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    std::string copy(first, last);
    value = std::strtod(copy.c_str(), nullptr);
  } else if (ec != std::errc()) {
    return std::nullopt;
  }
  return value;
}

IntStatus reference_int(std::string_view text, std::int64_t& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last || first == last) return IntStatus::NotInteger;
  if (ec == std::errc::result_out_of_range) return IntStatus::TooLarge;
  if (ec != std::errc()) return IntStatus::NotInteger;
  if (value < 0) return IntStatus::Negative;
  return IntStatus::Ok;
}

// Same acceptance, and bit-identical values (NaNs compare by being NaN).
void expect_same_double(const std::string& text) {
  const auto got = parse_double(text), want = reference_double(text);
  ASSERT_EQ(got.has_value(), want.has_value()) << "'" << text << "'";
  if (!got) return;
  if (std::isnan(*want)) {
    EXPECT_TRUE(std::isnan(*got)) << "'" << text << "'";
    return;
  }
  std::uint64_t a = 0, b = 0;
  std::memcpy(&a, &*got, sizeof a);
  std::memcpy(&b, &*want, sizeof b);
  EXPECT_EQ(a, b) << "'" << text << "' gives " << *got << ", from_chars " << *want;
}

void expect_same_int(const std::string& text) {
  std::int64_t got = 0, want = 0;
  const auto s = parse_non_negative(text, got), r = reference_int(text, want);
  ASSERT_EQ(static_cast<int>(s), static_cast<int>(r)) << "'" << text << "'";
  if (s == IntStatus::Ok || s == IntStatus::Negative) EXPECT_EQ(got, want) << "'" << text << "'";
}

const std::vector<std::string> kTricky = {
    "", "+", "-", "+-", "-+", "++1", "--1", "+-1", "-+1", "0", "-0", "+0", "00", "007", "1", "+1", "-1", " 1",
    "1 ", "1x", "x1", "1.", ".1", ".", "-.", "+.5", "1e", "1e+", "1e-", "1e5", "1E5", "1e+05", "1e-05", "1.5e3",
    "1.5E-3x", "e5", ".e5", "0x10", "0x1p3", "1_000", "1,5", "inf", "-inf", "+inf", "INF", "Inf", "infinity",
    "-Infinity", "infin", "infinityx", "nan", "-nan", "NaN", "nan()", "nan(abc_1)", "nan(", "nan(a b)", "nanx",
    "1e308", "1.7976931348623157e308", "1.7976931348623159e308", "1e309", "-1e309", "1e99999", "4.9e-324",
    "2.4e-324", "2.5e-324", "1e-310", "2.2250738585072011e-308", "1e-400", "-1e-400", "1e-99999",
    "0.30000000000000004", "123456789012345678901234567890", "0.000000000000000000000000000001",
    "9223372036854775807", "9223372036854775808", "-9223372036854775808", "-9223372036854775809",
    "18446744073709551615", "18446744073709551616", "99999999999999999999", "99999999999999999999x",
    "-99999999999999999999", "12345678901234567890123", "1\r", "1#", "\xff", "1\xb2", "٣"};

TEST(TextFields, DoublesMatchFromCharsOnTrickyTexts) {
  for (const auto& t : kTricky) expect_same_double(t);
}

TEST(TextFields, IntegersMatchFromCharsOnTrickyTexts) {
  for (const auto& t : kTricky) expect_same_int(t);
}

// Random texts over the characters numbers are made of, and random doubles
// printed in several forms: a parser that differs anywhere shows here.
TEST(TextFields, RandomTextsMatchFromChars) {
  std::mt19937_64 rng(15);
  const std::string alphabet = "0123456789+-.eEinfaINFAx ";
  for (int n = 0; n < 200000; ++n) {
    std::string t;
    const auto length = rng() % 12;
    for (std::size_t k = 0; k < length; ++k) t += alphabet[rng() % (k < 2 ? alphabet.size() : 12)];
    expect_same_double(t);
    expect_same_int(t);
  }
  char buffer[64];
  for (int n = 0; n < 20000; ++n) {
    std::uint64_t bits = rng();
    double d = 0;
    std::memcpy(&d, &bits, sizeof d);
    for (const char* format : {"%.17g", "%.6e", "%.3f", "%a"}) {
      std::snprintf(buffer, sizeof buffer, format, d);
      expect_same_double(buffer);
    }
    std::snprintf(buffer, sizeof buffer, "%llu", static_cast<unsigned long long>(bits >> (rng() % 64)));
    expect_same_int(buffer);
    expect_same_int(std::string("-") + buffer);
  }
}

// The one-pass splitter against the two passes it replaced.
TEST(TextFields, SplitRecordMatchesStripThenSplit) {
  std::mt19937_64 rng(151);
  const std::string alphabet = "ab1 \t,\r\v\f#\n";
  std::vector<std::string_view> got, want;
  for (int n = 0; n < 100000; ++n) {
    std::string t;
    const auto length = rng() % 16;
    for (std::size_t k = 0; k < length; ++k) t += alphabet[rng() % alphabet.size()];
    split_record(t, got);
    split_fields(strip_comment(t), want);
    ASSERT_EQ(got, want) << "'" << t << "'";
  }
}

// The one-pass "i j force" parser: whatever it accepts, the split and the
// checked parsers accept too, with the same values; and it accepts the
// ordinary records, or it would be no fast path.
TEST(TextFields, SimpleRecordAgreesWithTheCheckedPath) {
  const auto check = [](const std::string& t) {
    SimpleRecord r;
    if (!parse_simple_record(t, r)) return false;
    std::vector<std::string_view> f;
    split_record(t, f);
    EXPECT_EQ(f.size(), 3u) << "'" << t << "'";
    if (f.size() != 3) return true;
    std::int64_t i = -1, j = -1;
    EXPECT_EQ(static_cast<int>(parse_non_negative(f[0], i)), static_cast<int>(IntStatus::Ok)) << "'" << t << "'";
    EXPECT_EQ(static_cast<int>(parse_non_negative(f[1], j)), static_cast<int>(IntStatus::Ok)) << "'" << t << "'";
    EXPECT_EQ(r.i, i) << "'" << t << "'";
    EXPECT_EQ(r.j, j) << "'" << t << "'";
    const auto force = parse_double(f[2]);
    EXPECT_TRUE(force && *force >= 0 && std::isfinite(*force)) << "'" << t << "'";
    if (force) EXPECT_EQ(std::memcmp(&r.force, &*force, sizeof(double)), 0) << "'" << t << "'";
    return true;
  };
  for (const char* t : {"0 1 1.36956216", "12 7 0.5", " 3\t4,2e-3 ", "3 4 5 # note", "3 4 5#note", "1 2 -0",
                        "000 1 .5\r", "1,2,3", "1 2 1e308", "1 2 3 #"})
    EXPECT_TRUE(check(t)) << t;
  for (const char* t : {"", "# 1 2 3", "1 2", "1 2 3 4", "1 x+ 3", "-1 2 3", "+1 2 3", "1 2 +3", "1 2 -1",
                        "1 2 nan", "1 2 inf", "1 2 1e999", "1 2 3x", "1x 2 3", "1 2# 3", "1#2 3 4",
                        "1234567890123456789 2 3", "1 2 0x1"})
    EXPECT_FALSE(check(t)) << t;
  std::mt19937_64 rng(1515);
  const std::string alphabet = "0123456789 .,e-+#\tx";
  for (int n = 0; n < 200000; ++n) {
    std::string t;
    const auto length = rng() % 14;
    for (std::size_t k = 0; k < length; ++k) t += alphabet[rng() % alphabet.size()];
    check(t);
  }
}

// The one-pass dump row scanner: what it accepts, the split and the checked
// parsers accept with the same fields and values.
TEST(TextFields, RowScanAgreesWithTheCheckedPath) {
  RowScan scan({RowScan::kSkip, RowScan::kId, RowScan::kId, RowScan::kNumber});
  const auto check = [&](const std::string& t) {
    if (!scan.scan(t)) return false;
    std::vector<std::string_view> f;
    split_record(t, f);
    EXPECT_EQ(f.size(), 4u) << "'" << t << "'";
    if (f.size() != 4) return true;
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(scan.fields[k], f[k]) << "'" << t << "' field " << k;
    for (std::size_t k : {1, 2}) {
      std::int64_t v = -1;
      EXPECT_EQ(static_cast<int>(parse_non_negative(f[k], v)), static_cast<int>(IntStatus::Ok)) << "'" << t << "'";
      EXPECT_EQ(scan.ints[k], v) << "'" << t << "'";
    }
    const auto x = parse_double(f[3]);
    EXPECT_TRUE(x && std::isfinite(*x)) << "'" << t << "'";
    if (x) EXPECT_EQ(std::memcmp(&scan.numbers[3], &*x, sizeof(double)), 0) << "'" << t << "'";
    return true;
  };
  for (const char* t : {"1 1 21 4.07", "x 3 4 -1e-3", " 7\t8,9 0 # c", "a 1 2 3#c", "1 2 3 -0\r"})
    EXPECT_TRUE(check(t)) << t;
  for (const char* t : {"1 1 21", "1 1 21 4 5", "1 +1 2 3", "1 1.0 2 3", "1 -1 2 3", "1 1 2 nan", "1 1 2 inf",
                        "1 1 2 1e999", "1 1 2 3x", "1 1x 2 3", "1 1 2 +3", "1 1234567890123456789 2 3", "# 1 2 3 4"})
    EXPECT_FALSE(check(t)) << t;
  std::mt19937_64 rng(15151);
  const std::string alphabet = "0123456789 .,e-+#\txn";
  for (int n = 0; n < 200000; ++n) {
    std::string t;
    const auto length = rng() % 16;
    for (std::size_t k = 0; k < length; ++k) t += alphabet[rng() % alphabet.size()];
    check(t);
  }
}

}  // namespace
}  // namespace forcenet::io::detail
