// INRIA/Gamma medit meshes: .mesh (ASCII) and .meshb (binary, versions 1-4),
// read and write, with references (vertex refs, element refs as tags).
// Keywords: Vertices, Tetrahedra, Triangles, Edges, Prisms, Pyramids,
// Hexahedra, Quadrilaterals; others are skipped (ASCII: to the next keyword;
// binary: by the next-keyword offset). Prisms / pyramids / hexahedra / quads
// are split and recorded as HybridElement as in msh.hpp.
//
// Details:
//  - Only Dimension 3. High-order elements (TrianglesP2, QuadrilateralsQ2,
//    TetrahedraP2, HexahedraQ2) are an Error, not skipped.
//  - ASCII: an unknown keyword is skipped token by token up to the next
//    keyword this reader knows (or End); '#' starts a comment line where a
//    keyword is expected. End is optional.
//  - Binary: an unknown keyword is skipped by its next-keyword position,
//    which must move forward and stay inside the file; End (or a keyword
//    whose next position is 0) is required.
//  - Vertex order: medit prisms / pyramids / hexahedra use Gmsh's slots
//    (bottom 0,1,2, top 3,4,5 with i+3 above i; base 0..3, apex 4; bottom
//    0..3, top 4..7 with i+4 above i). Elements whose base is mirrored
//    (normal pointing away from the top / apex) are re-ordered to Gmsh's
//    handedness on reading.
//  - Blocks are built in the order Prisms, Pyramids, Hexahedra, Tetrahedra,
//    Quadrilaterals, Triangles, Edges. Broken hybrid records
//    (!hybrid_intact) are written as their live parts. The medit format has
//    no layer index or tag names: HybridElement::layer reads back as -1 and
//    names are empty.
//  - Errors: "file:line: ..." (ASCII) or "file: byte N: ..." (binary).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/file.hpp"
#include "mesh/mesh.hpp"

namespace lamina::io {

// Chooses ASCII or binary by extension (.mesh / .meshb).
Mesh read_medit(const std::string& path);
Mesh parse_medit(const std::string& contents, const std::string& source, bool binary);
// Writes .mesh or .meshb (version 2: 32-bit ints, 64-bit reals) by extension,
// atomically.
void write_medit(const Mesh& m, const std::string& path);

}  // namespace lamina::io

// ---------------------------------------------------------------------------
// Shared between medit.cpp, medit_ascii.cpp and medit_binary.cpp (and sol.cpp).
namespace lamina::io::medit_detail {

// libMeshb keyword codes used here.
enum Keyword : int {
  kDimension = 3, kVertices = 4, kEdges = 5, kTriangles = 6, kQuadrilaterals = 7, kTetrahedra = 8,
  kPrisms = 9, kHexahedra = 10, kTrianglesP2 = 24, kQuadrilateralsQ2 = 27, kTetrahedraP2 = 30,
  kHexahedraQ2 = 33, kPyramids = 49, kEnd = 54, kSolAtVertices = 62
};

// Element blocks, in the order the reader builds them (so that re-reading a
// written file gives the same tet/triangle slot order for canonical meshes).
enum Block : int {
  kPrismBlock = 0, kPyramidBlock, kHexBlock, kTetBlock, kQuadBlock, kTriBlock, kEdgeBlock, kNumBlocks
};
// The order the writers emit the blocks in.
constexpr Block kWriteOrder[kNumBlocks] = {kEdgeBlock,  kTriBlock,     kQuadBlock, kTetBlock,
                                           kPrismBlock, kPyramidBlock, kHexBlock};
int block_verts(int block);          // vertices per element
int block_keyword(int block);        // libMeshb code
const char* block_name(int block);   // keyword name ("Tetrahedra")
const char* block_element(int block);  // singular ("tetrahedron")
int block_of_keyword(int code);      // -1 if not an element keyword we read
int block_of_name(const std::string& name);
// Name of an element keyword we refuse (high order), else nullptr.
const char* unsupported_keyword(int code);
bool unsupported_name(const std::string& name);

struct ElementBlock {
  bool seen = false;
  std::vector<std::int64_t> verts;  // 1-based, as in the file, stride block_verts
  std::vector<Index> refs;
  std::vector<std::int64_t> where;  // line (ASCII) or byte offset (binary) per element
};

struct MeditData {
  std::string source;
  bool binary = false;
  int dim = 0;
  bool have_vertices = false;
  std::vector<double> coords;  // stride 3
  std::vector<Index> vert_refs;
  ElementBlock blocks[kNumBlocks];
};

MeditData parse_ascii(const std::string& contents, const std::string& source);
MeditData parse_binary(const std::string& contents, const std::string& source);
// ": LINE (end of file)" or ": byte N (end of file)", for errors about a
// section the whole file lacks.
std::string end_of_file(const std::string& contents, bool binary);
// Validates indices (1..nv) and builds the mesh (no adjacency).
Mesh build_mesh(const MeditData& d);

// What a writer emits: 0-based vertex ids per block, with refs.
struct MeditOut {
  std::vector<Index> verts[kNumBlocks];
  std::vector<Index> refs[kNumBlocks];
};
MeditOut collect(const Mesh& m);
void write_ascii(const Mesh& m, const MeditOut& out, const std::string& path);
void write_binary(const Mesh& m, const MeditOut& out, const std::string& path);

// Binary helpers shared with sol.cpp. Integer width follows the version
// (64-bit for version 4), positions are 64-bit from version 3.
struct BinHeader {
  int version = 0;
  bool swap = false;
};
BinHeader read_bin_header(BinaryReader& r);
std::int64_t read_bin_int(BinaryReader& r, int version, const char* what);
std::int64_t read_bin_pos(BinaryReader& r, int version, const char* what);
double read_bin_real(BinaryReader& r, int version, const char* what);
// Reads a count for `what` whose records take `record_bytes` each; rejects
// negative counts and counts the remaining bytes cannot hold.
std::int64_t read_bin_count(BinaryReader& r, int version, std::size_t record_bytes, const char* what);
// ASCII count: non-negative, and at most what the remaining text can hold
// with `fields` numbers per record.
std::int64_t read_text_count(TextReader& t, int fields, const char* what);
Index to_index(std::int64_t v, const char* what, const std::string& where);

}  // namespace lamina::io::medit_detail
