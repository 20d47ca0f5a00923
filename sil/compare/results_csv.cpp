#include "sil/compare/results_csv.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>

namespace windhover::sil {
namespace {

void append_double(std::string& out, double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);  // shortest round trip
  out.append(buf.data(), r.ptr);
}

struct ColumnWriter {
  std::string& out;
  bool first{true};

  template <typename T>
  void operator()(const char* /*name*/, const T& value) {
    if (!first) {
      out += ',';
    }
    first = false;
    if constexpr (std::is_same_v<T, std::string>) {
      out += value;
    } else if constexpr (std::is_same_v<T, bool>) {
      out += value ? '1' : '0';
    } else if constexpr (std::is_same_v<T, double>) {
      append_double(out, value);
    } else {
      out += std::to_string(value);
    }
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  while (true) {
    const std::string::size_type comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

struct ColumnReader {
  const std::vector<std::string>& fields;
  const std::string& where;  // "<ctx>:<line>"
  std::size_t column{0};

  template <typename T>
  void operator()(const char* name, T& value) {
    const std::string& text = fields[column++];
    const char* begin = text.data();
    const char* end = begin + text.size();
    bool ok = true;
    if constexpr (std::is_same_v<T, std::string>) {
      value = text;
    } else if constexpr (std::is_same_v<T, bool>) {
      ok = text == "0" || text == "1";
      value = text == "1";
    } else {
      const auto r = std::from_chars(begin, end, value);
      ok = r.ec == std::errc{} && r.ptr == end;
    }
    if (!ok) {
      throw std::runtime_error(where + ": column " + std::to_string(column) + " (" + name + "): cannot read '" + text +
                               "'");
    }
  }
};

}  // namespace

std::string results_csv_header() {
  std::string out;
  bool first = true;
  RunResult dummy;
  for_each_result_column(dummy, [&](const char* name, const auto& /*value*/) {
    out += first ? "" : ",";
    out += name;
    first = false;
  });
  return out;
}

std::string results_csv_row(const RunResult& result) {
  std::string out;
  for_each_result_column(result, ColumnWriter{out});
  return out;
}

std::string results_csv(const std::vector<RunResult>& results) {
  std::string out = results_csv_header() + "\n";
  for (const RunResult& r : results) {
    out += results_csv_row(r) + "\n";
  }
  return out;
}

std::vector<RunResult> parse_results_csv(const std::string& text, const std::string& context) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != results_csv_header()) {
    throw std::runtime_error(context +
                             ":1: not a windhover-compare results.csv (the header differs from this "
                             "version's; was it written by another version?)");
  }
  const std::size_t columns = split(line).size();
  std::vector<RunResult> results;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) {
      continue;
    }
    const std::vector<std::string> fields = split(line);
    const std::string where = context + ":" + std::to_string(line_no);
    if (fields.size() != columns) {
      throw std::runtime_error(where + ": " + std::to_string(fields.size()) + " fields, expected " +
                               std::to_string(columns));
    }
    RunResult r;
    for_each_result_column(r, ColumnReader{fields, where});
    results.push_back(r);
  }
  return results;
}

std::vector<RunResult> read_results_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw std::runtime_error(file.string() + ": cannot open (is it a windhover-compare output folder?)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_results_csv(text.str(), file.string());
}

}  // namespace windhover::sil
