#include "hal/linux/file_param_storage.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace windhover::hal::posix {

std::string FileParamStorage::folder() const {
  const std::size_t slash = path_.rfind('/');
  if (slash == std::string::npos) {
    return ".";
  }
  return slash == 0 ? "/" : path_.substr(0, slash);
}

std::string FileParamStorage::describe_error() const {
  return std::string(last_step_) + ": " + std::strerror(last_errno_);
}

StorageResult FileParamStorage::io_error(const char* step) {
  last_step_ = step;
  last_errno_ = errno;
  return StorageResult::kIoError;
}

StorageResult FileParamStorage::load(std::span<std::uint8_t> buffer, std::size_t& size) {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) {
      return StorageResult::kEmpty;
    }
    return io_error("open");
  }
  std::size_t n = 0;
  while (true) {
    if (n == buffer.size()) {
      std::uint8_t extra = 0;
      const ssize_t more = ::read(fd, &extra, 1);
      ::close(fd);
      return more == 0 ? (size = n, StorageResult::kOk) : StorageResult::kTooLarge;
    }
    const ssize_t r = ::read(fd, buffer.data() + n, buffer.size() - n);
    if (r < 0) {
      if (errno == EINTR) {
        continue;
      }
      const StorageResult e = io_error("read");
      ::close(fd);
      return e;
    }
    if (r == 0) {
      break;
    }
    n += static_cast<std::size_t>(r);
  }
  ::close(fd);
  size = n;
  return StorageResult::kOk;
}

StorageResult FileParamStorage::sync_folder() {
  const int dir = ::open(folder().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) {
    return io_error("open the folder");
  }
  if (::fsync(dir) != 0) {
    const StorageResult e = io_error("fsync the folder");
    ::close(dir);
    return e;
  }
  ::close(dir);
  return StorageResult::kOk;
}

StorageResult FileParamStorage::save(std::span<const std::uint8_t> record) {
  // O_TRUNC: a PATH.tmp left by a save that was killed is simply written again.
  const int fd = ::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return io_error("create the temporary file");
  }
  std::size_t n = 0;
  while (n < record.size()) {
    const ssize_t w = ::write(fd, record.data() + n, record.size() - n);
    if (w < 0) {
      if (errno == EINTR) {
        continue;
      }
      const StorageResult e = io_error("write");
      ::close(fd);
      ::unlink(tmp_path_.c_str());
      return e;
    }
    n += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {
    const StorageResult e = io_error("fsync");
    ::close(fd);
    ::unlink(tmp_path_.c_str());
    return e;
  }
  if (::close(fd) != 0) {
    const StorageResult e = io_error("close");
    ::unlink(tmp_path_.c_str());
    return e;
  }
  if (::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const StorageResult e = io_error("rename");
    ::unlink(tmp_path_.c_str());
    return e;
  }
  return sync_folder();
}

StorageResult FileParamStorage::erase() {
  if (::unlink(path_.c_str()) != 0 && errno != ENOENT) {
    return io_error("unlink");
  }
  return sync_folder();
}

}  // namespace windhover::hal::posix
