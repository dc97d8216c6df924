// Complete-or-absent files (engine/io/AtomicFile.h) and the writers built on them: a write
// that fails part-way (an injected ENOSPC through the test hook) leaves no file under the
// final name and no temporary, and the error names the file and the cause.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "acausim/engine/io/AtomicFile.h"
#include "acausim/engine/io/CsvWriter.h"
#include "acausim/engine/io/MatWriter.h"
#include "acausim/engine/io/OutputError.h"
#include "tests/TestFiles.h"

using acausim::test_support::readWholeFile;

using namespace acausim;
namespace fs = std::filesystem;

namespace {

std::string freshDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("acausim_atomic_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::size_t entries(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++n;
  return n;
}

// Restores the hook whatever the test does.
struct InjectedWriteFailure {
  InjectedWriteFailure(long long bytes, int error) { io_test_hooks::failWritesAfter(bytes, error); }
  ~InjectedWriteFailure() { io_test_hooks::failWritesAfter(-1, 0); }
};

}  // namespace

TEST(AtomicFile, AppearsOnlyWhenCommittedWithItsSizeAndChecksum) {
  const std::string dir = freshDir("commit"), path = dir + "/a.txt";
  std::string text;
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + "\n";  // more than one buffer
  {
    AtomicFile file(path);
    file.write(text.substr(0, 1000));
    file.write(text.substr(1000));
    EXPECT_FALSE(fs::exists(path));  // nothing under the final name before commit
    EXPECT_TRUE(fs::exists(file.temporaryPath()));
    const FileFacts facts = file.commit();
    EXPECT_EQ(facts.bytes, text.size());
    EXPECT_EQ(facts.checksum, fnv1a64(text.data(), text.size()));
    EXPECT_EQ(readFileFacts(path), facts);
  }
  EXPECT_EQ(readWholeFile(path), text);
  EXPECT_EQ(entries(dir), 1u);  // no temporary left
  // FNV-1a 64 reference values (the published test vectors for "" and "a")
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cULL);
}

TEST(AtomicFile, WithoutChecksumTheFileIsTheSameAndItsSizeStillChecked) {
  const std::string dir = freshDir("nochecksum"), path = dir + "/a.txt";
  std::string text;
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + "\n";
  AtomicFile file(path);
  file.write(text);
  const FileFacts facts = file.commit(FileChecksum::Skip);
  EXPECT_EQ(facts.bytes, text.size());
  EXPECT_EQ(facts.checksum, 0u);
  EXPECT_EQ(readWholeFile(path), text);
  EXPECT_EQ(readFileFacts(path)->checksum, fnv1a64(text.data(), text.size()));
  EXPECT_EQ(entries(dir), 1u);
  // A write the disk refuses fails the same way with or without the checksum.
  const std::string full = dir + "/full.txt";
  {
    InjectedWriteFailure diskFull(100, ENOSPC);
    AtomicFile refused(full);
    EXPECT_THROW(
        {
          refused.write(text);
          refused.commit(FileChecksum::Skip);
        },
        OutputError);
  }
  EXPECT_FALSE(fs::exists(full));
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, AnUncommittedFileLeavesNothing) {
  const std::string dir = freshDir("uncommitted");
  {
    AtomicFile file(dir + "/b.txt");
    file.write("half");
  }
  EXPECT_EQ(entries(dir), 0u);
}

TEST(AtomicFile, OverwritesAHeaderWrittenBefore) {
  const std::string dir = freshDir("overwrite"), path = dir + "/c.bin";
  AtomicFile file(path);
  file.write("0000-body");
  file.overwrite(0, "1234", 4);
  file.commit();
  EXPECT_EQ(readWholeFile(path), "1234-body");
}

TEST(AtomicFile, AFailedWriteNamesTheFileAndTheCauseAndLeavesNoFile) {
  const std::string dir = freshDir("enospc"), path = dir + "/d.txt";
  fs::remove(path);
  std::ofstream(path) << "the previous complete version\n";
  const InjectedWriteFailure full(100000, ENOSPC);
  AtomicFile file(path);
  const std::string block(70000, 'x');
  file.write(block);  // buffered, and the first 64 kB flushed within the budget
  try {
    file.write(block);
    file.commit();
    FAIL() << "no error";
  } catch (const OutputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'" + path + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(std::strerror(ENOSPC)), std::string::npos) << m;
  }
  EXPECT_EQ(readWholeFile(path), "the previous complete version\n");  // the old file untouched
  EXPECT_EQ(entries(dir), 1u);                                   // the temporary removed
}

TEST(AtomicFile, UnwritableDestinationsAreFoundBeforeAnythingIsWritten) {
  const std::string dir = freshDir("unwritable");
  for (const std::string& bad : {dir + "/missing/x.csv", dir}) {
    try {
      checkWritable(bad);
      FAIL() << bad;
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(checkWritable(dir + "/fine.csv"));
  EXPECT_EQ(entries(dir), 0u);  // the probe is gone
}

TEST(CsvWriter, AFullDiskPartWayStopsTheRunAndLeavesNoFile) {
  const std::string dir = freshDir("csv"), path = dir + "/r.csv";
  CsvWriter writer(path);
  writer.begin({{"x", ""}, {"y", ""}});
  const InjectedWriteFailure full(200000, ENOSPC);
  std::string error;
  std::size_t rows = 0;
  try {
    for (; rows < 100000; ++rows) writer.row(0.001 * static_cast<double>(rows), {1.0 / 3.0, 2.0 / 3.0});
  } catch (const OutputError& e) {
    error = e.what();
  }
  writer.end();  // as the simulation's guard does while the error propagates
  EXPECT_GT(rows, 1000u);  // part-way
  EXPECT_LT(rows, 100000u);
  EXPECT_NE(error.find("'" + path + "'"), std::string::npos) << error;
  EXPECT_NE(error.find(std::strerror(ENOSPC)), std::string::npos) << error;
  EXPECT_FALSE(writer.committed());
  EXPECT_EQ(writer.error(), error);
  EXPECT_EQ(entries(dir), 0u);
}

TEST(CsvWriter, RowsUpToAFailedRunAreCommittedAsACompleteFile) {
  const std::string dir = freshDir("csv-partial"), path = dir + "/p.csv";
  CsvWriter writer(path);
  writer.begin({{"x", ""}});
  writer.row(0.0, {0.1});
  writer.row(0.5, {1e-300});
  writer.end();
  ASSERT_TRUE(writer.committed()) << writer.error();
  EXPECT_EQ(readWholeFile(path), "time,x\n0,0.1\n0.5,1e-300\n");  // printf's %.15g
  EXPECT_EQ(readFileFacts(path), writer.facts());
}

TEST(MatWriter, AFullDiskPartWayStopsTheRunAndLeavesNoFile) {
  const std::string dir = freshDir("mat"), path = dir + "/r.mat";
  MatWriter writer(path);
  ASSERT_EQ(writer.error(), "");
  writer.begin({{"x", "m"}});
  const InjectedWriteFailure full(300000, ENOSPC);
  bool stopped = false;
  try {
    for (int i = 0; i < 100000; ++i) writer.row(i, {2.0 * i});
  } catch (const OutputError& e) {
    stopped = true;
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
  writer.end();
  EXPECT_TRUE(stopped);
  EXPECT_FALSE(writer.written());
  EXPECT_NE(writer.error().find("'" + path + "'"), std::string::npos) << writer.error();
  EXPECT_EQ(entries(dir), 0u);
}
