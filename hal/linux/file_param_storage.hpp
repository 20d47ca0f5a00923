// hal::ParamStorage (hal/param_storage.hpp) as a file on Linux, replaced atomically
// (docs/parameters.md, "Atomic write"): save() writes PATH.tmp in the same folder, fsyncs it,
// renames it over PATH and fsyncs the folder. rename() within one file system replaces the name
// in one step, so a process killed at any point leaves PATH holding the old record or the new
// one, whole; the fsyncs make the same true across a power cut once save() has returned.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>

#include "hal/param_storage.hpp"

namespace windhover::hal::posix {

class FileParamStorage {
 public:
  explicit FileParamStorage(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp") {}

  StorageResult load(std::span<std::uint8_t> buffer, std::size_t& size);
  StorageResult save(std::span<const std::uint8_t> record);
  StorageResult erase();

  // After kIoError: the failing step ("open", "write", "fsync", "rename", ...) and errno.
  [[nodiscard]] const char* last_step() const { return last_step_; }
  [[nodiscard]] int last_errno() const { return last_errno_; }
  [[nodiscard]] std::string describe_error() const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string folder() const;

 private:
  StorageResult io_error(const char* step);
  StorageResult sync_folder();

  std::string path_;
  std::string tmp_path_;
  const char* last_step_{""};
  int last_errno_{0};
};
static_assert(ParamStorage<FileParamStorage>);

}  // namespace windhover::hal::posix
