#include "tools/replay/ulog_reader.hpp"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "firmware/log/ulog.hpp"

namespace windhover::replay {

const UlogField* UlogFormat::find(const std::string& field) const {
  for (const UlogField& f : fields) {
    if (f.name == field) return &f;
  }
  return nullptr;
}

std::optional<double> UlogValue::number() const {
  if (type == "float" && bytes.size() == 4) {
    float v = 0.0F;
    std::memcpy(&v, bytes.data(), 4);
    return static_cast<double>(v);
  }
  if (type == "int32_t" && bytes.size() == 4) {
    std::int32_t v = 0;
    std::memcpy(&v, bytes.data(), 4);
    return static_cast<double>(v);
  }
  if (type == "uint32_t" && bytes.size() == 4) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data(), 4);
    return static_cast<double>(v);
  }
  return std::nullopt;
}

std::string UlogValue::text() const { return std::string(bytes.begin(), bytes.end()); }

const UlogFormat* UlogFile::format(const std::string& topic) const {
  const auto it = formats.find(topic);
  return it == formats.end() ? nullptr : &it->second;
}

const std::vector<UlogData>* UlogFile::topic(const std::string& name) const {
  const auto it = data.find(name);
  return it == data.end() ? nullptr : &it->second;
}

namespace {

// "name:type field;type[n] field;..." into a format; false and `why` if it is not one.
bool parse_format(const std::string& text, UlogFormat& f, std::string& why) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    why = "a format message without 'name:'";
    return false;
  }
  f.name = text.substr(0, colon);
  std::size_t at = colon + 1;
  while (at < text.size()) {
    const std::size_t end = text.find(';', at);
    if (end == std::string::npos) {
      why = "format " + f.name + ": a field without its ';'";
      return false;
    }
    const std::string field = text.substr(at, end - at);
    at = end + 1;
    const std::size_t space = field.find(' ');
    if (space == std::string::npos) {
      why = "format " + f.name + ": field '" + field + "' is not 'type name'";
      return false;
    }
    UlogField u;
    u.type = field.substr(0, space);
    u.name = field.substr(space + 1);
    if (const std::size_t open = u.type.find('['); open != std::string::npos) {
      const std::size_t close = u.type.find(']', open);
      if (close == std::string::npos || close == open + 1) {
        why = "format " + f.name + ": field '" + field + "' has a malformed array size";
        return false;
      }
      u.count = 0;
      for (std::size_t i = open + 1; i < close; ++i) {
        if (u.type[i] < '0' || u.type[i] > '9') {
          why = "format " + f.name + ": field '" + field + "' has a malformed array size";
          return false;
        }
        u.count = u.count * 10 + static_cast<std::size_t>(u.type[i] - '0');
      }
      u.type = u.type.substr(0, open);
    }
    u.bytes = ulog::type_bytes(u.type);
    if (u.bytes == 0) {
      why = "format " + f.name + ": field '" + field +
            "' is of a nested type, which this reader does not read (windhover's writer never writes one)";
      return false;
    }
    u.offset = f.bytes;
    f.bytes += u.bytes * u.count;
    f.fields.push_back(u);
  }
  if (f.fields.empty() || f.fields[0].name != "timestamp" || f.fields[0].type != "uint64_t") {
    why = "format " + f.name + " does not begin with 'uint64_t timestamp'";
    return false;
  }
  return true;
}

// An information or parameter message's body: uint8 key length, "type name", the value.
bool parse_keyed(const std::uint8_t* body, std::size_t size, std::size_t body_offset, std::string& name, UlogValue& v) {
  if (size < 1 || body[0] + 1U > size) return false;
  const std::string key(reinterpret_cast<const char*>(body + 1), body[0]);
  const std::size_t space = key.find(' ');
  if (space == std::string::npos) return false;
  v.type = key.substr(0, space);
  name = key.substr(space + 1);
  v.bytes.assign(body + 1 + body[0], body + size);
  v.file_offset = body_offset + 1 + body[0];
  return true;
}

std::string byte_text(std::size_t n) { return "byte " + std::to_string(n); }

}  // namespace

std::optional<UlogFile> parse_ulog(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                   std::string& error) {
  constexpr std::size_t kHeader = 16;
  if (bytes.size() < 7 || std::memcmp(bytes.data(), ulog::kFileMagic.data(), 7) != 0) {
    error = name + " is not a ULog file (it does not begin with the ULog magic 55 4C 6F 67 01 12 35)";
    return std::nullopt;
  }
  if (bytes.size() < kHeader) {
    error = name + " is truncated: the 16-byte header is cut off after " + std::to_string(bytes.size()) + " bytes";
    return std::nullopt;
  }
  UlogFile file;
  std::memcpy(&file.start_us, bytes.data() + 8, sizeof(file.start_us));
  std::map<std::uint16_t, std::string> subscribed;
  std::size_t at = kHeader;
  while (at < bytes.size()) {
    if (bytes.size() - at < ulog::kMessageHeaderBytes) {
      error = name + " is truncated: the message header at " + byte_text(at) + " is cut off (the file ends after " +
              std::to_string(bytes.size()) + " bytes); the writer was stopped in the middle of a message";
      return std::nullopt;
    }
    std::uint16_t size = 0;
    std::memcpy(&size, bytes.data() + at, 2);
    const char type = static_cast<char>(bytes[at + 2]);
    const std::size_t body_at = at + ulog::kMessageHeaderBytes;
    if (bytes.size() - body_at < size) {
      error = name + " is truncated: the '" + std::string(1, type) + "' message at " + byte_text(at) + " needs " +
              std::to_string(size) + " bytes, " + std::to_string(bytes.size() - body_at) +
              " are left; the writer was stopped in the middle of a message";
      return std::nullopt;
    }
    const std::uint8_t* body = bytes.data() + body_at;
    const std::string where = " (the '" + std::string(1, type) + "' message at " + byte_text(at) + ")";
    switch (type) {
      case 'B':
        if (size < 40) {
          error = name + ": a flag-bits message shorter than 40 bytes" + where;
          return std::nullopt;
        }
        for (std::size_t i = 8; i < 16; ++i) {
          if (body[i] != 0) {
            error = name + ": incompatible flag bits set (appended data?), which this reader does not read" + where;
            return std::nullopt;
          }
        }
        break;
      case 'F': {
        UlogFormat f;
        std::string why;
        if (!parse_format(std::string(reinterpret_cast<const char*>(body), size), f, why)) {
          error = name + ": " + why + where;
          return std::nullopt;
        }
        file.formats[f.name] = f;
        break;
      }
      case 'I':
      case 'P': {
        std::string key;
        UlogValue v;
        if (!parse_keyed(body, size, body_at, key, v)) {
          error = name + ": a malformed key" + where;
          return std::nullopt;
        }
        if (type == 'I') {
          file.info[key] = v;
        } else {
          file.parameters.emplace_back(key, v);
        }
        break;
      }
      case 'A': {
        if (size < 4) {
          error = name + ": a subscription shorter than 4 bytes" + where;
          return std::nullopt;
        }
        std::uint16_t id = 0;
        std::memcpy(&id, body + 1, 2);
        const std::string topic(reinterpret_cast<const char*>(body + 3), size - 3U);
        if (file.formats.count(topic) == 0) {
          error = name + ": a subscription to topic " + topic + " before its format" + where;
          return std::nullopt;
        }
        subscribed[id] = topic;
        (void)file.data[topic];  // a topic with no data yet is still there
        break;
      }
      case 'D': {
        std::uint16_t id = 0;
        if (size < 2) {
          error = name + ": a data message shorter than its msg_id" + where;
          return std::nullopt;
        }
        std::memcpy(&id, body, 2);
        const auto it = subscribed.find(id);
        if (it == subscribed.end()) {
          error = name + ": data for msg_id " + std::to_string(id) + ", which no subscription named" + where;
          return std::nullopt;
        }
        const UlogFormat& f = file.formats[it->second];
        if (size - 2U != f.bytes) {
          error = name + ": a " + it->second + " message of " + std::to_string(size - 2U) + " bytes; its format has " +
                  std::to_string(f.bytes) + where;
          return std::nullopt;
        }
        UlogData d;
        d.file_offset = body_at + 2;
        d.payload.assign(body + 2, body + size);
        file.data[it->second].push_back(std::move(d));
        break;
      }
      case 'O': {
        std::uint16_t ms = 0;
        if (size >= 2) std::memcpy(&ms, body, 2);
        ++file.dropouts;
        file.dropout_ms += ms;
        break;
      }
      default:
        break;  // 'L', 'S' and the types the writer does not write: skipped
    }
    ++file.messages;
    at = body_at + size;
  }
  return file;
}

std::optional<UlogFile> read_ulog(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return std::nullopt;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    error = "cannot read " + path + ": " + std::strerror(errno);
    return std::nullopt;
  }
  return parse_ulog(bytes, path, error);
}

}  // namespace windhover::replay
