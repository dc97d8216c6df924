#pragma once
// .mat results in the layout OpenModelica and Dymola write (MATLAB level 4 files, read by
// scipy.io.loadmat, DyMat, OMPlot, Dymola itself). Six matrices, all "binTrans", i.e. stored
// transposed relative to the reader's view:
//   Aclass       4 rows of text: "Atrajectory", "1.1", "", "binTrans"
//   name         one column per variable (time first), NUL-padded to the longest name
//   description  one column per variable: "[unit]" where the variable has a unit
//   dataInfo     int32, one column per variable: {matrix, column, 0, -1}; time is {0, 1, 0, -1},
//                parameters {1, k, 0, 0} (data_1), series {2, k, 0, -1} (data_2)
//   data_1       one row per parameter (time first) over two columns: first and last time
//   data_2       one row per series (time first), one column per output instant
// Written here directly in the level 4 format (matrix headers of five int32: type MOPT,
// rows, columns, imaginary flag, name length; the name; the elements column-major), byte for
// byte what libmatio's Mat_VarWrite writes for these matrices (test
// MatWriter.WritesTheBytesLibmatioWrites), but streamed: data_2 is the last matrix and its
// columns are the output instants, so each row goes to disk as it comes and only two numbers
// are patched at the end (data_2's column count and data_1's last time). Memory stays
// bounded whatever the horizon, and the process loads no matio or HDF5.
//
// The file is written to a temporary beside its destination and renamed into place by end()
// (engine/io/AtomicFile.h), which the simulation calls also after a failure, so rows computed
// before it are kept in a complete file. A failed write throws OutputError from row() (the
// run stops) and leaves no file.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "acausim/engine/io/AtomicFile.h"
#include "acausim/engine/io/MatReader.h"
#include "acausim/engine/solve/ResultSink.h"

namespace acausim {

struct MatParameter {
  std::string name;
  double value = 0.0;
  std::string description;
};

class MatWriter : public ResultSink {
 public:
  /// `parameters` go to data_1 as constant columns. Creates the temporary; if it cannot,
  /// error() says why at once (and begin/end do nothing). `checksum`: whether end() reads
  /// the file back for facts().checksum (engine/io/AtomicFile.h).
  explicit MatWriter(std::string path, std::vector<MatParameter> parameters = {},
                     FileChecksum checksum = FileChecksum::Compute);
  ~MatWriter() override;
  void begin(const std::vector<OutputColumn>& columns) override;
  /// Throws OutputError when the write fails.
  void row(double time, const std::vector<double>& values) override;
  /// Completes and commits the file. Never throws (it runs during error propagation): check
  /// error().
  void end() override;
  /// Empty if the file was (or so far is being) written; otherwise what went wrong, naming it.
  const std::string& error() const { return error_; }
  bool written() const { return written_; }
  /// Size and checksum of the committed file (checksum 0 with FileChecksum::Skip).
  const FileFacts& facts() const { return facts_; }
  std::size_t rows() const { return rows_; }

 private:
  void writeHeaderMatrices();
  std::string path_;
  std::vector<MatParameter> parameters_;
  std::vector<OutputColumn> columns_;
  std::unique_ptr<AtomicFile> file_;
  std::vector<double> rowBuffer_;
  std::uint64_t data1Offset_ = 0;     // of data_1's elements
  std::uint64_t data2Columns_ = 0;    // of data_2's column count in its header
  double firstTime_ = 0.0, lastTime_ = 0.0;
  std::size_t rows_ = 0;
  bool begun_ = false;
  std::string error_;
  bool written_ = false;
  FileChecksum checksum_;
  FileFacts facts_;
};

/// Writes named matrices (column-major doubles, or text when `text` is set) as one level 4
/// file, through a temporary renamed into place. Throws OutputError naming the path.
void writeMatMatrices(const std::string& path, const std::vector<std::pair<std::string, MatMatrix>>& matrices);

/// Writes a whole table at once (throws OutputError naming the path on failure).
void writeMatFile(const std::string& path, const ResultTable& table, const std::vector<MatParameter>& parameters = {});

}  // namespace acausim
