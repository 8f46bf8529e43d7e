// MSH 4.1 sections $Entities, $Nodes, $Elements, for ASCII and binary alike
// (through MshInput). Every count is checked against the bytes left before
// anything is allocated for it.
#include <algorithm>

#include "io/msh_detail.hpp"

namespace lamina::io::msh {
namespace {

void read_entity(MshInput& in, Builder& b, int dim) {
  Pos p = in.pos();
  in.begin_record();
  Index tag = checked_tag(in, in.integer("entity tag"), "entity tag");
  for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) in.real("entity bounding box");
  std::int64_t nphys = in.size("number of physical tags");
  in.check_count(nphys, in.binary() ? 4 : 2, "physical tag");
  for (std::int64_t k = 0; k < nphys; ++k) {
    Index phys = checked_tag(in, in.integer("physical tag"), "physical tag");
    if (k == 0 && !b.entity2phys.emplace(std::make_pair(dim, tag), phys).second)
      in.fail_at(p, cat("duplicate entity tag ", tag, " of dimension ", dim));
  }
  if (dim > 0) {
    std::int64_t nbound = in.size("number of bounding entities");
    in.check_count(nbound, in.binary() ? 4 : 2, "bounding entity");
    for (std::int64_t k = 0; k < nbound; ++k) in.integer("bounding entity tag");
  }
  in.end_record("entity record");
}

struct BlockHeader {
  Pos pos;
  std::int64_t dim, entity, type, count;
};

BlockHeader read_block_header(MshInput& in, const char* third) {
  BlockHeader h;
  h.pos = in.pos();
  in.begin_record();
  h.dim = in.integer("entity dimension");
  h.entity = in.integer("entity tag");
  h.type = in.integer(third);
  h.count = in.size("block size");
  in.end_record("block header");
  if (h.dim < 0 || h.dim > 3) in.fail_at(h.pos, cat("entity dimension must be 0..3, found ", h.dim));
  return h;
}

// Reads the totals line of $Nodes / $Elements; returns (blocks, entries).
std::pair<std::int64_t, std::int64_t> read_totals(MshInput& in, const char* what, std::size_t entry_bytes) {
  Pos p = in.pos();
  in.begin_record();
  std::int64_t blocks = in.size("number of entity blocks");
  std::int64_t total = in.size(what);
  in.size("minimum tag");
  in.size("maximum tag");
  in.end_record("section header line");
  in.check_count(blocks, in.binary() ? 12 + 8 : 8, "entity block", p);
  in.check_count(total, entry_bytes, what, p);
  return {blocks, total};
}

void read_node_block(MshInput& in, Builder& b, const BlockHeader& h, std::int64_t& seen, std::int64_t total) {
  if (h.type != 0 && h.type != 1) in.fail_at(h.pos, cat("parametric flag must be 0 or 1, found ", h.type));
  std::int64_t ncoords = 3 + (h.type ? h.dim : 0);
  in.check_count(h.count, in.binary() ? 8 + 8 * ncoords : 2 + 2 * ncoords, "node", h.pos);
  if (h.count > total - seen)
    in.fail_at(h.pos, cat("node blocks hold more than the ", total, " nodes declared in $Nodes"));
  Index base = b.mesh.num_verts();
  for (std::int64_t i = 0; i < h.count; ++i) {
    in.check_not_marker(i, h.count, "node tag");
    Pos p = in.pos();
    in.begin_record();
    std::int64_t tag = in.size("node tag");
    in.end_record("node tag line");
    if (tag < 1) in.fail_at(p, cat("node tag must be positive, found ", tag));
    if (!b.nodes.insert(tag, base + static_cast<Index>(i))) in.fail_at(p, cat("duplicate node tag ", tag));
  }
  for (std::int64_t i = 0; i < h.count; ++i) {
    in.check_not_marker(i, h.count, "node coordinate line");
    in.begin_record();
    Vec3 x;
    for (double& c : x) c = in.real("node coordinate");
    for (std::int64_t k = 3; k < ncoords; ++k) in.real("node parametric coordinate");
    in.end_record("node coordinate line");
    b.mesh.add_vertex(x);
  }
  seen += h.count;
}

void read_element_block(MshInput& in, Builder& b, const BlockHeader& h, std::int64_t& seen, std::int64_t total) {
  int type = static_cast<int>(h.type);
  int npe = gmsh_num_nodes(type);
  if (npe == 0 || h.type != type) in.fail_at(h.pos, cat("unsupported element type ", h.type));
  if (gmsh_dim(type) != h.dim)
    in.fail_at(h.pos, cat("element type ", type, " in a block of entity dimension ", h.dim));
  in.check_count(h.count, in.binary() ? 8 * (1 + npe) : 2 * (1 + npe), "element", h.pos);
  if (h.count > total - seen)
    in.fail_at(h.pos, cat("element blocks hold more than the ", total, " elements declared in $Elements"));
  Index tag = b.tag_of(static_cast<int>(h.dim), checked_tag(in, h.entity, "entity tag"));
  std::int64_t nodes[kGmshMaxNodes];
  for (std::int64_t i = 0; i < h.count; ++i) {
    in.check_not_marker(i, h.count, "element");
    Pos p = in.pos();
    in.begin_record();
    const std::int64_t element_tag = in.size("element tag");
    for (int k = 0; k < npe; ++k) nodes[k] = in.size("element node tag");
    in.end_record("element line");
    b.add_element(in, p, type, nodes, tag, element_tag);
  }
  seen += h.count;
}

}  // namespace

void read_entities4(MshInput& in, Builder& b) {
  std::int64_t counts[4];
  Pos p = in.pos();
  in.begin_record();
  for (auto& c : counts) c = in.size("number of entities");
  in.end_record("entity counts line");
  for (int dim = 0; dim < 4; ++dim) {
    in.check_count(counts[dim], in.binary() ? 36 : 10, "entity", p);
    for (std::int64_t i = 0; i < counts[dim]; ++i) read_entity(in, b, dim);
  }
}

void read_nodes4(MshInput& in, Builder& b) {
  auto [blocks, total] = read_totals(in, "node", in.binary() ? 32 : 8);
  Pos start = in.pos();
  b.nodes.reserve_dense(total);
  std::int64_t seen = 0;
  for (std::int64_t k = 0; k < blocks; ++k) {
    in.check_not_marker(k, blocks, "node block");
    read_node_block(in, b, read_block_header(in, "parametric flag"), seen, total);
  }
  if (seen != total) in.fail_at(start, cat("node blocks hold ", seen, " nodes but $Nodes declares ", total));
}

void read_elements4(MshInput& in, Builder& b) {
  auto [blocks, total] = read_totals(in, "element", in.binary() ? 16 : 4);
  Pos start = in.pos();
  std::int64_t seen = 0;
  for (std::int64_t k = 0; k < blocks; ++k) {
    in.check_not_marker(k, blocks, "element block");
    read_element_block(in, b, read_block_header(in, "element type"), seen, total);
  }
  if (seen != total) in.fail_at(start, cat("element blocks hold ", seen, " elements but $Elements declares ", total));
}

}  // namespace lamina::io::msh
