// Reading `apfplan.tune/1` files (tuner.h), apart from tuner.cc so that the loader builds and
// is fuzzed (fuzz/sweep_fuzz.cc) without NLopt and the runner.
#include "core/sweep/tuner.h"

#include <algorithm>

#include "core/common/file_io.h"
#include "core/scenario/json_reader.h"
#include "core/sweep/spec_json.h"

namespace apfplan::sweep {

namespace {

namespace sj = scenario_json;
using sj::JsonReader;

TuneParam read_tune_param(const JsonReader& r, const ParamSpec& spec) {
  r.check_keys({"from", "to", "start", "scale"});
  TuneParam p;
  p.spec = &spec;
  p.from = spec.min_value;
  p.to = spec.max_value;
  if (const auto f = r.optional("from")) p.from = spec_json::read_param_value(*f, spec);
  if (const auto t = r.optional("to")) {
    p.to = spec_json::read_param_value(*t, spec);
    if (!(p.to > p.from)) {
      t->fail("must be > from = " + sj::format_number(p.from) + " (got " +
              sj::format_number(p.to) + ")");
    }
  } else if (!(p.to > p.from)) {
    r.fail_at("to", "must be given and be > from = " + sj::format_number(p.from));
  }
  p.scale = spec_json::read_scale(r);
  if (p.scale == ValueScale::kLog && !(p.from > 0.0)) {
    r.fail_at("from", "must be given and be > 0 with scale log (the range starts at " +
                          sj::format_number(p.from) + ")");
  }
  if (const auto s = r.optional("start")) {
    const double v = spec_json::read_param_value(*s, spec);
    if (v < p.from || v > p.to) {
      s->fail("must be within [" + sj::format_number(p.from) + ", " + sj::format_number(p.to) +
              "] (got " + sj::format_number(v) + ")");
    }
    p.start = v;
  }
  return p;
}

TuneSpec read_tune(const JsonReader& root, const std::filesystem::path& base_dir) {
  spec_json::check_schema(root, kTuneSchema);
  root.check_keys({"schema", "name", "description", "scenarios", "suite", "guide", "variant",
                   "sampling", "seed", "algorithm", "max_evaluations", "initial_step", "parameters",
                   "objective", "weights"});
  TuneSpec spec;
  spec.name = spec_json::read_name(root);
  spec.description = root.optional_string("description", "");
  if (const auto suite = root.optional("suite")) {
    if (root.has("scenarios")) {
      suite->fail("name the tuned scenarios with /scenarios or /suite, not both");
    }
    const std::string text = suite->string();
    if (text.empty()) suite->fail("must be a suite file path (got an empty string)");
    spec.suite = base_dir / text;
  } else {
    if (!root.has("scenarios")) {
      root.fail("missing required key 'scenarios' (or 'suite', a suite file)");
    }
    spec.scenarios = spec_json::read_scenario_entries(root.required("scenarios"), base_dir);
  }
  {
    const JsonReader v = spec_json::required_renamed(root, "guide", "variant");
    const auto kind = v.is_string() ? parse_guide(v.string()) : std::nullopt;
    if (!kind) {
      v.fail("must be one of traditional | dp | rrt | apf (got " + sj::describe(v.json()) + ")");
    }
    spec.guide = *kind;
  }
  if (root.has("sampling")) {
    spec.sampling = root.required_choice("sampling", {"adaptive", "uniform"}) == 0
                        ? SamplingMode::kAdaptive
                        : SamplingMode::kUniform;
  }
  if (const auto s = root.optional("seed")) spec.seed = s->integer(0, 2147483647);
  static const std::vector<std::string_view> kAlgorithms = {"bobyqa", "cobyla", "neldermead"};
  spec.algorithm = static_cast<TuneAlgorithm>(root.required_choice("algorithm", kAlgorithms));
  spec.max_evaluations = root.required_integer("max_evaluations", 1, 100000);
  spec.initial_step =
      root.optional_number("initial_step", sj::Bound::above(0.0, 1.0, ""), spec.initial_step);

  const JsonReader params = root.required("parameters");
  params.expect_object();
  if (params.keys().empty()) params.fail("must name at least one parameter to tune");
  for (const auto& key : params.keys()) {
    const ParamSpec* p = find_param(key);
    if (p == nullptr) params.fail_at(key, "unknown parameter (apfplan params lists them)");
    if (p->group() == "simulation") {
      params.fail_at(key, "simulation parameters cannot be tuned (they define the experiment)");
    }
    if (p->type == ParamType::kChoice) {
      params.fail_at(key, "a choice parameter cannot be tuned (sweep its names instead)");
    }
    spec.params.push_back(read_tune_param(params.required(key), *p));
  }
  std::sort(spec.params.begin(), spec.params.end(), [](const TuneParam& a, const TuneParam& b) {
    return spec_json::registry_index(a.spec) < spec_json::registry_index(b.spec);
  });
  if (root.has("objective")) {
    spec.objective = root.required_choice("objective", {"in_band", "band_eq4"}) == 0
                         ? TuneObjective::kInBand
                         : TuneObjective::kBandEq4;
  }
  if (const auto w = root.optional("weights")) {
    w->check_keys({"in_band", "yaw_rate_rms", "collision"});
    const auto nonneg = sj::Bound::closed(0.0, 1e9, "");
    spec.weights.in_band = w->optional_number("in_band", nonneg, spec.weights.in_band);
    spec.weights.yaw_rate_rms =
        w->optional_number("yaw_rate_rms", sj::Bound::closed(0.0, 1e9, "s/rad"),
                           spec.weights.yaw_rate_rms);
    spec.weights.collision = w->optional_number("collision", nonneg, spec.weights.collision);
  }
  return spec;
}

}  // namespace

std::string_view to_string(TuneObjective objective) {
  return objective == TuneObjective::kBandEq4 ? "band_eq4" : "in_band";
}

std::string_view to_string(TuneAlgorithm algorithm) {
  switch (algorithm) {
    case TuneAlgorithm::kBobyqa:
      return "bobyqa";
    case TuneAlgorithm::kCobyla:
      return "cobyla";
    case TuneAlgorithm::kNelderMead:
      return "neldermead";
  }
  return "bobyqa";
}

Result<TuneSpec> parse_tune(std::string_view text, std::string_view source,
                            const std::filesystem::path& base_dir) {
  return spec_json::parse_spec<TuneSpec>(
      text, source, "tune file", [&](const JsonReader& root) { return read_tune(root, base_dir); });
}

Result<TuneSpec> load_tune(const std::filesystem::path& path) {
  return spec_json::load_spec<TuneSpec>(path, parse_tune);
}

}  // namespace apfplan::sweep
