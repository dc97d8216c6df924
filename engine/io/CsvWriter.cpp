#include "acausim/engine/io/CsvWriter.h"

#include "acausim/engine/io/DecimalText.h"
#include "acausim/engine/io/OutputError.h"

namespace acausim {

CsvWriter::CsvWriter(const std::string& path, FileChecksum checksum)
    : path_(path), file_(std::make_unique<AtomicFile>(path)), checksum_(checksum) {}

CsvWriter::~CsvWriter() = default;  // an uncommitted temporary is removed by the AtomicFile

void CsvWriter::append(const char* text, std::size_t size) {
  if (!file_) throw OutputError(error_.empty() ? "writing '" + path_ + "' after it was closed" : error_);
  try {
    file_->write(text, size);
  } catch (const OutputError& e) {
    error_ = e.what();
    file_.reset();
    throw;
  }
}

void CsvWriter::begin(const std::vector<OutputColumn>& columns) {
  line_ = "time";
  for (const auto& c : columns) {
    line_.push_back(',');
    line_ += c.name;
  }
  line_.push_back('\n');
  append(line_.data(), line_.size());
}

void CsvWriter::row(double time, const std::vector<double>& values) {
  // Numbers in printf's "%.15g", which the files have always had (engine/io/DecimalText.h),
  // written in place: room for the longest of each, then the line cut to what was written.
  line_.resize((values.size() + 1) * (kGeneral15Capacity + 1) + 1);
  char* p = writeGeneral15(line_.data(), time);
  for (double v : values) {
    *p++ = ',';
    p = writeGeneral15(p, v);
  }
  *p++ = '\n';
  append(line_.data(), static_cast<std::size_t>(p - line_.data()));
  ++rows_;
}

void CsvWriter::end() {
  if (!file_ || committed_) return;
  try {
    facts_ = file_->commit(checksum_);
    committed_ = true;
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  file_.reset();
}

}  // namespace acausim
