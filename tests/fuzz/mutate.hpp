// Deterministic input mutations for the reader mutation test.
//
// All randomness comes from one std::mt19937 with a fixed seed and plain
// modulo reduction (no std::*_distribution, whose output differs between
// standard libraries), so a mutant is reproducible from its description.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace lamina::fuzz {

struct Mutant {
  std::string contents;
  std::string description;  // e.g. "bitflip@123.4 + number@55->nan"
};

// Truncations of s at every k-th byte (k chosen so that about `count` cuts
// are made, always including 0 and the last few bytes).
std::vector<Mutant> truncations(const std::string& s, std::size_t count);

class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seed) {}
  // One to three random mutations of s, each one of: bit flips, byte
  // replacement / insertion with interesting values, line duplication /
  // deletion, number replacement (huge, negative, NaN, ...), binary word
  // replacement, section (block) swap / deletion / duplication, chunk swap.
  Mutant mutate(const std::string& s);

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : rng_() % n; }
  std::string flip_bits(std::string& s);
  std::string replace_byte(std::string& s);
  std::string insert_byte(std::string& s);
  std::string line_edit(std::string& s);
  std::string replace_number(std::string& s);
  std::string replace_word(std::string& s);
  std::string block_edit(std::string& s);
  std::string swap_chunks(std::string& s);
  std::mt19937 rng_;
};

}  // namespace lamina::fuzz
