// The status and reason of every cycle in ego.csv (issue 15).
#include "core/experiment/run_files.h"

#include <gtest/gtest.h>

#include "core/common/csv.h"
#include "tests/common/braking_run.h"

namespace apfplan {
namespace {

using testing::braking_once;

TEST(EgoCsv, EveryCycleHasAStatusAndAOneWordReason) {
  const CsvTable t = ego_table(braking_once());
  const CsvData d = parse_csv(t.text());
  const int status = d.column("status"), reason = d.column("reason");
  ASSERT_GE(status, 0);
  ASSERT_EQ(reason, status + 1);
  ASSERT_EQ(d.rows.size(), 50u);
  EXPECT_EQ(d.rows[0][static_cast<std::size_t>(reason)], "none");
  EXPECT_EQ(d.rows[20][static_cast<std::size_t>(status)], "emergency");
  EXPECT_EQ(d.rows[20][static_cast<std::size_t>(reason)], "emergency");
  EXPECT_EQ(d.rows[30][static_cast<std::size_t>(status)], "fallback");
  EXPECT_EQ(d.rows[30][static_cast<std::size_t>(reason)], "rrt_unsolved");
}

}  // namespace
}  // namespace apfplan
