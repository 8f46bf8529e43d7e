// Internals shared by the MSH readers (msh_read.cpp, msh_v4.cpp, msh_v2.cpp).
//
// MshInput hides whether numbers come from text (one record per line, errors
// name "file:line") or from binary (errors name "file: byte N"), so the 4.1
// sections are parsed by one code path for both encodings.
#pragma once

#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "io/file.hpp"
#include "mesh/mesh.hpp"

namespace lamina::io::msh {

template <typename... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  return os.str();
}

// Where a record starts: a line (text) or a byte offset (binary).
struct Pos {
  std::int64_t value = 0;
};

class MshInput {
 public:
  virtual ~MshInput() = default;
  // A size_t field of MSH 4 (binary: data-size bytes); >= 0.
  virtual std::int64_t size(const char* what) = 0;
  // An int field (binary: 4 bytes).
  virtual std::int64_t integer(const char* what) = 0;
  virtual double real(const char* what) = 0;
  // Text: the values up to end_record() must sit on the line of the next
  // value. Binary: no-op.
  virtual void begin_record() = 0;
  virtual void end_record(const char* what) = 0;
  virtual Pos pos() = 0;
  // Text: the next token starts a "$" marker (a section ended early).
  virtual bool at_marker() { return false; }
  // Fails when a section ends before `declared` entries were read.
  void check_not_marker(std::int64_t read, std::int64_t declared, const char* what);
  // Bytes left: bounds every count before anything is allocated.
  virtual std::size_t remaining() const = 0;
  virtual bool binary() const = 0;
  // "file:line: " or "file: byte N: ".
  virtual std::string where(Pos p) const = 0;
  [[noreturn]] void fail_at(Pos p, const std::string& message) const { throw Error(where(p) + message); }
  [[noreturn]] void fail(const std::string& message) { fail_at(pos(), message); }
  // Where the value just read is (text: its line; binary: the offset after it).
  virtual Pos last() const = 0;
  // Rejects a negative count or one that the remaining bytes cannot hold
  // (min_bytes each), reporting at `at` (default: last()).
  void check_count(std::int64_t count, std::size_t min_bytes, const char* what, Pos at);
  void check_count(std::int64_t count, std::size_t min_bytes, const char* what) {
    check_count(count, min_bytes, what, last());
  }
};

class TextInput : public MshInput {
 public:
  explicit TextInput(TextReader& tr) : tr_(tr) {}
  std::int64_t size(const char* what) override;
  std::int64_t integer(const char* what) override;
  double real(const char* what) override;
  void begin_record() override;
  void end_record(const char* what) override;
  Pos pos() override;
  Pos last() const override { return Pos{tr_.line()}; }
  bool at_marker() override { return tr_.peek().substr(0, 1) == "$"; }
  std::size_t remaining() const override { return tr_.text().size() - tr_.offset(); }
  bool binary() const override { return false; }
  std::string where(Pos p) const override;

 private:
  void on_line(const char* what);
  TextReader& tr_;
  int record_line_ = -1;
};

class BinaryInput : public MshInput {
 public:
  BinaryInput(BinaryReader& br, int size_bytes) : br_(br), size_bytes_(size_bytes) {}
  std::int64_t size(const char* what) override;
  std::int64_t integer(const char* what) override;
  double real(const char* what) override { return br_.real(what); }
  void begin_record() override {}
  void end_record(const char*) override {}
  Pos pos() override { return Pos{static_cast<std::int64_t>(br_.offset())}; }
  Pos last() const override { return Pos{static_cast<std::int64_t>(br_.offset())}; }
  std::size_t remaining() const override { return br_.remaining(); }
  bool binary() const override { return true; }
  std::string where(Pos p) const override;
  std::string source;

 private:
  BinaryReader& br_;
  int size_bytes_;
};

// Node tag -> vertex index: a vector for tags below a bound proportional to
// the declared node count, a hash map above it (sparse tags).
class NodeMap {
 public:
  void reserve_dense(std::int64_t declared);
  // False when the tag is already present.
  bool insert(std::int64_t tag, Index vertex);
  // kInvalid when absent.
  Index find(std::int64_t tag) const;

 private:
  std::int64_t dense_limit_ = 1024;
  std::vector<Index> dense_;
  std::unordered_map<std::int64_t, Index> sparse_;
};

// Gmsh element types the reader understands.
constexpr int kGmshLine = 1, kGmshTri = 2, kGmshQuad = 3, kGmshTet = 4, kGmshHex = 5, kGmshPrism = 6,
              kGmshPyramid = 7, kGmshPoint = 15;
// The most nodes an element of a supported type has (a hexahedron's).
constexpr int kGmshMaxNodes = 8;
// Nodes per element, or 0 when the type is not supported.
int gmsh_num_nodes(int type);
int gmsh_dim(int type);
// True for the types read as a HybridElement (quad, hex, prism, pyramid);
// sets *out to its HybridType.
bool gmsh_hybrid_type(int type, HybridType* out);
// The Gmsh type of a hybrid record.
int gmsh_type_of(HybridType type);

// Accumulates the mesh while a file is parsed.
struct Builder {
  Mesh mesh;
  NodeMap nodes;
  bool have_nodes = false, have_elements = false, have_layers = false;
  // (dim, entity tag) -> first physical tag, for entities that have one.
  std::map<std::pair<int, Index>, Index> entity2phys;

  // Volume elements in file order: their element tag and what they became
  // (a tet, or -(h + 2) for hybrid record h), for $ElementData.
  std::vector<std::int64_t> volume_tags;
  std::vector<Index> volume_ids;
  // Per tet: the boundary-layer index of a "lamina_layer" $ElementData
  // (-1 where it gives none); empty without one.
  std::vector<int> tet2layer;

  Index tag_of(int dim, Index entity) const;
  // Adds an element of a supported type; node_tags has gmsh_num_nodes(type)
  // file tags. Errors are reported at p.
  void add_element(MshInput& in, Pos p, int type, const std::int64_t* node_tags, Index tag,
                   std::int64_t element_tag);
};

// The name of the $ElementData view Lamina writes the layer index in.
constexpr const char* kLayerView = "lamina_layer";

// A tag field that must fit Index.
Index checked_tag(MshInput& in, std::int64_t value, const char* what);

// Section bodies: the "$Name" token is consumed before and "$EndName" after
// them (by the caller). v4 bodies read through `in`; v2 bodies leave tr right
// after the body.
void read_entities4(MshInput& in, Builder& b);
void read_nodes4(MshInput& in, Builder& b);
void read_elements4(MshInput& in, Builder& b);
void read_nodes2(TextReader& tr, bool binary, bool swap, Builder& b);
void read_elements2(TextReader& tr, bool binary, bool swap, Builder& b);

// Offset where binary data starts: after the newline ending the last token.
std::size_t binary_start(TextReader& tr);

// Consumes "$EndName" or fails naming what was found instead.
void expect_end(TextReader& tr, const std::string& name);

}  // namespace lamina::io::msh
