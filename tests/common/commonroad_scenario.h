#pragma once

// A scenario from a CommonRoad document the test wrote (tests/common/commonroad_xml.h), imported
// and loaded as `apfplan run` does; a failure of either step is a test failure.
#include <gtest/gtest.h>

#include <string>

#include "core/commonroad/importer.h"
#include "tests/common/commonroad_xml.h"

namespace apfplan::testing {

/// `body` (cr:: elements) as the file `name`, imported and loaded.
inline Scenario imported_scenario(const std::string& body, const std::string& name) {
  auto imported = import_commonroad(cr::document(body), name);
  EXPECT_TRUE(imported.ok()) << (imported ? "" : imported.error().message);
  auto scenario = load_imported(*imported, name);
  EXPECT_TRUE(scenario.ok()) << (scenario ? "" : scenario.error().message);
  return std::move(scenario).value();
}

}  // namespace apfplan::testing
