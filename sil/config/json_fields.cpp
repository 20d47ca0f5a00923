#include "sil/config/json_fields.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <utility>

namespace windhover::sil {
namespace {

using nlohmann::json;

std::string describe(const json& v) {
  std::string shown;
  switch (v.type()) {
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::null:
      return "null";
    case json::value_t::string:
      shown = "string ";
      break;
    case json::value_t::boolean:
      shown = "boolean ";
      break;
    default:
      shown = "number ";
      break;
  }
  std::string value = v.dump();
  if (value.size() > 40) {
    value = value.substr(0, 37) + "...";
  }
  return shown + value;
}

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// Line and column (1-based) of the character at 0-based `index`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t index) {
  index = std::min(index, text.size());
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(index), '\n'));
  const std::size_t last_newline = index == 0 ? std::string::npos : text.rfind('\n', index - 1);
  const std::size_t column = last_newline == std::string::npos ? index + 1 : index - last_newline;
  return {line, column};
}

// The parser's own explanation, without its "[json.exception...] parse error at line L, column C: " prefix.
std::string parser_detail(const std::string& what) {
  const std::size_t column = what.find("column ");
  const std::size_t colon = column == std::string::npos ? what.find(": ") : what.find(": ", column);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& context) {
  // Duplicate keys: nlohmann keeps the last silently; a config file with a key twice is a mistake.
  struct Level {
    std::set<std::string> keys;
    std::string path;
  };
  std::vector<Level> levels;
  std::string last_key;
  const json::parser_callback_t check = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: {
        std::string path;
        if (!levels.empty()) {
          path = levels.back().path.empty() ? last_key : levels.back().path + "." + last_key;
        }
        levels.push_back(Level{{}, path});
        break;
      }
      case json::parse_event_t::object_end:
        levels.pop_back();
        break;
      case json::parse_event_t::key: {
        last_key = parsed.get<std::string>();
        if (!levels.empty() && !levels.back().keys.insert(last_key).second) {
          const std::string& parent = levels.back().path;
          throw ConfigError(context + ": duplicate key '" + (parent.empty() ? last_key : parent + "." + last_key) +
                            "'");
        }
        break;
      }
      default:
        break;
    }
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const json::parse_error& e) {
    const std::size_t index = e.byte == 0 ? 0 : e.byte - 1;  // e.byte: 1-based, the last character read
    const auto [line, column] = line_column(text, index);
    throw ConfigError(context + ": JSON syntax error at line " + std::to_string(line) + ", column " +
                      std::to_string(column) + ": " + parser_detail(e.what()));
  } catch (const json::exception& e) {
    // Not a parse_error: out_of_range 406, "number overflow parsing '1e999'", a number no double
    // holds (found by tests/fuzz/fuzz_config_*; it used to escape as an unhandled exception).
    const std::string what = e.what();
    const std::size_t bracket = what.find("] ");
    throw ConfigError(
        context + ": JSON number out of range: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)) +
        " (numbers must be within +-1.8e308)");
  }
}

json parse_json_file(const std::filesystem::path& file, const std::string& context) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(context + ": cannot open file: " + (err != 0 ? std::strerror(err) : "unknown error"));
  }
  if (std::filesystem::is_directory(file)) {
    throw ConfigError(context + ": cannot open file: it is a directory");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_json_text(buffer.str(), context);
}

std::string format_number(double value) {
  std::ostringstream s;
  s << std::setprecision(6) << value;
  return s.str();
}

std::string format_issue(const std::string& context, const control::ConfigIssue& issue) {
  const std::string head = context + ": key '" + issue.key + "' = " + format_number(issue.value);
  const std::string range = "[" + format_number(issue.min) + ", " + format_number(issue.max) + "]";
  if (issue.reason == nullptr) {
    return head + " is out of range " + range;
  }
  return head + " " + issue.reason + " (allowed range " + range + ")";
}

JsonFieldReader::JsonFieldReader(const json& document, std::string context, KeyPolicy policy)
    : context_(std::move(context)), policy_(policy) {
  if (!document.is_object()) {
    throw ConfigError(context_ + ": the document must be a JSON object, got " + describe(document));
  }
  flatten(document, "");
}

void JsonFieldReader::flatten(const json& node, const std::string& prefix) {
  for (const auto& [name, value] : node.items()) {
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    if (leaves_.count(path) != 0 || objects_.count(path) != 0) {
      throw ConfigError(context_ + ": key '" + path + "' given twice (nested and dotted)");
    }
    if (value.is_object() && !value.empty()) {
      objects_.insert(path);
      flatten(value, path);
    } else {
      leaves_.emplace(path, &value);
    }
  }
}

const json* JsonFieldReader::lookup(const char* key, const std::string& expected) {
  known_.emplace_back(key);
  if (const auto it = leaves_.find(key); it != leaves_.end()) {
    consumed_.insert(key);
    return it->second;
  }
  if (objects_.count(key) != 0) {
    throw ConfigError(context_ + ": key '" + key + "' must be " + expected + ", got an object");
  }
  if (policy_ == KeyPolicy::kAllRequired) {
    throw ConfigError(context_ + ": missing key '" + key + "' (" + expected + ")");
  }
  return nullptr;
}

void JsonFieldReader::type_error(const char* key, const std::string& expected, const json& got) const {
  throw ConfigError(context_ + ": key '" + key + "' must be " + expected + ", got " + describe(got));
}

void JsonFieldReader::range_error(const control::ConfigIssue& issue) const {
  throw ConfigError(format_issue(context_, issue));
}

void JsonFieldReader::text(const char* key, std::string& field) {
  const json* v = lookup(key, "a string");
  if (v == nullptr) {
    return;
  }
  if (!v->is_string()) {
    type_error(key, "a string", *v);
  }
  field = v->get<std::string>();
}

void JsonFieldReader::finish() const {
  std::vector<std::string> unknown;
  for (const auto& [path, value] : leaves_) {
    if (consumed_.count(path) == 0) {
      unknown.push_back(path);
    }
  }
  if (unknown.empty()) {
    return;
  }
  std::string message = context_ + (unknown.size() == 1 ? ": unknown key " : ": unknown keys ");
  for (std::size_t i = 0; i < unknown.size(); ++i) {
    message += (i == 0 ? "'" : ", '") + unknown[i] + "'";
    std::size_t best = std::string::npos;
    std::string suggestion;
    for (const std::string& k : known_) {
      const std::size_t d = edit_distance(unknown[i], k);
      if (d < best) {
        best = d;
        suggestion = k;
      }
    }
    if (!suggestion.empty() && best <= std::max<std::size_t>(2, suggestion.size() / 4)) {
      message += " (did you mean '" + suggestion + "'?)";
    }
  }
  message += "; known keys: ";
  for (std::size_t i = 0; i < known_.size(); ++i) {
    message += (i == 0 ? "" : ", ") + known_[i];
  }
  throw ConfigError(message);
}

}  // namespace windhover::sil
