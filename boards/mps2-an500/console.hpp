// Line-buffered text output through semihosting (SYS_WRITE0), with the few number formats the
// harness prints. No printf: newlib's stdio needs the heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace windhover::boards::mps2 {

class Console {
 public:
  Console& text(const char* s);
  Console& u64(std::uint64_t value);
  Console& i64(std::int64_t value);
  // Scientific notation with 3 decimals (e.g. 1.234e-07); about 4 significant digits, enough for
  // reports (the comparison itself is done on the floats).
  Console& sci(float value);
  // Fixed point with `decimals` digits after the point.
  Console& fixed(double value, int decimals);
  Console& pad_to(std::size_t column);  // spaces up to this column of the current line
  void end_line();                      // appends '\n' and writes the line

 private:
  void put(char c);
  std::array<char, 256> line_{};
  std::size_t used_{0};
};

}  // namespace windhover::boards::mps2
