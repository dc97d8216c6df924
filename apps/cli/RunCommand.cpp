// acausim run MODEL [options]: one simulation, its rows to a CSV or .mat file, its summary
// to stdout and a JSON file.
//
// Order: the command line and the settings are checked first (the model's defaults under
// the flags, engine/registry/RunSettings.h), then the result destinations (a run never
// starts for results it could not write), then the model is compiled and every --param
// name checked, and only then does the simulation start. Rows stream to the result file;
// the only rows kept in memory are those the model's summary reads, up to --summary-memory
// (engine/registry/SummaryTable.h). After a failure the rows up to it are kept (a complete
// file), and the summary JSON is still written, with the time the run reached.
#include <chrono>
#include <iostream>
#include <memory>
#include <new>

#include "acausim/apps/cli/Command.h"
#include "acausim/apps/cli/CompiledRun.h"
#include "acausim/apps/cli/ReportCommand.h"
#include "acausim/apps/cli/RunArguments.h"
#include "acausim/batch/ExitStatus.h"
#include "acausim/engine/io/AtomicFile.h"
#include "acausim/engine/io/CsvWriter.h"
#include "acausim/engine/io/MatWriter.h"
#include "acausim/engine/io/OutputError.h"
#include "acausim/engine/io/SummaryJson.h"
#include "acausim/engine/model/ModelError.h"
#include "acausim/engine/registry/ParameterNames.h"
#include "acausim/engine/registry/RunSettings.h"
#include "acausim/engine/registry/SummaryTable.h"
#include "acausim/engine/solve/ParameterValues.h"

namespace acausim::cli {

namespace {

// Problems of the settings, said with the flags that set them.
void requireValidSettings(const SimulationOptions& options, bool force) {
  const auto problems = checkRunSettings(options, force, "--force");
  if (problems.empty()) return;
  std::string text;
  for (const auto& p : problems) text += (text.empty() ? "" : "\nacausim: ") + flagOf(p.setting) + ": " + p.message;
  throw UsageError(text);
}

std::function<void(double)> progressLine(double tEnd, std::ostream& err) {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [last, tEnd, &err](double t) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::milliseconds(200) && t < tEnd) return;
    *last = now;
    err << "\r  t = " << t << " / " << tEnd << " s (" << static_cast<int>(100.0 * t / std::max(tEnd, 1e-300)) << "%)   "
        << (t >= tEnd ? "\n" : "") << std::flush;
  };
}

}  // namespace

int runCommand(const ModelRegistry& models, const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  RunArguments a = parseRunArguments(args, 2);
  if (!a.report.empty() && a.out.empty()) {
    a.out = reportResultPath(a.report);
    a.format = ResultFormat::Csv;
  }
  const ModelDefinition& definition = requireModel(models, a.model);
  SimulationOptions options = runOptions(a, definition.defaults);
  requireValidSettings(options, a.force);
  if (!a.sensitivities.empty() && options.integrator != IntegratorKind::Ida)
    throw UsageError(std::string("--sensitivity: forward sensitivities are integrated by IDAS; --solver ") + integratorName(options.integrator) +
                     " has none (use --solver ida)");
  for (const std::string& name : a.sensitivities)
    if (isStructuralParameter(definition, name))
      throw UsageError("--sensitivity " + name + ": a structural parameter changes the equations (compiled once per value); only "
                       "finite differences of whole runs differentiate by it");
  // The destinations, before anything is compiled or simulated.
  if (!a.out.empty()) checkWritable(a.out);
  if (!a.summary.empty()) checkWritable(a.summary);

  std::vector<std::pair<std::string, double>> overrides;
  const CompiledRun run = compileFor(definition, a.parameters, overrides);
  for (const auto& [name, value] : overrides) requireParameter(definition, *run.model, name);
  // A sensitivity direction that is no parameter is a bad command line (start(VARIABLE) is
  // checked by the run, which knows the start values).
  for (const std::string& name : a.sensitivities)
    if (name.rfind("start(", 0) != 0) requireParameter(definition, *run.model, name);
  ParameterValues parameters(run.model);
  for (const auto& [k, v] : overrides) parameters.set(k, v);
  if (a.progress) options.progress = progressLine(options.endTime, err);

  RunSummary summary;
  summary.model = definition.name;
  summary.options = options;
  const auto values = parameters.evaluate();
  for (int p = 0; p < run.model->parameterCount(); ++p) summary.parameters[run.model->system().parameters[p].name] = values[p];
  for (const auto& [k, v] : run.structural) summary.parameters[k] = v;

  const std::size_t budget = a.summaryMemoryMiB ? *a.summaryMemoryMiB << 20 : kDefaultSummaryBudgetBytes;
  SummaryTable table(budget, static_cast<bool>(definition.summarize));
  std::unique_ptr<CsvWriter> csv;
  std::unique_ptr<MatWriter> mat;
  if (a.format == ResultFormat::Mat) {
    std::vector<MatParameter> matParameters;
    for (int p = 0; p < run.model->parameterCount(); ++p)
      matParameters.push_back({run.model->system().parameters[p].name, values[p], run.model->system().parameters[p].description});
    // A single run records no checksum of its result (a sweep's records do, for --resume).
    mat = std::make_unique<MatWriter>(a.out, matParameters, FileChecksum::Skip);
    if (!mat->error().empty()) throw OutputError(mat->error());
  } else if (a.format == ResultFormat::Csv) {
    csv = std::make_unique<CsvWriter>(a.out, FileChecksum::Skip);
  }
  std::vector<ResultSink*> sinks{&table};
  if (csv) sinks.push_back(csv.get());
  if (mat) sinks.push_back(mat.get());
  ResultFanOut fan(sinks);
  Simulation simulation(run.model, parameters);
  int status = kExitSuccess;
  auto fail = [&](int code, const std::string& message) {
    if (status == kExitSuccess || code == kExitOutput) status = code;
    if (summary.status != "failed") {
      summary.status = "failed";
      summary.message = message;
    }
    err << "acausim: " << message << "\n";
  };
  try {
    summary.report = simulation.run(options, fan);
  } catch (const ModelError& e) {
    fail(kExitSimulationFailed, definition.name + ": " + e.what());
  } catch (const OutputError& e) {
    fail(kExitOutput, e.what());
  } catch (const std::bad_alloc&) {
    fail(kExitOutput, definition.name + ": out of memory at t = " + std::to_string(table.lastTime(options.startTime)));
  }
  // The writers committed their files in end() (also after a failure); a failed commit is an
  // I/O error even when the run itself went well.
  for (const std::string* error : {csv ? &csv->error() : nullptr, mat ? &mat->error() : nullptr})
    if (error && !error->empty() && summary.message != *error) fail(kExitOutput, *error);
  summary.rows = table.rows();
  if (status != kExitSuccess) {
    summary.report.endTime = table.lastTime(options.startTime);
    summary.statisticsKnown = false;
    const std::size_t kept = csv ? (csv->committed() ? csv->rows() : 0) : mat ? (mat->written() ? mat->rows() : 0) : 0;
    if (!a.out.empty() && status == kExitSimulationFailed)
      err << "acausim: " << kept << " rows up to the failure (t = " << summary.report.endTime << " s) are in " << a.out << "\n";
  } else {
    try {
      summarizeRun(definition, table, parameters, summary);
    } catch (const ModelError& e) {
      fail(kExitSimulationFailed, definition.name + ": summary figures: " + e.what());
    }
  }
  if (!a.summary.empty()) {
    try {
      writeSummaryJson(a.summary, summary);
    } catch (const OutputError& e) {
      fail(kExitOutput, e.what());
    }
  }
  if (!a.quiet && status == kExitSuccess) {
    const SolverStatistics& st = summary.report.statistics;
    out << definition.name << ": simulated " << options.startTime << " .. " << summary.report.endTime << " s in "
        << st.wallSeconds * 1e3 << " ms; " << st.steps << " steps, " << st.residualEvaluations << " residual and "
        << st.jacobianEvaluations << " Jacobian evaluations, " << st.stateReselections << " state re-selections, " << st.events
        << " events\n";
    if (summary.report.terminated) out << "  terminated at t = " << summary.report.endTime << ": " << summary.report.terminationReason << "\n";
    if (!options.sensitivities.empty()) {
      out << "  sensitivities (IDAS, " << summary.report.sensitivities.residualEvaluations
          << " sensitivity residual evaluations): d(x)/d(q) columns for q =";
      for (const auto& q : options.sensitivities) out << " " << q;
      out << "\n";
    }
    for (const auto& [k, v] : summary.figures) out << "  " << k << " = " << v << "\n";
    for (const auto& [k, v] : summary.flags) out << "  " << k << " = " << v << "\n";
    for (const auto& note : summary.notes) out << "  note: " << note << "\n";
  }
  // The run record beside the result file and, with --report, the page (also after a failure).
  const int pictureStatus = writeRunPictures(*run.model, definition.description, values, summary, a.out, a.report, a.quiet, out, err);
  return status != kExitSuccess ? status : pictureStatus;
}

}  // namespace acausim::cli
