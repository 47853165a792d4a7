#include "rct/params/parameter_blocks.hpp"

#include <algorithm>
#include <stdexcept>

namespace rct {

namespace {

struct BlockList {
  std::vector<BlockDeclaration> blocks;
  bool frozen = false;
};

BlockList& block_list() {
  static BlockList list;
  return list;
}

}  // namespace

bool declare_parameter_block(BlockDeclaration b) {
  BlockList& l = block_list();
  if (l.frozen)
    throw std::logic_error("parameter block '" + b.name + "' declared after the blocks were used");
  for (const BlockDeclaration& o : l.blocks)
    if (o.name == b.name || o.type == b.type || o.order == b.order)
      throw std::logic_error("parameter block '" + b.name + "' clashes with '" + o.name + "'");
  for (const ParameterRow<std::any>& r : b.rows)
    if (r.key.rfind(b.name + ".", 0) != 0)
      throw std::logic_error("parameter '" + r.key + "' is not in block '" + b.name + "'");
  l.blocks.push_back(std::move(b));
  std::sort(l.blocks.begin(), l.blocks.end(),
            [](const BlockDeclaration& x, const BlockDeclaration& y) { return x.order < y.order; });
  return true;
}

const std::vector<BlockDeclaration>& parameter_blocks() {
  BlockList& l = block_list();
  l.frozen = true;
  return l.blocks;
}

ParameterBlocks::ParameterBlocks() {
  for (const BlockDeclaration& b : parameter_blocks()) values_.push_back(b.defaults);
}

std::size_t ParameterBlocks::index_of(std::type_index t) {
  const std::vector<BlockDeclaration>& b = parameter_blocks();
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b[i].type == t) return i;
  throw std::logic_error(std::string("no parameter block holds ") + t.name());
}

}  // namespace rct
