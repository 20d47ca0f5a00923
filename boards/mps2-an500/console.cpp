#include "boards/mps2-an500/console.hpp"

#include <cmath>

#include "boards/mps2-an500/semihosting.hpp"

namespace windhover::boards::mps2 {

void Console::put(char c) {
  if (used_ + 2 >= line_.size()) {  // keep room for '\n' and '\0'
    return;
  }
  line_[used_++] = c;
}

Console& Console::text(const char* s) {
  for (; *s != '\0'; ++s) {
    put(*s);
  }
  return *this;
}

Console& Console::u64(std::uint64_t value) {
  std::array<char, 21> digits{};
  std::size_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + static_cast<int>(value % 10U));
    value /= 10U;
  } while (value != 0U);
  while (n > 0) {
    put(digits[--n]);
  }
  return *this;
}

Console& Console::i64(std::int64_t value) {
  if (value < 0) {
    put('-');
    return u64(static_cast<std::uint64_t>(-(value + 1)) + 1U);
  }
  return u64(static_cast<std::uint64_t>(value));
}

Console& Console::sci(float value) {
  if (std::isnan(value)) {
    return text("nan");
  }
  if (std::isinf(value)) {
    return text(value < 0.0F ? "-inf" : "inf");
  }
  double v = static_cast<double>(value);
  if (v < 0.0) {
    put('-');
    v = -v;
  }
  if (v == 0.0) {
    return text("0.000e+00");
  }
  int exponent = 0;
  while (v >= 10.0) {
    v /= 10.0;
    ++exponent;
  }
  while (v < 1.0) {
    v *= 10.0;
    --exponent;
  }
  auto mantissa = static_cast<std::uint32_t>(std::lround(v * 1000.0));
  if (mantissa >= 10000U) {  // 9.9996 rounds up to 10.000
    mantissa /= 10U;
    ++exponent;
  }
  put(static_cast<char>('0' + static_cast<int>(mantissa / 1000U)));
  put('.');
  put(static_cast<char>('0' + static_cast<int>((mantissa / 100U) % 10U)));
  put(static_cast<char>('0' + static_cast<int>((mantissa / 10U) % 10U)));
  put(static_cast<char>('0' + static_cast<int>(mantissa % 10U)));
  put('e');
  put(exponent < 0 ? '-' : '+');
  const int e = exponent < 0 ? -exponent : exponent;
  put(static_cast<char>('0' + e / 10));
  put(static_cast<char>('0' + e % 10));
  return *this;
}

Console& Console::fixed(double value, int decimals) {
  if (value < 0.0) {
    put('-');
    value = -value;
  }
  double scale = 1.0;
  for (int i = 0; i < decimals; ++i) {
    scale *= 10.0;
  }
  const auto scaled = static_cast<std::uint64_t>(std::llround(value * scale));
  const auto whole = static_cast<std::uint64_t>(static_cast<double>(scaled) / scale);
  u64(whole);
  if (decimals > 0) {
    put('.');
    std::uint64_t frac = scaled - static_cast<std::uint64_t>(static_cast<double>(whole) * scale);
    std::array<char, 20> digits{};
    for (int i = decimals - 1; i >= 0; --i) {
      digits[static_cast<std::size_t>(i)] = static_cast<char>('0' + static_cast<int>(frac % 10U));
      frac /= 10U;
    }
    for (int i = 0; i < decimals; ++i) {
      put(digits[static_cast<std::size_t>(i)]);
    }
  }
  return *this;
}

Console& Console::pad_to(std::size_t column) {
  while (used_ < column) {
    put(' ');
  }
  return *this;
}

void Console::end_line() {
  line_[used_++] = '\n';
  line_[used_] = '\0';
  write0(line_.data());
  used_ = 0;
}

}  // namespace windhover::boards::mps2
