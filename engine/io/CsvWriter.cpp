#include "acausim/engine/io/CsvWriter.h"

#include "acausim/engine/io/DecimalText.h"
#include "acausim/engine/io/OutputError.h"

namespace acausim {

namespace {

// printf's "%.15g", which the files have always had (engine/io/DecimalText.h).
void appendNumber(std::string& line, double v) {
  char buffer[kGeneral15Capacity];
  line.append(buffer, writeGeneral15(buffer, v));
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path) : path_(path), file_(std::make_unique<AtomicFile>(path)) {}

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
  line_.clear();
  appendNumber(line_, time);
  for (double v : values) {
    line_.push_back(',');
    appendNumber(line_, v);
  }
  line_.push_back('\n');
  append(line_.data(), line_.size());
  ++rows_;
}

void CsvWriter::end() {
  if (!file_ || committed_) return;
  try {
    facts_ = file_->commit();
    committed_ = true;
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  file_.reset();
}

}  // namespace acausim
