// Every parameter of a table into a ULog file's definitions section (docs/ulog.md,
// "Parameters"), as PX4 writes its parameters: ULog knows int32_t and float only, so real
// parameters are floats and whole-number, flag and choice parameters int32_t; names are the
// table's ("ctrl.roll.c1"). Call after begin(), before the first data message.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/app/params.hpp"
#include "firmware/log/ulog.hpp"

namespace windhover::ulog {

// Returns how many the sink refused (0: all written). Table is app::ParamTable or a node's own
// table with the same size(), info(i) (name_view(), kind) and value(i), such as the plant's.
template <typename W, typename Table>
std::size_t write_parameters(W& writer, const Table& table) {
  std::size_t refused = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto& p = table.info(i);
    const double v = table.value(i);
    const bool ok = p.kind == app::ParamKind::kReal
                        ? writer.parameter(p.name_view(), static_cast<float>(v))
                        : writer.parameter(p.name_view(), static_cast<std::int32_t>(std::lround(v)));
    if (!ok) ++refused;
  }
  return refused;
}

// The head of every Windhover ULog file's definitions: the header, the information messages
// (key, value pairs) and every parameter of a table. True when all of them were written.
template <typename W, typename Info, typename Table>
bool write_head(W& writer, const Info& info, const Table& table) {
  bool ok = writer.begin(0);
  for (const auto& [key, value] : info) ok = writer.info(key, value) && ok;
  return write_parameters(writer, table) == 0 && ok;
}

}  // namespace windhover::ulog
