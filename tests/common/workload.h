#pragma once

// How much work the whole-batch tests do. The asan preset (AddressSanitizer + UBSan, several
// times slower than a release build) runs every test of the suite, and the few that replay a
// whole batch (1,000 QPs against Ipopt, 100 stress scenarios) on a smaller workload of the
// same kind, so that the README test command stays well inside the CI budget. The release
// build runs the full workload. tests/CMakeLists.txt defines APFPLAN_INSTRUMENTED.
namespace apfplan::testing {

#if APFPLAN_INSTRUMENTED
inline constexpr bool kInstrumented = true;
#else
inline constexpr bool kInstrumented = false;
#endif

// `full` in an uninstrumented build, `instrumented` under the sanitizers.
constexpr int workload(int full, int instrumented) { return kInstrumented ? instrumented : full; }

}  // namespace apfplan::testing
