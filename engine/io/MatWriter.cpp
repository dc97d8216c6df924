#include "acausim/engine/io/MatWriter.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "acausim/engine/io/OutputError.h"

namespace acausim {

namespace {

// MATLAB level 4 type code MOPT: M the byte order (0 little-endian, 1 big-endian), O = 0,
// P the element type (0 double, 2 int32, 5 uint8), T the matrix kind (0 numeric, 1 text).
constexpr std::int32_t kByteOrder = std::endian::native == std::endian::big ? 1000 : 0;
constexpr std::int32_t kDouble = kByteOrder + 0;
constexpr std::int32_t kInt32 = kByteOrder + 20;
constexpr std::int32_t kText = kByteOrder + 51;

// Appends a matrix header (and the name, NUL-terminated) to `out`.
void header(std::string& out, std::int32_t type, std::size_t rows, std::size_t columns, const char* name) {
  const std::int32_t fields[5] = {type, static_cast<std::int32_t>(rows), static_cast<std::int32_t>(columns), 0,
                                  static_cast<std::int32_t>(std::strlen(name) + 1)};
  out.append(reinterpret_cast<const char*>(fields), sizeof fields);
  out.append(name, std::strlen(name) + 1);
}

template <class T>
void elements(std::string& out, const std::vector<T>& values) {
  out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// A char matrix whose k-th string occupies column k (strings stored contiguously): the
// binTrans layout of name and description. Columns are NUL-padded.
std::vector<char> stringColumns(const std::vector<std::string>& strings, std::size_t& length) {
  length = 1;
  for (const auto& s : strings) length = std::max(length, s.size());
  std::vector<char> data(length * strings.size(), '\0');
  for (std::size_t k = 0; k < strings.size(); ++k) std::copy(strings[k].begin(), strings[k].end(), data.begin() + k * length);
  return data;
}

}  // namespace

MatWriter::MatWriter(std::string path, std::vector<MatParameter> parameters, FileChecksum checksum)
    : path_(std::move(path)), parameters_(std::move(parameters)), checksum_(checksum) {
  try {
    file_ = std::make_unique<AtomicFile>(path_);
  } catch (const OutputError& e) {
    error_ = e.what();
  }
}

MatWriter::~MatWriter() = default;  // an uncommitted temporary is removed by the AtomicFile

// Everything before data_2's elements: Aclass, name, description, dataInfo, data_1 (with the
// first and last time as placeholders) and data_2's header (with 0 columns so far).
void MatWriter::writeHeaderMatrices() {
  std::vector<std::string> names{"time"}, descriptions{"Time in [s]"};
  std::vector<std::int32_t> info{0, 1, 0, -1};
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    names.push_back(parameters_[p].name);
    descriptions.push_back(parameters_[p].description);
    info.insert(info.end(), {1, static_cast<std::int32_t>(p + 2), 0, 0});
  }
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    names.push_back(columns_[c].name);
    descriptions.push_back(columns_[c].unit.empty() ? "" : "[" + columns_[c].unit + "]");
    info.insert(info.end(), {2, static_cast<std::int32_t>(c + 2), 0, -1});
  }
  std::string out;
  // Aclass: 4 x 11 text, one string per row (column-major storage interleaves them).
  const char* aclass[4] = {"Atrajectory", "1.1", "", "binTrans"};
  std::vector<char> aclassData(4 * 11, ' ');
  for (int r = 0; r < 4; ++r)
    for (std::size_t c = 0; aclass[r][c] != '\0'; ++c) aclassData[r + 4 * c] = aclass[r][c];
  header(out, kText, 4, 11, "Aclass");
  elements(out, aclassData);
  std::size_t nameLength = 0, descriptionLength = 0;
  const std::vector<char> nameData = stringColumns(names, nameLength);
  const std::vector<char> descriptionData = stringColumns(descriptions, descriptionLength);
  header(out, kText, nameLength, names.size(), "name");
  elements(out, nameData);
  header(out, kText, descriptionLength, descriptions.size(), "description");
  elements(out, descriptionData);
  header(out, kInt32, 4, names.size(), "dataInfo");
  elements(out, info);
  // data_1 (binTrans): (parameters + 1) x 2, column-major: the values at the first time,
  // then at the last; both times are patched in at the end.
  const std::size_t n1 = parameters_.size() + 1;
  std::vector<double> data1(2 * n1, 0.0);
  for (std::size_t p = 0; p < parameters_.size(); ++p) data1[p + 1] = data1[n1 + p + 1] = parameters_[p].value;
  header(out, kDouble, n1, 2, "data_1");
  data1Offset_ = file_->size() + out.size();
  elements(out, data1);
  // data_2 (binTrans): (columns + 1) x rows; each output instant is one column, appended.
  data2Columns_ = file_->size() + out.size() + 2 * sizeof(std::int32_t);
  header(out, kDouble, columns_.size() + 1, 0, "data_2");
  file_->write(out);
}

void MatWriter::begin(const std::vector<OutputColumn>& columns) {
  if (!file_) return;
  columns_ = columns;
  rows_ = 0;
  firstTime_ = lastTime_ = 0.0;
  begun_ = true;
  rowBuffer_.assign(columns_.size() + 1, 0.0);
  try {
    writeHeaderMatrices();
  } catch (const OutputError& e) {
    error_ = e.what();
    file_.reset();
    throw;
  }
}

void MatWriter::row(double time, const std::vector<double>& values) {
  if (!file_) throw OutputError(error_.empty() ? "writing '" + path_ + "' after it was closed" : error_);
  if (rows_ >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    error_ = "'" + path_ + "': a MATLAB level 4 matrix holds at most 2147483647 output instants; write CSV for more";
    file_.reset();
    throw OutputError(error_);
  }
  rowBuffer_[0] = time;
  for (std::size_t c = 0; c < columns_.size(); ++c) rowBuffer_[c + 1] = c < values.size() ? values[c] : 0.0;
  try {
    file_->write(rowBuffer_.data(), rowBuffer_.size() * sizeof(double));
  } catch (const OutputError& e) {
    error_ = e.what();
    file_.reset();
    throw;
  }
  if (rows_ == 0) firstTime_ = time;
  lastTime_ = time;
  ++rows_;
}

void MatWriter::end() {
  if (!file_ || written_) return;
  try {
    if (!begun_) begin({});  // the run stopped before its sink started: a file without series
    const std::int32_t columns = static_cast<std::int32_t>(rows_);
    file_->overwrite(data2Columns_, &columns, sizeof columns);
    const std::size_t n1 = parameters_.size() + 1;
    file_->overwrite(data1Offset_, &firstTime_, sizeof firstTime_);
    file_->overwrite(data1Offset_ + n1 * sizeof(double), &lastTime_, sizeof lastTime_);
    facts_ = file_->commit(checksum_);
    written_ = true;
    error_.clear();
  } catch (const std::exception& e) {
    error_ = e.what();
    written_ = false;
  }
  file_.reset();
}

void writeMatFile(const std::string& path, const ResultTable& table, const std::vector<MatParameter>& parameters) {
  MatWriter writer(path, parameters);
  if (!writer.error().empty()) throw OutputError(writer.error());
  writer.begin(table.columns());
  for (std::size_t r = 0; r < table.rows().size(); ++r) writer.row(table.times()[r], table.rows()[r]);
  writer.end();
  if (!writer.error().empty()) throw OutputError(writer.error());
}

void writeMatMatrices(const std::string& path, const std::vector<std::pair<std::string, MatMatrix>>& matrices) {
  AtomicFile file(path);
  for (const auto& [name, matrix] : matrices) {
    if (matrix.values.size() != matrix.rows * matrix.columns)
      throw OutputError("matrix '" + name + "' for '" + path + "' has " + std::to_string(matrix.values.size()) + " elements, not " +
                        std::to_string(matrix.rows) + " x " + std::to_string(matrix.columns));
    std::string out;
    if (matrix.text) {
      header(out, kText, matrix.rows, matrix.columns, name.c_str());
      std::vector<char> characters(matrix.values.size());
      for (std::size_t i = 0; i < characters.size(); ++i) characters[i] = static_cast<char>(matrix.values[i]);
      elements(out, characters);
    } else {
      header(out, kDouble, matrix.rows, matrix.columns, name.c_str());
      elements(out, matrix.values);
    }
    file.write(out);
  }
  file.commit();
}

}  // namespace acausim
