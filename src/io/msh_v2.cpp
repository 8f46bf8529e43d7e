// MSH 2.2 sections $Nodes and $Elements, ASCII and binary. In 2.2 an element
// carries its tags itself: the first is the physical group (0 when none), the
// second the elementary entity.
#include "io/msh_detail.hpp"

namespace lamina::io::msh {
namespace {

void read_node2(MshInput& in, Builder& b) {
  Pos p = in.pos();
  in.begin_record();
  std::int64_t tag = in.integer("node tag");
  Vec3 x;
  for (double& c : x) c = in.real("node coordinate");
  in.end_record("node line");
  if (tag < 1) in.fail_at(p, cat("node tag must be positive, found ", tag));
  if (!b.nodes.insert(tag, b.mesh.num_verts())) in.fail_at(p, cat("duplicate node tag ", tag));
  b.mesh.add_vertex(x);
}

Index tag2(MshInput& in, std::int64_t ntags, const std::int64_t* tags) {
  if (ntags >= 1 && tags[0] != 0) return checked_tag(in, tags[0], "physical tag");
  if (ntags >= 2) return checked_tag(in, tags[1], "elementary tag");
  return 0;
}

void read_element2_ascii(MshInput& in, Builder& b) {
  Pos p = in.pos();
  in.begin_record();
  const std::int64_t number = in.integer("element number");
  std::int64_t type = in.integer("element type");
  std::int64_t ntags = in.integer("number of tags");
  int npe = gmsh_num_nodes(static_cast<int>(type));
  if (npe == 0 || type != static_cast<int>(type)) in.fail_at(p, cat("unsupported element type ", type));
  if (ntags < 0 || ntags > 64) in.fail_at(p, cat("bad number of tags ", ntags));
  std::int64_t tags[2] = {0, 0}, nodes[kGmshMaxNodes];
  for (std::int64_t k = 0; k < ntags; ++k) {
    std::int64_t t = in.integer("element tag");
    if (k < 2) tags[k] = t;
  }
  for (int k = 0; k < npe; ++k) nodes[k] = in.integer("element node tag");
  in.end_record("element line");
  b.add_element(in, p, static_cast<int>(type), nodes, tag2(in, ntags, tags), number);
}

// One binary block: header (type, count, ntags), then count elements.
std::int64_t read_elements2_block(MshInput& in, Builder& b, std::int64_t left) {
  Pos p = in.pos();
  std::int64_t type = in.integer("element type");
  std::int64_t count = in.integer("block size");
  std::int64_t ntags = in.integer("number of tags");
  int npe = gmsh_num_nodes(static_cast<int>(type));
  if (npe == 0) in.fail_at(p, cat("unsupported element type ", type));
  if (ntags < 0 || ntags > 64) in.fail_at(p, cat("bad number of tags ", ntags));
  if (count < 1 || count > left)
    in.fail_at(p, cat("element block size ", count, " inconsistent with the ", left, " elements left"));
  in.check_count(count, 4 * static_cast<std::size_t>(1 + ntags + npe), "element");
  std::int64_t tags[2] = {0, 0}, nodes[kGmshMaxNodes];
  for (std::int64_t i = 0; i < count; ++i) {
    Pos pe = in.pos();
    const std::int64_t number = in.integer("element number");
    for (std::int64_t k = 0; k < ntags; ++k) {
      std::int64_t t = in.integer("element tag");
      if (k < 2) tags[k] = t;
    }
    for (int k = 0; k < npe; ++k) nodes[k] = in.integer("element node tag");
    b.add_element(in, pe, static_cast<int>(type), nodes, tag2(in, ntags, tags), number);
  }
  return count;
}

// Runs body on the text or, for binary files, on a binary input placed
// after the count line; tr ends after the data.
template <typename F>
void run2(TextReader& tr, bool binary, bool swap, F body) {
  if (!binary) {
    TextInput in(tr);
    body(in);
    return;
  }
  BinaryReader br(tr.source(), tr.text(), binary_start(tr), swap);
  BinaryInput in(br, 8);
  in.source = tr.source();
  body(in);
  tr.set_offset(br.offset());
}

}  // namespace

void read_nodes2(TextReader& tr, bool binary, bool swap, Builder& b) {
  TextInput tin(tr);
  std::int64_t n = tin.integer("number of nodes");
  run2(tr, binary, swap, [&](MshInput& in) {
    in.check_count(n, binary ? 28 : 8, "node");
    b.nodes.reserve_dense(n);
    for (std::int64_t i = 0; i < n; ++i) {
      in.check_not_marker(i, n, "node");
      read_node2(in, b);
    }
  });
}

void read_elements2(TextReader& tr, bool binary, bool swap, Builder& b) {
  TextInput tin(tr);
  std::int64_t n = tin.integer("number of elements");
  run2(tr, binary, swap, [&](MshInput& in) {
    in.check_count(n, binary ? 12 : 8, "element");
    if (!binary) {
      for (std::int64_t i = 0; i < n; ++i) {
        in.check_not_marker(i, n, "element");
        read_element2_ascii(in, b);
      }
      return;
    }
    for (std::int64_t left = n; left > 0;) left -= read_elements2_block(in, b, left);
  });
}

}  // namespace lamina::io::msh
