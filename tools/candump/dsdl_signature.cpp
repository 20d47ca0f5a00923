#include "tools/candump/dsdl_signature.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>

#include "firmware/protocol/crc.hpp"

namespace windhover::tools::dsdl {
namespace {

namespace fs = std::filesystem;

// ---- small text helpers

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n\f\v");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r\n\f\v");
  return std::string(text.substr(first, last - first + 1U));
}

std::vector<std::string> split_whitespace(std::string_view text) {
  std::vector<std::string> tokens;
  std::istringstream stream{std::string(text)};
  std::string token;
  while (stream >> token) {
    tokens.push_back(token);
  }
  return tokens;
}

std::vector<std::string> split(std::string_view text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0U;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.emplace_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) {
      return parts;
    }
    start = end + 1U;
  }
}

// Python's str.replace: one left-to-right pass over non-overlapping occurrences.
std::string replace_all_once(const std::string& text, std::string_view from, std::string_view to) {
  std::string result;
  std::size_t start = 0U;
  while (true) {
    const std::size_t found = text.find(from, start);
    if (found == std::string::npos) {
      result.append(text, start, std::string::npos);
      return result;
    }
    result.append(text, start, found - start);
    result.append(to);
    start = found + from.size();
  }
}

bool is_identifier(std::string_view text) {
  if (text.empty() || !(std::isalpha(static_cast<unsigned char>(text[0])) != 0 || text[0] == '_')) {
    return false;
  }
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; });
}

std::optional<std::size_t> parse_size(std::string_view text) {
  std::size_t value = 0U;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty()) {
    return std::nullopt;
  }
  return value;
}

/// ceil(log2(max_length + 1)): width of a dynamic array's length prefix.
std::size_t length_prefix_bits(std::size_t max_length) {
  std::size_t bits = 0U;
  while ((std::size_t{1} << bits) <= max_length) {
    ++bits;
  }
  return bits;
}

// ---- the parsed model

enum class ArrayMode { kNone, kStatic, kDynamic };

struct Field {
  std::string normalized;  // the line this field contributes to the normalised definition
  bool is_void{false};
  ArrayMode array{ArrayMode::kNone};
  std::size_t max_bits{0};
  std::size_t min_bits{0};
  std::size_t min_wire_bits{0};                   // shortest encoding when not tail-optimised
  std::size_t element_min_bits{0};                // for the TAO rule
  std::optional<std::uint64_t> nested_signature;  // nested type (or array of one)
};

struct Section {
  bool is_union{false};
  std::vector<Field> fields;
};

StructLayout layout_of(const Section& section, bool top_level) {
  StructLayout layout;
  if (section.fields.empty()) {
    return layout;
  }
  if (section.is_union) {
    // Tag of max(ceil(log2(n)), 1) bits, then exactly one field (pydronecan).
    const std::size_t tag_bits = std::max<std::size_t>(length_prefix_bits(section.fields.size() - 1U), 1U);
    std::size_t max_bits = 0U;
    std::size_t min_bits = SIZE_MAX;
    std::size_t min_wire_bits = SIZE_MAX;
    for (const Field& field : section.fields) {
      max_bits = std::max(max_bits, field.max_bits);
      min_bits = std::min(min_bits, field.min_bits);
      min_wire_bits = std::min(min_wire_bits, field.min_wire_bits);
    }
    layout.max_bits = tag_bits + max_bits;
    layout.min_bits = tag_bits + min_bits;
    layout.min_payload_bytes = (tag_bits + min_wire_bits + 7U) / 8U;
    return layout;
  }
  std::size_t min_wire_bits = 0U;
  for (std::size_t i = 0; i < section.fields.size(); ++i) {
    const Field& field = section.fields[i];
    layout.max_bits += field.max_bits;
    layout.min_bits += field.min_bits;
    const bool tail_optimized = top_level && i + 1U == section.fields.size() && field.array == ArrayMode::kDynamic &&
                                field.element_min_bits >= 8U;
    min_wire_bits += tail_optimized ? 0U : field.min_wire_bits;
  }
  layout.min_payload_bytes = (min_wire_bits + 7U) / 8U;
  return layout;
}

// Shortest encoding of a struct when nested (never tail-optimised), in bits.
std::size_t nested_min_wire_bits(const Section& section) {
  if (section.is_union) {
    const std::size_t tag_bits = std::max<std::size_t>(length_prefix_bits(section.fields.size() - 1U), 1U);
    std::size_t min_wire_bits = SIZE_MAX;
    for (const Field& field : section.fields) {
      min_wire_bits = std::min(min_wire_bits, field.min_wire_bits);
    }
    return section.fields.empty() ? 0U : tag_bits + min_wire_bits;
  }
  std::size_t bits = 0U;
  for (const Field& field : section.fields) {
    bits += field.min_wire_bits;
  }
  return bits;
}

std::uint64_t crc64_of(std::string_view text) {
  dronecan::Crc64We crc;
  for (const char c : text) {
    crc.add(static_cast<std::uint8_t>(c));
  }
  return crc.value();
}

}  // namespace

NamespaceSet::NamespaceSet(std::vector<std::filesystem::path> root_namespace_dirs) {
  for (auto& root : root_namespace_dirs) {
    std::error_code error;
    const fs::path canonical = fs::canonical(root, error);
    if (error || !fs::is_directory(canonical)) {
      throw DsdlError("not a directory: " + root.string());
    }
    if (!is_identifier(canonical.filename().string())) {
      throw DsdlError("root namespace directory name is not an identifier: " + root.string());
    }
    roots_.push_back(canonical);
  }
}

NamespaceSet NamespaceSet::from_dsdl_dir(const std::filesystem::path& dsdl_dir) {
  std::vector<fs::path> roots;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dsdl_dir, error)) {
    if (entry.is_directory() && is_identifier(entry.path().filename().string())) {
      roots.push_back(entry.path());
    }
  }
  if (error) {
    throw DsdlError("cannot read DSDL directory " + dsdl_dir.string() + ": " + error.message());
  }
  std::sort(roots.begin(), roots.end());
  return NamespaceSet(std::move(roots));
}

NamespaceSet::Located NamespaceSet::locate(const std::string& full_name) const {
  const std::vector<std::string> parts = split(full_name, '.');
  if (parts.size() < 2U || !std::all_of(parts.begin(), parts.end(), is_identifier)) {
    throw DsdlError("not a full DSDL type name: '" + full_name + "'");
  }
  for (const fs::path& root : roots_) {
    if (root.filename() != parts.front()) {
      continue;
    }
    fs::path directory = root;
    for (std::size_t i = 1; i + 1U < parts.size(); ++i) {
      directory /= parts[i];
    }
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(directory, error)) {
      const std::vector<std::string> name_parts = split(entry.path().filename().string(), '.');
      if (!entry.is_regular_file() || name_parts.back() != "uavcan") {
        continue;
      }
      if (name_parts.size() == 2U && name_parts[0] == parts.back()) {
        return {entry.path(), full_name, std::nullopt};
      }
      if (name_parts.size() == 3U && name_parts[1] == parts.back()) {
        const std::optional<std::size_t> id = parse_size(name_parts[0]);
        if (!id || *id > 0xFFFFU) {
          throw DsdlError("bad default data type id in file name " + entry.path().string());
        }
        return {entry.path(), full_name, static_cast<std::uint16_t>(*id)};
      }
    }
  }
  throw DsdlError("type not found: " + full_name);
}

const TypeInfo& NamespaceSet::type(const std::string& full_name) {
  if (const auto found = cache_.find(full_name); found != cache_.end()) {
    return found->second;
  }
  if (in_progress_.count(full_name) != 0U) {
    throw DsdlError("recursive type definition: " + full_name);
  }
  in_progress_.insert(full_name);
  TypeInfo info = parse(locate(full_name));
  in_progress_.erase(full_name);
  return cache_.emplace(full_name, std::move(info)).first->second;
}

const TypeInfo& NamespaceSet::type_of_file(const std::filesystem::path& file) {
  std::error_code error;
  const fs::path canonical = fs::canonical(file, error);
  if (error) {
    throw DsdlError("cannot open " + file.string());
  }
  for (const fs::path& root : roots_) {
    const fs::path relative = canonical.lexically_relative(root);
    if (relative.empty() || *relative.begin() == "..") {
      continue;
    }
    std::string full_name = root.filename().string();
    for (const auto& component : relative.parent_path()) {
      full_name.append(".").append(component.string());
    }
    const std::vector<std::string> name_parts = split(canonical.filename().string(), '.');
    if (name_parts.size() < 2U || name_parts.size() > 3U || name_parts.back() != "uavcan") {
      throw DsdlError("not a DSDL file name ([id.]Name.uavcan): " + file.string());
    }
    full_name.append(".").append(name_parts[name_parts.size() - 2U]);
    return type(full_name);
  }
  throw DsdlError(file.string() + " is not inside any root namespace (use --root or --dsdl-dir)");
}

TypeInfo NamespaceSet::parse(const Located& located) {
  std::ifstream input(located.file);
  if (!input) {
    throw DsdlError("cannot open " + located.file.string());
  }
  const std::string namespace_name = located.full_name.substr(0, located.full_name.rfind('.'));
  std::vector<Section> sections(1);
  std::string raw_line;
  std::size_t line_number = 0U;
  const auto fail = [&](const std::string& message) {
    throw DsdlError(located.file.string() + ":" + std::to_string(line_number) + ": " + message);
  };

  while (std::getline(input, raw_line)) {
    ++line_number;
    const std::string line = trim(std::string_view(raw_line).substr(0, raw_line.find('#')));
    if (line.empty()) {
      continue;
    }
    if (line == "---") {
      if (sections.size() == 2U) {
        fail("second service response marker");
      }
      sections.emplace_back();
      continue;
    }
    if (line.front() == '@') {
      if (line != "@union") {
        fail("unsupported directive '" + line + "'");
      }
      if (!sections.back().fields.empty()) {
        fail("@union must come before the fields");
      }
      sections.back().is_union = true;
      continue;
    }
    std::vector<std::string> tokens = split_whitespace(line);
    std::string cast_mode = "saturated";
    bool explicit_cast = false;
    if (tokens[0] == "saturated" || tokens[0] == "truncated") {
      cast_mode = tokens[0];
      explicit_cast = true;
      tokens.erase(tokens.begin());
      if (tokens.empty()) {
        fail("cast mode without a type");
      }
    }
    const std::string type_token = tokens[0];
    // A constant has '=' after the type token (the type token itself may hold "<=").
    if (line.find('=', line.find(type_token) + type_token.size()) != std::string::npos) {
      continue;  // constants do not take part in the signature or the layout
    }

    // Split "base[...]" into base and array suffix.
    std::string base = type_token;
    Field field;
    std::size_t array_size = 0U;
    if (const std::size_t bracket = type_token.find('['); bracket != std::string::npos) {
      if (type_token.back() != ']') {
        fail("bad array syntax '" + type_token + "'");
      }
      base = type_token.substr(0, bracket);
      std::string inside = type_token.substr(bracket + 1U, type_token.size() - bracket - 2U);
      bool exclusive = false;
      if (inside.rfind("<=", 0) == 0) {
        field.array = ArrayMode::kDynamic;
        inside = inside.substr(2);
      } else if (inside.rfind('<', 0) == 0) {
        field.array = ArrayMode::kDynamic;
        exclusive = true;
        inside = inside.substr(1);
      } else {
        field.array = ArrayMode::kStatic;
      }
      const std::optional<std::size_t> size = parse_size(inside);
      if (!size || *size == 0U || (exclusive && *size < 2U)) {
        fail("bad array size in '" + type_token + "'");
      }
      array_size = exclusive ? *size - 1U : *size;
    }

    // The element type.
    std::string element_normalized;
    std::size_t element_max_bits = 0U;
    std::size_t element_min_bits = 0U;
    std::size_t element_min_wire_bits = 0U;
    const auto primitive_bits = [&](std::string_view prefix) -> std::optional<std::size_t> {
      if (base.rfind(prefix, 0) != 0) {
        return std::nullopt;
      }
      return parse_size(std::string_view(base).substr(prefix.size()));
    };
    if (base == "bool") {
      element_normalized = cast_mode + " bool";
      element_max_bits = 1U;
    } else if (const auto uint_bits = primitive_bits("uint"); uint_bits) {
      if (*uint_bits < 1U || *uint_bits > 64U) fail("bad bit length in '" + base + "'");
      element_normalized = cast_mode + " " + base;
      element_max_bits = *uint_bits;
    } else if (const auto int_bits = primitive_bits("int"); int_bits) {
      if (*int_bits < 2U || *int_bits > 64U) fail("bad bit length in '" + base + "'");
      element_normalized = cast_mode + " " + base;
      element_max_bits = *int_bits;
    } else if (const auto float_bits = primitive_bits("float"); float_bits) {
      if (*float_bits != 16U && *float_bits != 32U && *float_bits != 64U) {
        fail("bad bit length in '" + base + "'");
      }
      element_normalized = cast_mode + " " + base;
      element_max_bits = *float_bits;
    } else if (const auto void_bits = primitive_bits("void"); void_bits) {
      if (*void_bits < 1U || *void_bits > 64U || field.array != ArrayMode::kNone || explicit_cast) {
        fail("bad void field '" + line + "'");
      }
      field.is_void = true;
      element_normalized = base;
      element_max_bits = *void_bits;
    } else {
      if (explicit_cast) {
        fail("cast mode on a nested type");
      }
      const std::string nested_name = base.find('.') == std::string::npos ? namespace_name + "." + base : base;
      const TypeInfo& nested = type(nested_name);
      if (nested.service) {
        fail("a service type cannot be a field: " + nested_name);
      }
      element_normalized = nested.full_name;
      element_max_bits = nested.message_or_request.max_bits;
      element_min_bits = nested.message_or_request.min_bits;
      element_min_wire_bits = nested.nested_min_wire_bits;
      field.nested_signature = nested.data_type_signature;
    }
    if (element_min_bits == 0U && !field.nested_signature) {
      element_min_bits = element_max_bits;  // primitives and void have a fixed size
      element_min_wire_bits = element_max_bits;
    }

    // The field.
    if (field.is_void) {
      if (tokens.size() != 1U) fail("void fields have no name");
      field.normalized = element_normalized;
    } else {
      if (tokens.size() != 2U || !is_identifier(tokens[1])) {
        fail("expected '<type> <name>' in '" + line + "'");
      }
      field.normalized = element_normalized;
      if (field.array == ArrayMode::kStatic) {
        field.normalized += "[" + std::to_string(array_size) + "]";
      } else if (field.array == ArrayMode::kDynamic) {
        field.normalized += "[<=" + std::to_string(array_size) + "]";
      }
      field.normalized += " " + tokens[1];
    }
    field.element_min_bits = element_min_bits;
    switch (field.array) {
      case ArrayMode::kNone:
        field.max_bits = element_max_bits;
        field.min_bits = element_min_bits;
        field.min_wire_bits = element_min_wire_bits;
        break;
      case ArrayMode::kStatic:
        field.max_bits = array_size * element_max_bits;
        field.min_bits = array_size * element_min_bits;
        field.min_wire_bits = array_size * element_min_wire_bits;
        break;
      case ArrayMode::kDynamic:
        field.max_bits = length_prefix_bits(array_size) + array_size * element_max_bits;
        field.min_bits = 0U;
        field.min_wire_bits = length_prefix_bits(array_size);
        break;
    }
    sections.back().fields.push_back(std::move(field));
  }

  // Normalised definition, assembled like pydronecan's get_dsdl_signature_source_definition().
  const auto joined = [](const Section& section) {
    std::string text = section.is_union ? "\n@union\n" : "";
    for (std::size_t i = 0; i < section.fields.size(); ++i) {
      text += (i == 0U ? "" : "\n") + section.fields[i].normalized;
    }
    return text + "\n";
  };
  std::string text = located.full_name + "\n" + joined(sections[0]);
  if (sections.size() == 2U) {
    text += "\n---\n" + joined(sections[1]);
  }
  text = replace_all_once(replace_all_once(trim(text), "\n\n\n", "\n"), "\n\n", "\n");

  TypeInfo info;
  info.full_name = located.full_name;
  info.default_data_type_id = located.default_data_type_id;
  info.service = sections.size() == 2U;
  info.normalized_definition = text;
  info.dsdl_signature = crc64_of(text);
  info.source_file = located.file;
  dronecan::Crc64We signature = dronecan::Crc64We::extending(info.dsdl_signature);
  for (const Section& section : sections) {
    for (const Field& field : section.fields) {
      if (field.nested_signature) {
        const std::uint64_t current = signature.value();
        signature.add_u64_le(*field.nested_signature);
        signature.add_u64_le(current);
      }
    }
  }
  info.data_type_signature = signature.value();
  info.message_or_request = layout_of(sections[0], true);
  if (info.service) {
    info.response = layout_of(sections[1], true);
  } else {
    info.nested_min_wire_bits = nested_min_wire_bits(sections[0]);
  }
  return info;
}

}  // namespace windhover::tools::dsdl
