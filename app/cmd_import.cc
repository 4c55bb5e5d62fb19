#include <iostream>

#include "app/args.h"
#include "app/commands.h"
#include "core/commonroad/importer.h"
#include "core/common/file_io.h"

namespace apfplan::cli {

const char* const kImportHelp =
    "usage: apfplan import FILE.xml --out SCENARIO.json [--planning-problem ID]\n\n"
    "Converts a CommonRoad scenario (XML, format 2018b or 2020a) and one of its planning\n"
    "problems (default: the first) into an apfplan.scenario/1 file. `apfplan run FILE.xml`\n"
    "does the same import in memory. What it makes of the file:\n"
    "  road       the route: the shortest way on the lanelet graph (successors, and\n"
    "             same-direction neighbours as lane changes) from the lanelet holding the\n"
    "             initial state to the goal's lanelets or shapes; a junction is taken along\n"
    "             it. The reference line runs along a successor chain beside the whole\n"
    "             route (road.reference_points, smoothed into a C2 line within 0.1 m in x\n"
    "             and y of the map's centre line: road.reference_tolerance);\n"
    "             adjacentLeft / adjacentRight lanelets become lanes, opposite-direction ones\n"
    "             oncoming lanes (road.oncoming_left / _right); their bounds road.lane_edges\n"
    "             every 1 m; speed limits from max-speed signs, else from the recorded\n"
    "             traffic (road.speed_limits)\n"
    "  obstacles  car, taxi, priorityVehicle, motorcycle -> vehicle; truck, bus -> truck;\n"
    "             bicycle; pedestrian; parkedVehicle -> static vehicle; constructionZone ->\n"
    "             static barrier; recorded states -> \"motion\": \"trajectory\"; circles and\n"
    "             polygons -> their bounding rectangle (a warning); a recorded obstacle\n"
    "             exists from its first state to its last; the ego's own recording is left\n"
    "             out (a warning)\n"
    "  ego        CommonRoad's vehicle 2 (BMW 320i, KS2): 4.508 m x 1.610 m; target speed:\n"
    "             the road's highest speed limit (the initial speed without one); an\n"
    "             uncertain initial state (a shape or an interval) takes its centre\n"
    "             (a warning)\n"
    "  goal       kept (time interval, lanelets or shapes, velocity and orientation\n"
    "             intervals): a run's summary.json says whether and when it was reached\n"
    "  simulation timeStepSize up to the goal's last time step\n"
    "Refused, with one line naming the lanelet or element: a goal no route reaches (naming\n"
    "both lanelets), a route whose lane changes no successor chain runs beside, a start off\n"
    "every lanelet.\n\n"
    "Warnings (one line each) go to stderr. Every error is one line 'FILE: ELEMENT_PATH:\n"
    "message', e.g. x.xml: /commonRoad/lanelet[@id='31']/leftBound: 3 points, rightBound has 4\n"
    "The output is written to a temporary name and renamed.\n\n"
    "Exit codes: 0 written, 1 the output could not be written, 2 bad arguments or input.\n";

int run_import(const std::vector<std::string>& argv) {
  Args args({"out", "planning-problem"}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan import: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1 || !args.value("out")) {
    std::cerr << "apfplan import: need one FILE.xml and --out SCENARIO.json (apfplan import --help)\n";
    return kExitUsage;
  }
  const std::string file = args.positional().front();
  auto imported = import_commonroad_file(file, args.value("planning-problem").value_or(""));
  if (!imported) {
    std::cerr << imported.error().message << "\n";
    return kExitUsage;
  }
  const std::string text = scenario_text(*imported);
  // The document must load as a scenario; an import that makes one the loader rejects is
  // reported, not written.
  if (auto loaded = load_imported(*imported, file); !loaded) {
    std::cerr << loaded.error().message << "\n";
    return kExitUsage;
  }
  for (const std::string& w : imported->warnings) std::cerr << "warning: " << w << "\n";
  if (Status st = write_file_atomic(*args.value("out"), text); !st) {
    std::cerr << "apfplan import: " << st.error().message << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace apfplan::cli
