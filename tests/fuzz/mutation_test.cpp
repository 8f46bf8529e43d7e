// Deterministic mutation test of every reader (see harness.hpp for what
// "behaving" means). Seeds come from our writers (seeds.hpp); mutants from a
// fixed-seed mutator (mutate.hpp); every file under
// tests/fuzz/regressions/<family>/ (inputs that once broke a reader) is run too.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>

#include "harness.hpp"
#include "io/medit.hpp"
#include "io/msh.hpp"
#include "io/file.hpp"
#include "mutate.hpp"
#include "seeds.hpp"

namespace lamina::fuzz {
namespace {

namespace fs = std::filesystem;

}  // namespace

// Names the parameter in test listings ("msh" rather than a byte dump).
void PrintTo(Format f, std::ostream* os) { *os << format_name(f); }

namespace {

const std::vector<Seed>& seeds() {
  static const std::vector<Seed> s = make_seeds(LAMINA_BINARY_DIR "/tests/fuzz-seeds");
  return s;
}

std::vector<const Seed*> seeds_of(Format f) {
  std::vector<const Seed*> out;
  for (const Seed& s : seeds())
    if (s.format == f) out.push_back(&s);
  return out;
}

TEST(FuzzSeeds, EverySeedParsesBackToItsSource) {
  ASSERT_GE(seeds().size(), 16u);
  for (const Seed& s : seeds()) {
    SCOPED_TRACE(s.name);
    const ParseResult r = parse_checked(s.format, s.contents, s.name);
    ASSERT_TRUE(r.accepted) << r.error;
    EXPECT_EQ(r.failure, "");
    if (s.format == Format::Sol || s.format == Format::SolBinary) {
      const auto fields = io::parse_sol(s.contents, s.name, s.format == Format::SolBinary);
      ASSERT_EQ(fields.size(), s.num_fields);
      EXPECT_EQ(fields[0].num_verts(), s.num_verts);
      continue;
    }
    const Mesh m = s.format == Format::Msh ? io::parse_msh(s.contents, s.name)
                                           : io::parse_medit(s.contents, s.name, s.format == Format::MeditBinary);
    EXPECT_EQ(m.num_verts(), s.num_verts);
    EXPECT_EQ(m.num_live_tets(), s.num_tets);
    EXPECT_EQ(m.num_tris(), s.num_tris);
  }
}

TEST(FuzzSeeds, HexSeedsReadBackTheHexahedron) {
  const HybridElement hex = seed_hex().hybrids[0];
  int checked = 0;
  for (const Seed& s : seeds()) {
    if (s.name.rfind("hex.", 0) != 0) continue;
    SCOPED_TRACE(s.name);
    const Mesh m = s.format == Format::Msh ? io::parse_msh(s.contents, s.name)
                                           : io::parse_medit(s.contents, s.name, s.format == Format::MeditBinary);
    int hexes = 0;
    for (const HybridElement& h : m.hybrids) {
      if (h.type != HybridType::Hex) continue;
      ++hexes;
      EXPECT_EQ(h.verts, hex.verts);
    }
    EXPECT_EQ(hexes, 1);
    ++checked;
  }
  EXPECT_EQ(checked, 8);  // msh 4.1 (2), with layers (2), 2.2 (2), .mesh, .meshb
}

// The sanity rules must be able to fail, or accepted mutants prove nothing.
TEST(FuzzHarness, SanityRulesCatchBrokenData) {
  EXPECT_EQ(mesh_problem(seed_box()), "");
  EXPECT_EQ(mesh_problem(seed_hybrid()), "");
  Mesh out_of_range = seed_box();
  out_of_range.tet2verts[5] = out_of_range.num_verts();
  EXPECT_NE(mesh_problem(out_of_range), "");
  Mesh negative = seed_box();
  negative.tri2verts[2] = -3;
  EXPECT_NE(mesh_problem(negative), "");
  Mesh nan = seed_box();
  nan.vert2coords[4] = std::nan("");
  EXPECT_NE(mesh_problem(nan), "");
  Mesh short_tags = seed_box();
  short_tags.tet2tag.pop_back();
  EXPECT_NE(mesh_problem(short_tags), "");
  Mesh bad_hybrid = seed_hybrid();
  bad_hybrid.hybrids[0].parts[1] = 99;
  EXPECT_NE(mesh_problem(bad_hybrid), "");
  EXPECT_EQ(mesh_problem(seed_hex()), "");
  Mesh bad_hex = seed_hex();
  bad_hex.hybrids[0].parts[5] = 99;  // the last of a hex's 6 parts
  EXPECT_NE(mesh_problem(bad_hex), "");
  bad_hex = seed_hex();
  bad_hex.hybrids[0].verts[7] = bad_hex.num_verts();
  EXPECT_NE(mesh_problem(bad_hex), "");

  io::SolField f;
  f.type = io::SolType::SymMatrix;
  f.values.assign(12, 1.0);
  EXPECT_EQ(sol_problem({f}), "");
  f.values.push_back(1.0);
  EXPECT_NE(sol_problem({f}), "");
  f.values.assign(12, std::numeric_limits<double>::infinity());
  EXPECT_NE(sol_problem({f}), "");
}

TEST(FuzzHarness, ErrorsMustNameTheSource) {
  const ParseResult r = parse_checked(Format::Msh, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n9\n", "src-42.msh");
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.failure, "");
  EXPECT_NE(r.error.find("src-42.msh"), std::string::npos) << r.error;
}

struct Tally {
  std::size_t accepted = 0, rejected = 0, located = 0, failures = 0;
  std::size_t total() const { return accepted + rejected + failures; }
};

// Does the error message carry a position ("src:12:" or "byte 345")?
bool has_location(const std::string& msg, const std::string& source) {
  const std::size_t at = msg.find(source + ":");
  if (at != std::string::npos) {
    const std::size_t p = at + source.size() + 1;
    if (p < msg.size() && std::isdigit(static_cast<unsigned char>(msg[p]))) return true;
  }
  static const std::regex byte_re("byte [0-9]+");
  return std::regex_search(msg, byte_re);
}

// Saves a misbehaving mutant under the build dir so it can be replayed (and
// copied into tests/fuzz/regressions/<family>/ once understood).
std::string save_failure(Format f, const std::string& source, const std::string& contents) {
  const fs::path dir = fs::path(LAMINA_BINARY_DIR) / "tests" / "fuzz-failures" / format_family(f);
  fs::create_directories(dir);
  std::string file = source;
  for (char& c : file)
    if (c == '/' || c == '#') c = '_';
  const fs::path path = dir / file;
  std::ofstream(path, std::ios::binary) << contents;
  return path.string();
}

void run_mutant(Format f, const std::string& source, const Mutant& mu, Tally& tally) {
  const ParseResult r = parse_checked(f, mu.contents, source);
  if (!r.failure.empty()) {
    if (++tally.failures <= 10)
      ADD_FAILURE() << source << " [" << mu.description << "]: " << r.failure
                    << "\n  saved: " << save_failure(f, source, mu.contents);
    return;
  }
  if (r.accepted) {
    ++tally.accepted;
  } else {
    ++tally.rejected;
    if (has_location(r.error, source)) ++tally.located;
  }
}

class FuzzMutation : public ::testing::TestWithParam<Format> {};

TEST_P(FuzzMutation, TruncatedSeedsAreRejectedOrSane) {
  Tally tally;
  for (const Seed* s : seeds_of(GetParam())) {
    std::size_t i = 0;
    for (const Mutant& mu : truncations(s->contents, 200))
      run_mutant(GetParam(), "fuzz/" + s->name + "#t" + std::to_string(i++), mu, tally);
  }
  ASSERT_GT(tally.total(), 100u);
  EXPECT_EQ(tally.failures, 0u);
  // A cut file is nearly always detectably incomplete.
  EXPECT_GE(tally.rejected, tally.total() * 8 / 10) << "accepted " << tally.accepted << " truncations";
  EXPECT_GE(tally.located, tally.rejected * 3 / 4) << "errors without a line / byte offset";
}

TEST_P(FuzzMutation, RandomMutantsAreRejectedOrSane) {
  const std::vector<const Seed*> ss = seeds_of(GetParam());
  ASSERT_FALSE(ss.empty());
  const std::size_t per_seed = 5000 / ss.size();
  Tally tally;
  for (std::size_t k = 0; k < ss.size(); ++k) {
    Mutator mutator(0x5eed0000u + 131u * static_cast<unsigned>(GetParam()) + static_cast<unsigned>(k));
    for (std::size_t i = 0; i < per_seed; ++i)
      run_mutant(GetParam(), "fuzz/" + ss[k]->name + "#" + std::to_string(i), mutator.mutate(ss[k]->contents),
                 tally);
  }
  EXPECT_EQ(tally.failures, 0u);
  // Both outcomes must be common, or the mutator (or the reader) is broken.
  EXPECT_GE(tally.rejected, tally.total() / 5) << "accepted " << tally.accepted << " of " << tally.total();
  EXPECT_GE(tally.accepted, tally.total() / 100) << "rejected " << tally.rejected << " of " << tally.total();
  EXPECT_GE(tally.located, tally.rejected * 3 / 4) << "errors without a line / byte offset";
  std::printf("[ stats    ] %s: %zu mutants, %zu accepted, %zu rejected (%zu with a location)\n",
              format_name(GetParam()), tally.total(), tally.accepted, tally.rejected, tally.located);
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzMutation, ::testing::ValuesIn(kAllFormats),
                         [](const ::testing::TestParamInfo<Format>& p) {
                           return std::string(format_name(p.param));
                         });

TEST(FuzzMutation, MutatorIsDeterministic) {
  const std::string& s = seeds().front().contents;
  Mutator a(7), b(7), c(8);
  int changed = 0, differs = 0;
  for (int i = 0; i < 50; ++i) {
    const Mutant ma = a.mutate(s), mb = b.mutate(s), mc = c.mutate(s);
    EXPECT_EQ(ma.contents, mb.contents);
    EXPECT_EQ(ma.description, mb.description);
    changed += ma.contents != s;
    differs += ma.contents != mc.contents;
  }
  EXPECT_GE(changed, 45);
  EXPECT_GE(differs, 45);
}

TEST(FuzzRegressions, EverySavedInputIsHandled) {
  const fs::path root = fs::path(LAMINA_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  std::size_t n = 0;
  for (const std::string family : {"msh", "medit", "sol"}) {
    if (!fs::is_directory(root / family)) continue;
    for (const auto& entry : fs::directory_iterator(root / family)) {
      if (!entry.is_regular_file() || entry.path().extension() == ".md") continue;
      const std::string contents = io::read_file(entry.path().string());
      for (Format f : family_formats(family)) {
        const std::string source = entry.path().filename().string() + "." + format_name(f);
        const ParseResult r = parse_checked(f, contents, source);
        EXPECT_EQ(r.failure, "") << entry.path() << " as " << format_name(f);
        ++n;
      }
    }
  }
  if (n == 0) GTEST_SKIP() << "no regression inputs under " << root;
}

}  // namespace
}  // namespace lamina::fuzz
