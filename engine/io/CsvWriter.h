#pragma once
// CSV results: a `time` column, then one column per output (hierarchical names), one row per
// output instant, each number with 15 significant digits. Rows stream to disk as they come
// (64 kB buffered, so memory stays bounded whatever the horizon), into a temporary beside the
// destination (engine/io/AtomicFile.h) that end() checks and renames into place; end() is
// called also when a run fails, so the rows up to a failure are kept, as a complete file.
// A failed write (a full disk) throws OutputError from row(), which stops the run; the
// temporary is removed and nothing appears under the file's name.

#include <memory>
#include <string>

#include "acausim/engine/io/AtomicFile.h"
#include "acausim/engine/solve/ResultSink.h"

namespace acausim {

class CsvWriter : public ResultSink {
 public:
  /// Creates the temporary; throws OutputError naming the path if it cannot. `checksum`:
  /// whether end() reads the file back for facts().checksum (engine/io/AtomicFile.h).
  explicit CsvWriter(const std::string& path, FileChecksum checksum = FileChecksum::Compute);
  ~CsvWriter() override;
  void begin(const std::vector<OutputColumn>& columns) override;
  /// Throws OutputError when the write fails.
  void row(double time, const std::vector<double>& values) override;
  /// Commits the file (also after a failed run). Never throws (it runs while an error
  /// propagates): check error().
  void end() override;

  /// Empty while everything was written; otherwise what went wrong, naming the file.
  const std::string& error() const { return error_; }
  /// True once end() has put the complete file in place.
  bool committed() const { return committed_; }
  /// Size and checksum of the committed file (checksum 0 with FileChecksum::Skip).
  const FileFacts& facts() const { return facts_; }
  /// Data rows written so far.
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  void append(const char* text, std::size_t size);
  std::string path_;
  std::unique_ptr<AtomicFile> file_;
  std::string line_;
  std::size_t rows_ = 0;
  std::string error_;
  bool committed_ = false;
  FileChecksum checksum_;
  FileFacts facts_;
};

}  // namespace acausim
