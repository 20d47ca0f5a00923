#include "tools/candump/dsdl_signature.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>
#include <utility>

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

// ---- parsing one definition file
//
// A .uavcan file is a list of lines; after the comment ('#' to the end) is cut and the rest
// trimmed, each non-empty line is one of:
//   ---                              the service response marker (request fields before it)
//   @union                           a directive; the only one DSDL v0 has that we accept
//   [cast] <type> <name> = <value>   a constant (skipped: not part of signature or layout)
//   [cast] <type> <name>             a field; <type> is <element>[<array suffix>]
//   voidN                            padding
// DefinitionParser has one method per grammar element. A field's checks run in a fixed order
// (cast mode, array suffix, element type, then name), which decides the error reported when a
// line has several faults; tests/protocol/dsdl_signature_test.cpp and tests/cli/bad_input.tsv
// pin those messages.

// A field's array suffix, "[N]", "[<=N]" or "[<N]"; size is the maximum ("[<N]" is "[<=N-1]").
struct ArraySuffix {
  ArrayMode mode{ArrayMode::kNone};
  std::size_t size{0};
};

// A field's element type: its normalised text and sizes (of one element, not of the array).
struct ElementType {
  std::string normalized;
  std::size_t max_bits{0};
  std::size_t min_bits{0};
  std::size_t min_wire_bits{0};
  bool is_void{false};
  std::optional<std::uint64_t> nested_signature;
};

class DefinitionParser {
 public:
  // file: for error messages; namespace_name: where unqualified nested type names are looked up;
  // types: resolves nested types (and so parses their files first).
  DefinitionParser(NamespaceSet& types, const fs::path& file, std::string namespace_name)
      : types_(types), file_(file), namespace_name_(std::move(namespace_name)) {}

  // Every line of the definition; returns the request (or message) section and, for a service,
  // the response section.
  std::vector<Section> parse(std::istream& input) {
    std::string raw_line;
    while (std::getline(input, raw_line)) {
      ++line_number_;
      const std::string line = trim(std::string_view(raw_line).substr(0, raw_line.find('#')));
      if (!line.empty()) {
        parse_line(line);
      }
    }
    return std::move(sections_);
  }

 private:
  // Every error names file:line, the line being the one just read.
  [[noreturn]] void fail(const std::string& message) const {
    throw DsdlError(file_.string() + ":" + std::to_string(line_number_) + ": " + message);
  }

  // One non-empty line: which of the grammar's line kinds it is.
  void parse_line(const std::string& line) {
    if (line == "---") {
      parse_response_marker();
    } else if (line.front() == '@') {
      parse_directive(line);
    } else {
      parse_attribute(line);
    }
  }

  // "---": the fields after it are a service's response. A definition has at most two sections.
  void parse_response_marker() {
    if (sections_.size() == 2U) {
      fail("second service response marker");
    }
    sections_.emplace_back();
  }

  // "@union": the section's fields share one tagged slot. It must precede the section's fields
  // (constants before it are fine: they are not fields).
  void parse_directive(const std::string& line) {
    if (line != "@union") {
      fail("unsupported directive '" + line + "'");
    }
    if (!sections_.back().fields.empty()) {
      fail("@union must come before the fields");
    }
    sections_.back().is_union = true;
  }

  // A constant or a field: an optional cast mode, a type token, then the rest.
  void parse_attribute(const std::string& line) {
    std::vector<std::string> tokens = split_whitespace(line);
    const auto [cast_mode, explicit_cast] = take_cast_mode(tokens);
    const std::string type_token = tokens[0];
    // A constant has '=' after the type token (the type token itself may hold "<=").
    if (line.find('=', line.find(type_token) + type_token.size()) != std::string::npos) {
      return;  // constants do not take part in the signature or the layout
    }
    parse_field(line, tokens, cast_mode, explicit_cast);
  }

  // The optional leading "saturated" / "truncated", removed from tokens. Primitives without one
  // are saturated (their normalised line always names the cast mode).
  std::pair<std::string, bool> take_cast_mode(std::vector<std::string>& tokens) const {
    if (tokens[0] != "saturated" && tokens[0] != "truncated") {
      return {"saturated", false};
    }
    std::string cast_mode = tokens[0];
    tokens.erase(tokens.begin());
    if (tokens.empty()) {
      fail("cast mode without a type");
    }
    return {cast_mode, true};
  }

  // A field: its type token (tokens[0]) split into element type and array suffix, then its name
  // (tokens[1]; padding has none), then its sizes. The element type is resolved before the name
  // is checked, so a missing nested type is reported as such.
  void parse_field(const std::string& line, const std::vector<std::string>& tokens, const std::string& cast_mode,
                   bool explicit_cast) {
    const std::string& type_token = tokens[0];
    std::string base = type_token;
    const ArraySuffix array = parse_array_suffix(type_token, base);
    const ElementType element = parse_element_type(base, line, cast_mode, explicit_cast, array.mode);
    Field field;
    field.array = array.mode;
    field.is_void = element.is_void;
    field.nested_signature = element.nested_signature;
    field.normalized = normalized_field(line, tokens, element, array);
    set_sizes(field, element, array);
    sections_.back().fields.push_back(std::move(field));
  }

  // "base[...]": sets base to the part before '[' and returns the suffix; no '[' is not an array.
  // "[<N]" needs N >= 2 (it holds at most N-1 elements, and an array holds at least one).
  ArraySuffix parse_array_suffix(const std::string& type_token, std::string& base) const {
    ArraySuffix array;
    const std::size_t bracket = type_token.find('[');
    if (bracket == std::string::npos) {
      return array;
    }
    if (type_token.back() != ']') {
      fail("bad array syntax '" + type_token + "'");
    }
    base = type_token.substr(0, bracket);
    std::string inside = type_token.substr(bracket + 1U, type_token.size() - bracket - 2U);
    bool exclusive = false;
    if (inside.rfind("<=", 0) == 0) {
      array.mode = ArrayMode::kDynamic;
      inside = inside.substr(2);
    } else if (inside.rfind('<', 0) == 0) {
      array.mode = ArrayMode::kDynamic;
      exclusive = true;
      inside = inside.substr(1);
    } else {
      array.mode = ArrayMode::kStatic;
    }
    const std::optional<std::size_t> size = parse_size(inside);
    if (!size || *size == 0U || (exclusive && *size < 2U)) {
      fail("bad array size in '" + type_token + "'");
    }
    array.size = exclusive ? *size - 1U : *size;
    return array;
  }

  // The element type: a primitive (bool, uintN, intN, floatN), padding (voidN) or, failing
  // those, a nested type by name. Primitives and padding have a fixed size, so min = max.
  ElementType parse_element_type(const std::string& base, const std::string& line, const std::string& cast_mode,
                                 bool explicit_cast, ArrayMode array) {
    std::optional<ElementType> primitive = parse_primitive(base, line, cast_mode, explicit_cast, array);
    ElementType element = primitive ? std::move(*primitive) : resolve_nested(base, explicit_cast);
    if (element.min_bits == 0U && !element.nested_signature) {
      element.min_bits = element.max_bits;  // primitives and void have a fixed size
      element.min_wire_bits = element.max_bits;
    }
    return element;
  }

  // bool, uintN (1-64), intN (2-64), floatN (16, 32, 64), voidN (1-64, no array, no cast mode).
  // A name that merely starts like one ("uintX") is not a primitive: nullopt, tried as nested.
  std::optional<ElementType> parse_primitive(const std::string& base, const std::string& line,
                                             const std::string& cast_mode, bool explicit_cast, ArrayMode array) const {
    const auto primitive_bits = [&](std::string_view prefix) -> std::optional<std::size_t> {
      if (base.rfind(prefix, 0) != 0) {
        return std::nullopt;
      }
      return parse_size(std::string_view(base).substr(prefix.size()));
    };
    ElementType element;
    if (base == "bool") {
      element.normalized = cast_mode + " bool";
      element.max_bits = 1U;
    } else if (const auto uint_bits = primitive_bits("uint"); uint_bits) {
      if (*uint_bits < 1U || *uint_bits > 64U) fail("bad bit length in '" + base + "'");
      element.normalized = cast_mode + " " + base;
      element.max_bits = *uint_bits;
    } else if (const auto int_bits = primitive_bits("int"); int_bits) {
      if (*int_bits < 2U || *int_bits > 64U) fail("bad bit length in '" + base + "'");
      element.normalized = cast_mode + " " + base;
      element.max_bits = *int_bits;
    } else if (const auto float_bits = primitive_bits("float"); float_bits) {
      if (*float_bits != 16U && *float_bits != 32U && *float_bits != 64U) {
        fail("bad bit length in '" + base + "'");
      }
      element.normalized = cast_mode + " " + base;
      element.max_bits = *float_bits;
    } else if (const auto void_bits = primitive_bits("void"); void_bits) {
      if (*void_bits < 1U || *void_bits > 64U || array != ArrayMode::kNone || explicit_cast) {
        fail("bad void field '" + line + "'");
      }
      element.is_void = true;
      element.normalized = base;
      element.max_bits = *void_bits;
    } else {
      return std::nullopt;
    }
    return element;
  }

  // A nested type: a full name, or a name in this definition's namespace. It is parsed (and
  // cached) by the NamespaceSet; its data type signature feeds this type's (dsdl_signature.hpp,
  // step 3).
  ElementType resolve_nested(const std::string& base, bool explicit_cast) const {
    if (explicit_cast) {
      fail("cast mode on a nested type");
    }
    const std::string nested_name = base.find('.') == std::string::npos ? namespace_name_ + "." + base : base;
    const TypeInfo& nested = types_.type(nested_name);
    if (nested.service) {
      fail("a service type cannot be a field: " + nested_name);
    }
    ElementType element;
    element.normalized = nested.full_name;
    element.max_bits = nested.message_or_request.max_bits;
    element.min_bits = nested.message_or_request.min_bits;
    element.min_wire_bits = nested.nested_min_wire_bits;
    element.nested_signature = nested.data_type_signature;
    return element;
  }

  // The field's line of the normalised definition (dsdl_signature.hpp, step 1): padding is
  // "voidN" alone; any other field needs exactly one identifier after the type, and its line is
  // "<element>[<array>] <name>" with the array written "[N]" or "[<=N]".
  std::string normalized_field(const std::string& line, const std::vector<std::string>& tokens,
                               const ElementType& element, const ArraySuffix& array) const {
    if (element.is_void) {
      if (tokens.size() != 1U) fail("void fields have no name");
      return element.normalized;
    }
    if (tokens.size() != 2U || !is_identifier(tokens[1])) {
      fail("expected '<type> <name>' in '" + line + "'");
    }
    std::string normalized = element.normalized;
    if (array.mode == ArrayMode::kStatic) {
      normalized += "[" + std::to_string(array.size) + "]";
    } else if (array.mode == ArrayMode::kDynamic) {
      normalized += "[<=" + std::to_string(array.size) + "]";
    }
    return normalized + " " + tokens[1];
  }

  // Bit lengths of the field as pydronecan computes them (dsdl_signature.hpp): a dynamic array's max
  // counts its length prefix, its min is 0 bits, and its shortest wire encoding is the prefix.
  static void set_sizes(Field& field, const ElementType& element, const ArraySuffix& array) {
    field.element_min_bits = element.min_bits;
    switch (array.mode) {
      case ArrayMode::kNone:
        field.max_bits = element.max_bits;
        field.min_bits = element.min_bits;
        field.min_wire_bits = element.min_wire_bits;
        break;
      case ArrayMode::kStatic:
        field.max_bits = array.size * element.max_bits;
        field.min_bits = array.size * element.min_bits;
        field.min_wire_bits = array.size * element.min_wire_bits;
        break;
      case ArrayMode::kDynamic:
        field.max_bits = length_prefix_bits(array.size) + array.size * element.max_bits;
        field.min_bits = 0U;
        field.min_wire_bits = length_prefix_bits(array.size);
        break;
    }
  }

  NamespaceSet& types_;
  const fs::path& file_;
  std::string namespace_name_;
  std::vector<Section> sections_ = std::vector<Section>(1);
  std::size_t line_number_{0};
};

// The normalised definition (dsdl_signature.hpp, step 1), assembled like pydronecan's
// get_dsdl_signature_source_definition(): the full name, each section's field lines ("@union"
// first in a union), "---" between request and response, then blank lines collapsed.
std::string normalized_definition(const std::string& full_name, const std::vector<Section>& sections) {
  const auto joined = [](const Section& section) {
    std::string text = section.is_union ? "\n@union\n" : "";
    for (std::size_t i = 0; i < section.fields.size(); ++i) {
      text += (i == 0U ? "" : "\n") + section.fields[i].normalized;
    }
    return text + "\n";
  };
  std::string text = full_name + "\n" + joined(sections[0]);
  if (sections.size() == 2U) {
    text += "\n---\n" + joined(sections[1]);
  }
  return replace_all_once(replace_all_once(trim(text), "\n\n\n", "\n"), "\n\n", "\n");
}

// The data type signature (dsdl_signature.hpp, step 3): the CRC extended from dsdl_signature by
// each nested field's signature and the CRC value before it, request fields before response
// fields.
std::uint64_t data_type_signature(std::uint64_t dsdl_signature, const std::vector<Section>& sections) {
  dronecan::Crc64We signature = dronecan::Crc64We::extending(dsdl_signature);
  for (const Section& section : sections) {
    for (const Field& field : section.fields) {
      if (field.nested_signature) {
        const std::uint64_t current = signature.value();
        signature.add_u64_le(*field.nested_signature);
        signature.add_u64_le(current);
      }
    }
  }
  return signature.value();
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

// Reads the file (DefinitionParser), then derives what TypeInfo holds from its sections.
TypeInfo NamespaceSet::parse(const Located& located) {
  std::ifstream input(located.file);
  if (!input) {
    throw DsdlError("cannot open " + located.file.string());
  }
  const std::string namespace_name = located.full_name.substr(0, located.full_name.rfind('.'));
  const std::vector<Section> sections = DefinitionParser(*this, located.file, namespace_name).parse(input);

  TypeInfo info;
  info.full_name = located.full_name;
  info.default_data_type_id = located.default_data_type_id;
  info.service = sections.size() == 2U;
  info.normalized_definition = normalized_definition(located.full_name, sections);
  info.dsdl_signature = crc64_of(info.normalized_definition);
  info.source_file = located.file;
  info.data_type_signature = data_type_signature(info.dsdl_signature, sections);
  info.message_or_request = layout_of(sections[0], true);
  if (info.service) {
    info.response = layout_of(sections[1], true);
  } else {
    info.nested_min_wire_bits = nested_min_wire_bits(sections[0]);
  }
  return info;
}

}  // namespace windhover::tools::dsdl
