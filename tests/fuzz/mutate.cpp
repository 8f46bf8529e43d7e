#include "mutate.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>

namespace lamina::fuzz {

namespace {

const unsigned char kInterestingBytes[] = {0, 0xFF, '-', '9', 'n', 'a', ' ', '\n', '$', '.', 'e', 0x7F, 0x80};

const char* const kInterestingNumbers[] = {
    "0",          "-1",         "-2147483648", "2147483647", "2147483648", "4294967297", "-7",
    "99999999999999999999",     "1e308",       "-1e308",     "1e999",      "nan",        "NaN",
    "inf",        "-inf",       "-0",          "1.5",        "0x10",       "",           "3e",
    "9223372036854775807",      "1000000000"};

// Offsets at which a line starts.
std::vector<std::size_t> line_starts(const std::string& s) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    if (s[i] == '\n') starts.push_back(i + 1);
  return starts;
}

std::size_t line_end(const std::string& s, std::size_t start) {
  const std::size_t nl = s.find('\n', start);
  return nl == std::string::npos ? s.size() : nl + 1;
}

// Block starts: lines opening with '$' (Gmsh sections) or a letter (medit keywords).
std::vector<std::size_t> block_starts(const std::string& s) {
  std::vector<std::size_t> out;
  for (std::size_t p : line_starts(s))
    if (p < s.size() && (s[p] == '$' || std::isalpha(static_cast<unsigned char>(s[p])))) out.push_back(p);
  return out;
}

// [begin, end) of every number-like token: an optional '-' then digits, '.', 'e', '+', '-'.
std::vector<std::pair<std::size_t, std::size_t>> number_spans(const std::string& s) {
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  std::size_t i = 0;
  while (i < s.size()) {
    const bool neg = s[i] == '-' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1]));
    if (!neg && !std::isdigit(static_cast<unsigned char>(s[i]))) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || std::strchr(".eE+-", s[j]))) ++j;
    spans.emplace_back(i, j);
    i = j;
  }
  return spans;
}

}  // namespace

std::vector<Mutant> truncations(const std::string& s, std::size_t count) {
  std::vector<Mutant> out;
  if (s.empty()) return out;
  const std::size_t k = std::max<std::size_t>(1, s.size() / std::max<std::size_t>(1, count));
  for (std::size_t cut = 0; cut < s.size(); cut += k)
    out.push_back({s.substr(0, cut), "truncate@" + std::to_string(cut)});
  for (std::size_t back = 1; back <= 8 && back < s.size(); ++back)
    out.push_back({s.substr(0, s.size() - back), "truncate@" + std::to_string(s.size() - back)});
  return out;
}

std::string Mutator::flip_bits(std::string& s) {
  std::string d;
  const std::size_t n = 1 + pick(3);
  for (std::size_t i = 0; i < n && !s.empty(); ++i) {
    const std::size_t at = pick(s.size());
    const int bit = static_cast<int>(pick(8));
    s[at] = static_cast<char>(static_cast<unsigned char>(s[at]) ^ (1u << bit));
    d += (d.empty() ? "" : ",") + std::string("bitflip@") + std::to_string(at) + "." + std::to_string(bit);
  }
  return d;
}

std::string Mutator::replace_byte(std::string& s) {
  if (s.empty()) return "noop";
  const std::size_t at = pick(s.size());
  const unsigned char b = kInterestingBytes[pick(sizeof kInterestingBytes)];
  s[at] = static_cast<char>(b);
  return "byte@" + std::to_string(at) + "=" + std::to_string(b);
}

std::string Mutator::insert_byte(std::string& s) {
  const std::size_t at = pick(s.size() + 1);
  const unsigned char b = kInterestingBytes[pick(sizeof kInterestingBytes)];
  s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), static_cast<char>(b));
  return "insert@" + std::to_string(at) + "=" + std::to_string(b);
}

std::string Mutator::line_edit(std::string& s) {
  const std::vector<std::size_t> starts = line_starts(s);
  const std::size_t b = starts[pick(starts.size())], e = line_end(s, b);
  const std::string line = s.substr(b, e - b);
  if (pick(2) == 0) {
    s.erase(b, e - b);
    return "delete_line@" + std::to_string(b);
  }
  s.insert(b, line);
  return "duplicate_line@" + std::to_string(b);
}

std::string Mutator::replace_number(std::string& s) {
  const auto spans = number_spans(s);
  if (spans.empty()) return replace_word(s);
  const auto [b, e] = spans[pick(spans.size())];
  const char* v = kInterestingNumbers[pick(sizeof kInterestingNumbers / sizeof kInterestingNumbers[0])];
  s.replace(b, e - b, v);
  return "number@" + std::to_string(b) + "->" + (*v ? v : "(empty)");
}

// Overwrites an aligned 4- or 8-byte word with an interesting binary value.
std::string Mutator::replace_word(std::string& s) {
  const bool wide = pick(2) == 0;
  const std::size_t w = wide ? 8 : 4;
  if (s.size() < w) return flip_bits(s);
  const std::size_t at = w * pick(s.size() / w);
  unsigned char bytes[8];
  if (wide) {
    const double vals[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           1e308, -1.0, 0.0, 4.9e-324};
    std::memcpy(bytes, &vals[pick(6)], 8);
  } else {
    const std::int32_t vals[] = {0, -1, 1, 2, 0x7FFFFFFF, std::numeric_limits<std::int32_t>::min(), 1 << 30, 65536, 3};
    std::memcpy(bytes, &vals[pick(9)], 4);
  }
  std::memcpy(&s[at], bytes, w);
  return "word" + std::to_string(w) + "@" + std::to_string(at);
}

std::string Mutator::block_edit(std::string& s) {
  const std::vector<std::size_t> starts = block_starts(s);
  if (starts.size() < 2) return swap_chunks(s);
  const std::size_t i = pick(starts.size()), j = pick(starts.size());
  auto block_end = [&](std::size_t k) { return k + 1 < starts.size() ? starts[k + 1] : s.size(); };
  const std::string bi = s.substr(starts[i], block_end(i) - starts[i]);
  const int op = static_cast<int>(pick(3));
  if (op == 0) {
    s.erase(starts[i], bi.size());
    return "delete_block@" + std::to_string(starts[i]);
  }
  if (op == 1 || i == j) {
    s.insert(starts[j], bi);
    return "duplicate_block@" + std::to_string(starts[i]) + "->" + std::to_string(starts[j]);
  }
  const std::size_t lo = std::min(i, j), hi = std::max(i, j);
  const std::string a = s.substr(starts[lo], block_end(lo) - starts[lo]);
  const std::string b = s.substr(starts[hi], block_end(hi) - starts[hi]);
  std::string r = s.substr(0, starts[lo]) + b + s.substr(block_end(lo), starts[hi] - block_end(lo)) + a +
                  s.substr(block_end(hi));
  s.swap(r);
  return "swap_blocks@" + std::to_string(starts[lo]) + "," + std::to_string(starts[hi]);
}

// Swaps two equal-length byte ranges (binary section swap).
std::string Mutator::swap_chunks(std::string& s) {
  if (s.size() < 8) return flip_bits(s);
  const std::size_t len = 1 + pick(std::min<std::size_t>(64, s.size() / 2));
  const std::size_t a = pick(s.size() - len + 1), b = pick(s.size() - len + 1);
  const std::string ca = s.substr(a, len), cb = s.substr(b, len);
  s.replace(a, len, cb);
  s.replace(b, len, ca);
  return "swap_chunks@" + std::to_string(a) + "," + std::to_string(b) + "x" + std::to_string(len);
}

Mutant Mutator::mutate(const std::string& seed) {
  Mutant m{seed, ""};
  const std::size_t n = 1 + (pick(4) == 0 ? 1 + pick(2) : 0);
  for (std::size_t k = 0; k < n; ++k) {
    std::string d;
    switch (pick(9)) {
      case 0: d = flip_bits(m.contents); break;
      case 1: d = replace_byte(m.contents); break;
      case 2: d = insert_byte(m.contents); break;
      case 3: d = line_edit(m.contents); break;
      case 4:
      case 5: d = replace_number(m.contents); break;
      case 6: d = replace_word(m.contents); break;
      case 7: d = block_edit(m.contents); break;
      default: d = swap_chunks(m.contents); break;
    }
    m.description += (m.description.empty() ? "" : " + ") + d;
  }
  return m;
}

}  // namespace lamina::fuzz
