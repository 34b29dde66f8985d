// evomotion interp: structural hashes of genomes and controllers.
//
// 64-bit FNV-1a over a fixed little-endian byte encoding of each node, so the
// value depends only on structure (never on pointers, padding or the host's
// byte order) and is the same on every run and machine.
#include <array>
#include <bit>

#include "interp/interp.hpp"

namespace evo {

namespace {

constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL;  ///< FNV-1a 64 offset basis
constexpr uint64_t kFnvPrime = 0x100000001b3ULL;        ///< FNV-1a 64 prime

/// kFnvPrime^k for k = 0..8 (mod 2^64).
constexpr auto kPrimePowers = [] {
  std::array<uint64_t, 9> p{};
  p[0] = 1;
  for (size_t k = 1; k < p.size(); ++k) p[k] = p[k - 1] * kFnvPrime;
  return p;
}();

/// Feeds `bytes` little-endian bytes of `v` into the FNV-1a state `h`. A zero byte's step
/// (h ^= 0; h *= prime) is a multiplication alone, so a value below 256 is one step,
/// (h ^ v) * prime^bytes: the same state in one multiplication where the byte loop makes
/// `bytes` dependent ones (a node's 4-byte length and 2-byte slot are mostly one byte).
void feed(uint64_t& h, uint64_t v, int bytes) {
  if (v < 256) {
    h = (h ^ v) * kPrimePowers[static_cast<size_t>(bytes)];
    return;
  }
  for (int i = 0; i < bytes; ++i) {
    h ^= (v >> (8 * i)) & 0xff;
    h *= kFnvPrime;
  }
}

/// Feeds one node: kind, the field that matters for the kind, and length.
void feed_node(uint64_t& h, const Node& n) {
  feed(h, static_cast<uint64_t>(n.kind), 1);
  switch (n.kind) {
    case NodeKind::Const: feed(h, std::bit_cast<uint64_t>(n.value), 8); break;
    case NodeKind::Input: feed(h, n.slot, 2); break;
    case NodeKind::Apply: feed(h, static_cast<uint64_t>(n.op), 1); break;
  }
  feed(h, n.length, 4);
}

}  // namespace

uint64_t hash(const Genome& g) {
  uint64_t h = kFnvOffset;
  feed(h, g.nodes.size(), 8);
  for (const Node& n : g.nodes) feed_node(h, n);
  return h;
}

uint64_t hash(const Controller& c) {
  uint64_t h = kFnvOffset;
  feed(h, c.dofs.size(), 8);
  for (const std::string& name : c.dofs) {
    feed(h, name.size(), 8);  // length prefix: ("ab","c") differs from ("a","bc")
    for (unsigned char ch : name) feed(h, ch, 1);
  }
  feed(h, c.genomes.size(), 8);
  for (const Genome& g : c.genomes) feed(h, hash(g), 8);
  return h;
}

}  // namespace evo
