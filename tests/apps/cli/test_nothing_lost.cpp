// Issue 14 for the command line: the exit-code table, write failures part-way (a small file
// system mounted in a private mount namespace when the test runs as root and may mount, and
// always an injected failure through the writer's test hook), a long horizon under a memory
// limit, which libraries a CSV run loads (issue 13), and the smaller items: "did you mean"
// for short parameter names, contradicting flags, negative steps, formats by extension,
// destinations checked before the simulation, a failed run's summary.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "acausim/apps/cli/CommandLine.h"
#include "acausim/batch/ExitStatus.h"
#include "acausim/batch/SweepRecord.h"
#include "acausim/engine/io/AtomicFile.h"
#include "acausim/engine/io/MatReader.h"
#include "acausim/models/BuiltinModels.h"
#include "tests/apps/cli/InProcessCommand.h"
#include "tests/TestFiles.h"

using acausim::test_support::readWholeFile;

namespace fs = std::filesystem;

using acausim::test_cli::Output;
using acausim::test_cli::run;

namespace {


std::string freshDir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("acausim_lost_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) (void)e, ++n;
  return n;
}

bool anyTemporary(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

struct InjectedWriteFailure {
  InjectedWriteFailure(long long bytes, const std::string& prefix) { acausim::io_test_hooks::failWritesAfter(bytes, ENOSPC, prefix); }
  ~InjectedWriteFailure() { acausim::io_test_hooks::failWritesAfter(-1, 0); }
};

std::string writeSpec(const std::string& dir, const std::string& json) {
  const std::string path = dir + "/spec.input.json";
  std::ofstream(path) << json;
  return path;
}

}  // namespace

// ---------------------------------------------------------------- the exit-code table

TEST(ExitStatus, EveryCodeOfTheTableIsReachableAndTheTableIsInHelpAndReadme) {
  const std::string dir = freshDir("codes");
  EXPECT_EQ(run({"run", "pendulum_cartesian", "--t-end", "0.1", "--quiet"}).status, acausim::kExitSuccess);
  EXPECT_EQ(run({"run", "pendulum_cartesian", "--max-steps", "30", "--t-end", "1"}).status, acausim::kExitSimulationFailed);
  EXPECT_EQ(run({"run", "pendulum_cartesian", "--bogus"}).status, acausim::kExitUsage);
  EXPECT_EQ(run({"run", "pendulum_cartesian", "--out", dir + "/missing/x.csv"}).status, acausim::kExitOutput);
  const std::string spec = writeSpec(dir, R"({"model": "pendulum_cartesian", "sweep": {"L": [1, 0]}, "t_end": 0.1})");
  const Output sweep = run({"sweep", spec, "--out", dir + "/sweep", "--quiet"});
  EXPECT_EQ(sweep.status, acausim::kExitSomeRunsFailed) << sweep.err;
  EXPECT_NE(sweep.err.find("1 of 2 runs failed"), std::string::npos) << sweep.err;
  EXPECT_EQ((std::vector<int>{acausim::kExitSuccess, acausim::kExitSimulationFailed, acausim::kExitUsage, acausim::kExitOutput,
                              acausim::kExitSomeRunsFailed}),
            (std::vector<int>{0, 1, 2, 3, 4}));
  const std::string help = run({"--help"}).out;
  EXPECT_NE(help.find(acausim::kExitStatusTable), std::string::npos) << help;
  const std::string readme = readWholeFile(std::string(ACAUSIM_SOURCE_DIR) + "/README.md");
  for (const char* line : {"| 0 | success", "| 1 | simulation or initialization failure", "| 2 | bad command line",
                           "| 3 | I/O error", "| 4 | some runs of a sweep failed"})
    EXPECT_NE(readme.find(line), std::string::npos) << "README.md lacks: " << line;
}

// ---------------------------------------------------------------- write failures part-way

// The writer's test hook makes the result directory a full disk after 200 kB: the run stops
// with exit status 3 naming the file and the cause, no file appears under the result's name
// (none half-written), and the summary, written elsewhere, says what happened.
TEST(WriteFailure, AResultFileThatFillsTheDiskPartWayIsAnIoErrorAndLeavesNoFile) {
  for (const char* extension : {"csv", "mat"}) {
    const std::string full = freshDir(std::string("full-") + extension), other = freshDir(std::string("other-") + extension);
    const std::string out = full + "/x." + extension, summary = other + "/x.json";
    Output o;
    {
      const InjectedWriteFailure disk(200000, full);
      o = run({"run", "chain", "--param", "n=2", "--t-end", "20", "--dt", "0.001", "--out", out, "--summary", summary});
    }
    EXPECT_EQ(o.status, 3) << extension << ": " << o.err;
    EXPECT_NE(o.err.find("'" + out + "'"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(std::strerror(ENOSPC)), std::string::npos) << o.err;
    EXPECT_EQ(entries(full), 0u) << "a result file or temporary was left in " << full;
    const std::string json = readWholeFile(summary);
    EXPECT_NE(json.find("\"status\": \"failed\""), std::string::npos) << json;
    EXPECT_NE(json.find(std::strerror(ENOSPC)), std::string::npos) << json;
  }
}

// The same on a real small file system: a 256 kB tmpfs mounted in a private mount namespace
// (a child process; nothing is mounted outside it). Runs as root only, where mounting is
// allowed; otherwise skipped (the injected failure above still runs). The sweep part: the
// first series that does not fit stops the sweep with exit status 3, no truncated series
// is left under its name, and after the file system is made larger, --resume completes the
// sweep with every series as its record says.
TEST(WriteFailure, ASmallFileSystemPartWayLosesNothing) {
  const std::string mountPoint = freshDir("tmpfs"), outside = freshDir("tmpfs-outside");
  int pipeEnds[2];
  ASSERT_EQ(::pipe(pipeEnds), 0);
  const pid_t child = fork();
  if (child == 0) {
    ::close(pipeEnds[0]);
    std::ostringstream report;
    auto finish = [&](int code) {
      const std::string text = report.str();
      [[maybe_unused]] const ssize_t written = ::write(pipeEnds[1], text.data(), text.size());
      _exit(code);
    };
    auto fact = [&](const std::string& key, const std::string& value) {
      std::string v = value;
      for (char& c : v)
        if (c == '\n') c = '|';
      report << key << "=" << v << "\n";
    };
    if (::unshare(CLONE_NEWNS) != 0 || ::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("tmpfs", mountPoint.c_str(), "tmpfs", 0, "size=256k") != 0) {
      fact("skip", std::string("cannot mount a tmpfs here: ") + std::strerror(errno));
      finish(0);
    }
    for (const char* extension : {"csv", "mat"}) {
      const std::string out = mountPoint + "/x." + extension, summary = outside + "/x." + extension + ".json";
      const Output o = run({"run", "chain", "--param", "n=2", "--t-end", "20", "--dt", "0.001", "--out", out, "--summary", summary});
      fact(std::string(extension) + ".status", std::to_string(o.status));
      fact(std::string(extension) + ".err", o.err);
      fact(std::string(extension) + ".entries", std::to_string(entries(mountPoint)));
      fact(std::string(extension) + ".summary", readWholeFile(summary));
    }
    const std::string spec = writeSpec(outside, R"({"model": "mass_spring_damper", "sweep": {"damper.d": [0.1, 0.2, 0.3, 0.4]},
        "t_end": 4, "dt": 0.001, "save": ["mass.s", "mass.v"]})");
    const std::string dir = mountPoint + "/sweep";
    const Output full = run({"sweep", spec, "--out", dir, "--jobs", "1", "--quiet"});
    fact("sweep.status", std::to_string(full.status));
    fact("sweep.err", full.err);
    fact("sweep.temporaries", anyTemporary(dir) ? "yes" : "no");
    std::size_t complete = 0;
    for (int i = 0; i < 4; ++i) {
      const std::string id = acausim::batch::sweepRunId(static_cast<std::size_t>(i), 4);
      const auto record = acausim::batch::readSweepRecord(dir + "/done/" + id + ".json");
      const bool file = fs::exists(dir + "/runs/" + id + ".csv");
      if (record) complete += acausim::batch::seriesProblem(*record, dir).empty() ? 1 : 0;
      else if (file) fact("sweep.unrecorded-file", id);
    }
    fact("sweep.complete", std::to_string(complete));
    ::mount("tmpfs", mountPoint.c_str(), "tmpfs", MS_REMOUNT, "size=16m");
    const Output resumed = run({"sweep", spec, "--out", dir, "--jobs", "2", "--resume"});
    fact("resume.status", std::to_string(resumed.status));
    fact("resume.out", resumed.out);
    fact("resume.err", resumed.err);
    std::size_t intact = 0;
    for (int i = 0; i < 4; ++i) {
      const auto record = acausim::batch::readSweepRecord(dir + "/done/" + acausim::batch::sweepRunId(static_cast<std::size_t>(i), 4) + ".json");
      if (record && record->status == "ok" && acausim::batch::seriesProblem(*record, dir).empty()) ++intact;
    }
    fact("resume.intact", std::to_string(intact));
    finish(0);
  }
  ::close(pipeEnds[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipeEnds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(pipeEnds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  std::map<std::string, std::string> facts;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) facts[line.substr(0, line.find('='))] = line.substr(line.find('=') + 1);
  if (facts.count("skip")) GTEST_SKIP() << facts["skip"] << " (the injected write failure test covers this case)";
  std::cout << "the small file system test ran on a mounted 256 kB tmpfs\n";
  for (const char* extension : {"csv", "mat"}) {
    const std::string e = extension;
    EXPECT_EQ(facts[e + ".status"], "3") << facts[e + ".err"];
    EXPECT_NE(facts[e + ".err"].find("'" + mountPoint + "/x." + e + "'"), std::string::npos) << facts[e + ".err"];
    EXPECT_NE(facts[e + ".err"].find(std::strerror(ENOSPC)), std::string::npos) << facts[e + ".err"];
    EXPECT_EQ(facts[e + ".entries"], "0") << "a partial result file was left on the full file system";
    EXPECT_NE(facts[e + ".summary"].find("\"status\": \"failed\""), std::string::npos) << facts[e + ".summary"];
  }
  EXPECT_EQ(facts["sweep.status"], "3") << facts["sweep.err"];
  EXPECT_NE(facts["sweep.err"].find(std::strerror(ENOSPC)), std::string::npos) << facts["sweep.err"];
  EXPECT_NE(facts["sweep.err"].find("--resume"), std::string::npos) << facts["sweep.err"];
  EXPECT_EQ(facts["sweep.temporaries"], "no");
  EXPECT_EQ(facts.count("sweep.unrecorded-file"), 0u) << "a series without a record: " << facts["sweep.unrecorded-file"];
  EXPECT_LT(std::stoi(facts["sweep.complete"]), 4);
  EXPECT_EQ(facts["resume.status"], "0") << facts["resume.err"];
  EXPECT_EQ(facts["resume.intact"], "4") << facts["resume.out"] << facts["resume.err"];
}

// ---------------------------------------------------------------- bounded memory

// A million output rows of a 2-link chain (111 columns) under a 160 MB data limit: kept in
// memory for the summary they need about 900 MB, so the run ends in bad_alloc unless the
// rows stream and the summary table is bounded. The summary says the figures were not
// computed, and why.
TEST(BoundedMemory, ALongHorizonRunsUnderAMemoryLimit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory does not fit a data limit";
#else
  const std::string dir = freshDir("memory"), summary = dir + "/s.json";
  const pid_t child = fork();
  if (child == 0) {
    const rlimit limit{160u << 20, 160u << 20};
    if (::setrlimit(RLIMIT_DATA, &limit) != 0) _exit(126);
    const int fd = ::open((dir + "/log.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(ACAUSIM_BINARY, ACAUSIM_BINARY, "run", "chain", "--param", "n=2", "--t-end", "100", "--dt", "1e-4", "--summary-memory", "16",
          "--summary", summary.c_str(), (char*)nullptr);
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << readWholeFile(dir + "/log.txt");
  EXPECT_EQ(WEXITSTATUS(status), 0) << readWholeFile(dir + "/log.txt");
  const std::string json = readWholeFile(summary);
  EXPECT_NE(json.find("\"rows\": 1000001"), std::string::npos) << json.substr(0, 2000);
  EXPECT_NE(json.find("summary figures not computed"), std::string::npos) << json.substr(0, 2000);
  EXPECT_NE(readWholeFile(dir + "/log.txt").find("note: summary figures not computed"), std::string::npos);
#endif
}

// ---------------------------------------------------------------- no MPI, no HDF5

// A CSV run (and a .mat one: acausim writes the format itself) loads neither MPI nor HDF5 nor
// matio: not at start (the program's own dependencies, as the dynamic linker resolves them),
// and not during the run (this process's maps after running the same code in-process).
TEST(LoadedLibraries, ACsvRunLoadsNeitherMpiNorHdf5) {
  const std::string dir = freshDir("maps");
  ASSERT_EQ(run({"run", "chain", "--param", "n=2", "--t-end", "1", "--out", dir + "/c.csv", "--quiet"}).status, 0);
  ASSERT_EQ(run({"run", "chain", "--param", "n=2", "--t-end", "1", "--out", dir + "/c.mat", "--quiet"}).status, 0);
  ASSERT_EQ(run({"list"}).status, 0);
  const std::string maps = readWholeFile("/proc/self/maps");
  ASSERT_NE(maps.find("libc"), std::string::npos);  // the file is what it should be
  for (const char* library : {"libmpi", "libopen-pal", "libhdf5", "libmatio", "libhwloc", "libevent", "libpmix"})
    EXPECT_EQ(maps.find(library), std::string::npos) << library << " is mapped";
  // The acausim program's start-up libraries (what ldd prints).
  int pipeEnds[2];
  ASSERT_EQ(::pipe(pipeEnds), 0);
  const pid_t child = fork();
  if (child == 0) {
    dup2(pipeEnds[1], 1);
    ::close(pipeEnds[0]);
    setenv("LD_TRACE_LOADED_OBJECTS", "1", 1);
    execl(ACAUSIM_BINARY, ACAUSIM_BINARY, "list", (char*)nullptr);
    _exit(127);
  }
  ::close(pipeEnds[1]);
  std::string loaded;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipeEnds[0], buffer, sizeof buffer)) > 0;) loaded.append(buffer, static_cast<std::size_t>(n));
  ::close(pipeEnds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_NE(loaded.find("libc.so"), std::string::npos) << loaded;
  for (const char* library : {"libmpi", "libopen-pal", "libhdf5", "libmatio", "libhwloc", "libevent", "libpmix", "libcairo", "libfontconfig"})
    EXPECT_EQ(loaded.find(library), std::string::npos) << library << " is loaded at start:\n" << loaded;
}

// The acausim program run as a child with the dynamic linker's trace of every file it opens,
// at start and by dlopen (LD_DEBUG=files, written to stderr): its exit status and that trace.
struct ProgramRun {
  int status = -1;
  std::string trace;
};
ProgramRun runProgram(const std::vector<std::string>& args, const std::string& cairoPlugin = "") {
  const std::string traceFile = freshDir("trace") + "/stderr.txt";
  const pid_t child = fork();
  if (child == 0) {
    const int fd = ::open(traceFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    setenv("LD_DEBUG", "files", 1);
    if (cairoPlugin.empty()) unsetenv("ACAUSIM_CAIRO_PLUGIN");
    else setenv("ACAUSIM_CAIRO_PLUGIN", cairoPlugin.c_str(), 1);
    std::vector<char*> argv{const_cast<char*>(ACAUSIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ACAUSIM_BINARY, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readWholeFile(traceFile)};
}

// Issue 13: Cairo (and fontconfig, freetype, pixman, X11 under it) is in the plugin
// libacausim_cairo.so, loaded by the first PNG or text measurement: a CSV run and `list`
// never open it; a PNG plot does, and writes a PNG; without the plugin a PNG plot fails with
// exit 3 naming where it looked, and an SVG plot is still written (text measured from the
// built-in table).
TEST(LoadedLibraries, NeitherListNorACsvRunLoadsCairoAPngPlotDoes) {
  const std::string dir = freshDir("cairo");
  const ProgramRun csv = runProgram({"run", "chain", "--param", "n=2", "--t-end", "1", "--out", dir + "/c.csv", "--quiet"});
  const ProgramRun list = runProgram({"list"});
  for (const ProgramRun* r : {&csv, &list}) {
    ASSERT_EQ(r->status, 0) << r->trace;
    ASSERT_NE(r->trace.find("file=libc.so.6"), std::string::npos) << r->trace;  // the trace is what it should be
    for (const char* library : {"libacausim_cairo", "libcairo", "libfontconfig", "libfreetype", "libpixman", "libX11"})
      EXPECT_EQ(r->trace.find(library), std::string::npos) << library << " is loaded";
  }

  const ProgramRun png = runProgram({"plot", dir + "/c.csv", "--out", dir + "/c.png", "--quiet"});
  ASSERT_EQ(png.status, 0) << png.trace;
  EXPECT_NE(png.trace.find("libacausim_cairo.so"), std::string::npos);  // through the plugin ...
  EXPECT_NE(png.trace.find("file=libcairo.so"), std::string::npos);     // ... which brings Cairo
  // a PNG: the signature, then the IHDR chunk with a picture's size (read here byte by byte)
  const std::string bytes = readWholeFile(dir + "/c.png");
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  EXPECT_GT(be32(16), 400u);  // width, at 2 device pixels per scene pixel
  EXPECT_GT(be32(20), 200u);  // height

  const std::string missing = dir + "/nowhere/libacausim_cairo.so";
  const ProgramRun without = runProgram({"plot", dir + "/c.csv", "--out", dir + "/d.png"}, missing);
  EXPECT_EQ(without.status, 3);
  EXPECT_NE(without.trace.find("the Cairo plugin libacausim_cairo.so could not be loaded (tried: " + missing + ")"), std::string::npos)
      << without.trace;
  EXPECT_NE(without.trace.find("cannot write '" + dir + "/d.png'"), std::string::npos) << without.trace;
  EXPECT_FALSE(fs::exists(dir + "/d.png"));
  EXPECT_FALSE(fs::exists(dir + "/d.png.tmp"));
  const ProgramRun svg = runProgram({"plot", dir + "/c.csv", "--out", dir + "/d.svg", "--quiet"}, missing);
  EXPECT_EQ(svg.status, 0) << svg.trace;
  EXPECT_EQ(svg.trace.find("file=libcairo"), std::string::npos);
  EXPECT_NE(readWholeFile(dir + "/d.svg").find("<polyline"), std::string::npos);
}

// ---------------------------------------------------------------- the smaller items

TEST(CommandLineChecks, ShortParameterNamesContradictionsNegativeStepsAndFormats) {
  const Output m = run({"run", "chain", "--param", "m=-1"});
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.err.find("unknown parameter 'm' in model 'chain'; did you mean 'rod1.m', 'rod2.m'"), std::string::npos) << m.err;
  const Output both = run({"run", "pendulum_cartesian", "--interpolate-outputs", "--step-onto-outputs"});
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("contradict"), std::string::npos) << both.err;
  const Output twice = run({"run", "pendulum_cartesian", "--t-end", "1", "--t-end", "2"});
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("--t-end is given twice"), std::string::npos) << twice.err;
  const Output step = run({"run", "pendulum_cartesian", "--max-step", "-1"});
  EXPECT_EQ(step.status, 2);
  EXPECT_NE(step.err.find("--max-step must be a non-negative"), std::string::npos) << step.err;
  for (const char* bad : {"--dt", "--rtol", "--atol"}) EXPECT_EQ(run({"run", "pendulum_cartesian", bad, "-1"}).status, 2) << bad;
  const Output rtol = run({"run", "pendulum_cartesian", "--rtol", "1"});
  EXPECT_NE(rtol.err.find("--rtol: must lie in [1e-14, 1)"), std::string::npos) << rtol.err;
  const Output before = run({"run", "pendulum_cartesian", "--t-end", "-1"});
  EXPECT_NE(before.err.find("--t-end: the end time -1 is before the start time 0"), std::string::npos) << before.err;
  const Output tiny = run({"run", "pendulum_cartesian", "--dt", "1e-300"});
  EXPECT_NE(tiny.err.find("--dt: 1e-300 is too small"), std::string::npos) << tiny.err;
  // an output grid beyond 1e8 rows: refused up front with the number, unless forced
  const Output grid = run({"run", "pendulum_cartesian", "--t-end", "1e7", "--dt", "0.01"});
  EXPECT_EQ(grid.status, 2);
  EXPECT_NE(grid.err.find("the output grid has 1000000002 rows"), std::string::npos) << grid.err;
  EXPECT_NE(grid.err.find("--force"), std::string::npos) << grid.err;
  const Output forced = run({"run", "pendulum_cartesian", "--t-end", "1e7", "--dt", "0.01", "--force", "--max-steps", "20"});
  EXPECT_EQ(forced.status, 1) << forced.err;  // past the check: the run starts (and meets its step budget)
  EXPECT_NE(forced.err.find("exceeded 20 integrator steps"), std::string::npos) << forced.err;

  // formats follow the extension, in any case; a name without one is refused
  const std::string dir = freshDir("formats");
  ASSERT_EQ(run({"run", "pendulum_cartesian", "--t-end", "0.5", "--out", dir + "/X.MAT", "--quiet"}).status, 0);
  EXPECT_EQ(acausim::readMatFile(dir + "/X.MAT").values("time").back(), 0.5);
  for (const char* name : {"/X", "/x.txt"}) {
    const Output o = run({"run", "pendulum_cartesian", "--out", dir + name});
    EXPECT_EQ(o.status, 2) << name;
    EXPECT_NE(o.err.find("name a .csv or .mat file"), std::string::npos) << o.err;
  }
  // the unknown-command message lists every command
  const Output unknown = run({"frobnicate"});
  EXPECT_NE(unknown.err.find("list, describe, run, sweep, sweep-merge"), std::string::npos) << unknown.err;
}

// An unwritable .mat or --summary is found before anything is compiled or simulated: no
// result file appears, whatever the order of the flags.
TEST(CommandLineChecks, UnwritableDestinationsAreFoundBeforeTheSimulation) {
  const std::string dir = freshDir("destinations");
  const Output mat = run({"run", "pendulum_cartesian", "--summary", dir + "/s.json", "--out", dir + "/no/x.mat"});
  EXPECT_EQ(mat.status, 3);
  EXPECT_NE(mat.err.find("cannot write '" + dir + "/no/x.mat': No such file or directory"), std::string::npos) << mat.err;
  const Output summary = run({"run", "pendulum_cartesian", "--out", dir + "/x.csv", "--summary", dir + "/no/s.json"});
  EXPECT_EQ(summary.status, 3);
  EXPECT_NE(summary.err.find("cannot write '" + dir + "/no/s.json'"), std::string::npos) << summary.err;
  EXPECT_EQ(entries(dir), 0u);  // neither the CSV nor the summary of the first
  const Output directory = run({"run", "pendulum_cartesian", "--summary", dir});
  EXPECT_EQ(directory.status, 3);
  EXPECT_NE(directory.err.find("it is a directory"), std::string::npos) << directory.err;
}

// A failed run's summary has the time the run reached (not 0), its rows, and no invented
// solver statistics (null: the simulation reports them only when it returns).
TEST(CommandLineChecks, AFailedRunsSummaryHasTheTimeItReached) {
  const std::string dir = freshDir("failed");
  const Output o = run({"run", "pendulum_cartesian", "--max-steps", "300", "--t-end", "2", "--out", dir + "/f.csv", "--summary", dir + "/f.json"});
  EXPECT_EQ(o.status, 1);
  const std::string json = readWholeFile(dir + "/f.json");
  const std::string csv = readWholeFile(dir + "/f.csv");
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  const double reached = std::stod(last.substr(0, last.find(',')));
  EXPECT_GT(reached, 0.3);
  std::ostringstream endTime;
  endTime << "\"end_time\": " << reached;
  EXPECT_NE(json.find(endTime.str()), std::string::npos) << json;
  EXPECT_NE(json.find("\"steps\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"rows\": " + std::to_string(std::count(csv.begin(), csv.end(), '\n') - 1)), std::string::npos) << json;
}
