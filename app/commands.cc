#include "app/commands.h"

namespace apfplan::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"validate", "check scenario files against apfplan.scenario/1", kValidateHelp, run_validate},
      {"import", "convert a CommonRoad scenario (XML 2018b / 2020a) into a scenario file",
       kImportHelp, run_import},
      {"reproduce", "run the paper's comparison: 2 scenarios x 4 guides x 2 samplings, tables",
       kReproduceHelp, run_reproduce},
      {"run", "simulate scenarios x guides closed-loop; CSV, summaries, tables, manifest", kRunHelp,
       run_run},
      {"benchmark",
       "run CommonRoad folders x guides: solved, collisions, feasibility per file; "
       "shardable",
       kBenchmarkHelp, run_benchmark},
      {"plan", "run one planning cycle and write its layers (path, corridor, samples, ...)",
       kPlanHelp, run_plan},
      {"sweep",
       "run a parameter sweep file on a thread pool into DIR/sweep.sqlite (resumable, "
       "shardable)",
       kSweepHelp, run_sweep},
      {"merge", "merge the sweep.sqlite databases of a sweep's shards", kMergeHelp, run_merge},
      {"export", "write a sweep database's tables as CSV", kExportHelp, run_export},
      {"sweep-report", "Markdown tables and figures of a sweep: best/worst runs, effects",
       kSweepReportHelp, run_sweep_report},
      {"tune", "NLopt tuning of planner parameters over scenarios; a planner override block",
       kTuneHelp, run_tune},
      {"evaluate",
       "run a suite of generated passing scenarios x guides; the lateral gap "
       "against the band of Eq. 4, pass by pass",
       kEvaluateHelp, run_evaluate},
      {"stress",
       "random-scenario stress test: N generated scenarios x 4 guides; crashes, "
       "NaNs, collisions",
       kStressHelp, run_stress},
      {"render", "draw the paper's figures (PNG) from the files of a run folder", kRenderHelp,
       run_render},
      {"params", "list every parameter: name, unit, default, range, doc", kParamsHelp, run_params},
  };
  return table;
}

}  // namespace apfplan::cli
