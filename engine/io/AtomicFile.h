#pragma once
// Files that are complete or absent under their final name. An AtomicFile writes to a
// temporary beside its destination (PATH.tmp.PID.N, same directory, so the rename stays on
// one file system) and commit() flushes it, fsyncs it, checks that the file holds every byte
// written, renames it onto PATH and fsyncs the directory: a reader, a later --resume or a
// crash at any instant sees either the old state or the whole new file, never a part of it.
// Every write is checked; a failure throws OutputError naming PATH and the cause, and the
// temporary is removed. An AtomicFile that is destroyed without commit() removes its
// temporary too (a run that never started leaves nothing behind).
//
// commit() reports what it wrote (FileFacts: size and a 64-bit FNV-1a checksum, read back
// from the file), which sweep records keep so that --resume can tell a complete series file
// from a truncated or replaced one.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace acausim {

/// What a file holds: its size in bytes and the FNV-1a (64-bit) checksum of its bytes.
struct FileFacts {
  std::uint64_t bytes = 0;
  std::uint64_t checksum = 0;
  bool operator==(const FileFacts&) const = default;
};

/// Whether commit() reads the file back for its checksum. A sweep records it (so that --resume
/// can tell a complete series file from a replaced one); a single run has no use for it, and
/// FNV-1a's byte-serial hash of a 1.6 MB CSV (a 20-rod chain's 101 rows) costs about 3 ms, a
/// tenth of such a run. The size is checked either way.
enum class FileChecksum { Compute, Skip };

/// The FNV-1a 64-bit hash (Fowler, Noll, Vo) of `size` bytes, continuing from `hash`.
std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ULL);

class AtomicFile {
 public:
  /// Creates the temporary; throws OutputError naming `path` if it cannot.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends (buffered). Throws OutputError; the temporary is then removed.
  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  /// Replaces bytes already written at `offset` (a header whose numbers are known only at
  /// the end). Throws OutputError.
  void overwrite(std::uint64_t offset, const void* data, std::size_t size);
  /// Bytes written so far.
  std::uint64_t size() const { return written_ + buffer_.size(); }

  /// Flush, fsync, check, rename onto path(), fsync the directory. Throws OutputError (the
  /// temporary is then removed and nothing is renamed). With FileChecksum::Skip the facts'
  /// checksum is 0.
  FileFacts commit(FileChecksum checksum = FileChecksum::Compute);
  /// Removes the temporary (nothing appears under path()). Never throws.
  void discard() noexcept;

  const std::string& path() const { return path_; }
  const std::string& temporaryPath() const { return temporary_; }
  bool committed() const { return committed_; }

 private:
  void flush();
  [[noreturn]] void fail(const std::string& what, int error);

  std::string path_, temporary_;
  int fd_ = -1;
  std::vector<char> buffer_;
  std::uint64_t written_ = 0;  // bytes handed to the operating system
  bool committed_ = false;
};

/// Writes `text` to `path` complete or not at all; returns what was written. Throws
/// OutputError naming the path.
FileFacts writeFileAtomically(const std::string& path, std::string_view text);

/// The size and checksum of a file on disk; nullopt if it cannot be read.
std::optional<FileFacts> readFileFacts(const std::string& path);

/// Throws OutputError (naming the path and the cause) unless a file can be created at `path`:
/// its directory exists and is writable, and `path` is not a directory. Creates and removes
/// a probe file, so the answer is the file system's, not a guess from permission bits.
void checkWritable(const std::string& path);

namespace io_test_hooks {
/// Test hook: after `bytes` more bytes have been handed to the operating system by
/// AtomicFile writes in this process, every further write fails with `error` (ENOSPC: a full
/// disk), a partial write first if the budget ends inside one. Only files whose path starts
/// with `pathPrefix` are affected (empty: all), as if that directory were a full file system.
/// Negative turns it off.
void failWritesAfter(long long bytes, int error, const std::string& pathPrefix = "");
}  // namespace io_test_hooks

}  // namespace acausim
