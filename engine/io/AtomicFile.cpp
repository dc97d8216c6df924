#include "acausim/engine/io/AtomicFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "acausim/engine/io/OutputError.h"

namespace acausim {

namespace {

constexpr std::size_t kBufferSize = 1 << 16;

std::atomic<long long> injectedBudget{-1};  // bytes left before writes fail; -1: off
std::atomic<int> injectedError{ENOSPC};
std::mutex injectedPrefixMutex;
std::string injectedPrefix;

bool injectable(const std::string& path) {
  if (injectedBudget.load() < 0) return false;
  std::lock_guard<std::mutex> lock(injectedPrefixMutex);
  return path.rfind(injectedPrefix, 0) == 0;
}
std::atomic<unsigned> temporaryCounter{0};

// write(2) through the test hook: the bytes the budget allows, then the injected error.
ssize_t checkedWrite(int fd, const char* data, std::size_t size, bool hooked) {
  long long budget = hooked ? injectedBudget.load() : -1;
  if (budget >= 0) {
    if (budget == 0) {
      errno = injectedError.load();
      return -1;
    }
    const std::size_t allowed = std::min<std::size_t>(size, static_cast<std::size_t>(budget));
    const ssize_t n = ::write(fd, data, allowed);
    if (n > 0) injectedBudget.fetch_sub(n);
    return n;
  }
  return ::write(fd, data, size);
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string cause(int error) { return std::strerror(error); }

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw OutputError("cannot write a file with an empty name");
  struct stat existing {};
  if (::stat(path_.c_str(), &existing) == 0 && S_ISDIR(existing.st_mode))
    throw OutputError("cannot write '" + path_ + "': it is a directory");
  temporary_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(temporaryCounter++);
  fd_ = ::open(temporary_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int error = errno;
    throw OutputError("cannot write '" + path_ + "': " + cause(error));
  }
  buffer_.reserve(kBufferSize);
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::fail(const std::string& what, int error) {
  discard();
  throw OutputError(what + " '" + path_ + "' failed: " + cause(error) + " (after " + std::to_string(written_) + " bytes)");
}

void AtomicFile::flush() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = checkedWrite(fd_, buffer_.data() + done, buffer_.size() - done, injectable(path_));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("writing", n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
    written_ += static_cast<std::uint64_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (fd_ < 0) throw OutputError("writing '" + path_ + "' after it was closed");
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const std::size_t room = kBufferSize - buffer_.size();
    const std::size_t take = std::min(room, size);
    buffer_.insert(buffer_.end(), bytes, bytes + take);
    bytes += take;
    size -= take;
    if (buffer_.size() >= kBufferSize) flush();
  }
}

void AtomicFile::overwrite(std::uint64_t offset, const void* data, std::size_t size) {
  if (fd_ < 0) throw OutputError("writing '" + path_ + "' after it was closed");
  flush();
  if (offset + size > written_) throw OutputError("internal: overwriting bytes of '" + path_ + "' not yet written");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pwrite(fd_, static_cast<const char*>(data) + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("writing", n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
}

FileFacts AtomicFile::commit(FileChecksum checksum) {
  if (committed_) throw OutputError("'" + path_ + "' is committed already");
  if (fd_ < 0) throw OutputError("writing '" + path_ + "' after it was closed");
  flush();
  if (::fsync(fd_) != 0) fail("flushing", errno);
  // The check: the file holds exactly the bytes written, and (FileChecksum::Compute) their
  // checksum is read back.
  FileFacts facts;
  {
    struct stat info {};
    if (::fstat(fd_, &info) != 0) fail("checking", errno);
    if (static_cast<std::uint64_t>(info.st_size) != written_) {
      const std::string holds = std::to_string(info.st_size);
      discard();
      throw OutputError("'" + path_ + "' holds " + holds + " bytes after writing " + std::to_string(written_));
    }
    if (checksum == FileChecksum::Compute) {
      std::vector<char> block(kBufferSize);
      std::uint64_t hash = 0xcbf29ce484222325ULL, offset = 0;
      for (;;) {
        const ssize_t n = ::pread(fd_, block.data(), block.size(), static_cast<off_t>(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail("reading back", errno);
        if (n == 0) break;
        hash = fnv1a64(block.data(), static_cast<std::size_t>(n), hash);
        offset += static_cast<std::uint64_t>(n);
      }
      if (offset != written_) fail("reading back", EIO);
      facts = {written_, hash};
    } else {
      facts = {written_, 0};
    }
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw OutputError("closing '" + path_ + "' failed: " + cause(error));
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw OutputError("cannot rename '" + temporary_ + "' to '" + path_ + "': " + cause(error));
  }
  committed_ = true;
  // The rename itself is durable only once the directory is: some file systems cannot sync
  // a directory (EINVAL), which is not an error of ours.
  const int directory = ::open(directoryOf(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory >= 0) {
    const int status = ::fsync(directory);
    const int error = errno;
    ::close(directory);
    if (status != 0 && error != EINVAL && error != EROFS)
      throw OutputError("flushing the directory of '" + path_ + "' failed: " + cause(error));
  }
  return facts;
}

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
  buffer_.clear();
}

FileFacts writeFileAtomically(const std::string& path, std::string_view text) {
  AtomicFile file(path);
  file.write(text);
  return file.commit();
}

std::optional<FileFacts> readFileFacts(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::vector<char> block(kBufferSize);
  FileFacts facts;
  facts.checksum = 0xcbf29ce484222325ULL;
  for (;;) {
    const ssize_t n = ::read(fd, block.data(), block.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    facts.checksum = fnv1a64(block.data(), static_cast<std::size_t>(n), facts.checksum);
    facts.bytes += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  return facts;
}

void checkWritable(const std::string& path) {
  AtomicFile probe(path);  // throws OutputError naming the path and the cause
  probe.discard();
}

namespace io_test_hooks {
void failWritesAfter(long long bytes, int error, const std::string& pathPrefix) {
  {
    std::lock_guard<std::mutex> lock(injectedPrefixMutex);
    injectedPrefix = pathPrefix;
  }
  injectedError = error;
  injectedBudget = bytes < 0 ? -1 : bytes;
}
}  // namespace io_test_hooks

}  // namespace acausim
