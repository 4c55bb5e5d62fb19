#include "core/sweep/sweep_spec.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/common/file_io.h"
#include "core/scenario/json_reader.h"
#include "core/sweep/spec_json.h"

namespace apfplan::sweep {

namespace {

namespace sj = scenario_json;
using sj::InputError;
using sj::JsonReader;
using spec_json::make_error;
using spec_json::registry_index;

constexpr int kMaxListValues = 100000;
constexpr int kMaxSeed = 2147483647;

std::vector<Guide> read_guides(const JsonReader& r) {
  const std::string expected = "traditional | dp | rrt | apf";
  if (r.is_string()) {
    if (r.string() == "all") return {std::begin(kAllGuides), std::end(kAllGuides)};
    r.fail("must be \"all\" or a list of " + expected + " (got " + sj::describe(r.json()) + ")");
  }
  if (r.size() == 0) r.fail("must list at least one guide (" + expected + ")");
  std::vector<Guide> out;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JsonReader e = r.element(i);
    const auto kind = e.is_string() ? parse_guide(e.string()) : std::nullopt;
    if (!kind) e.fail("must be one of " + expected + " (got " + sj::describe(e.json()) + ")");
    if (std::find(out.begin(), out.end(), *kind) != out.end()) e.fail("duplicate guide");
    out.push_back(*kind);
  }
  return out;
}

std::vector<SamplingMode> read_sampling(const JsonReader& r) {
  if (r.is_string()) {
    if (r.string() == "both") return {SamplingMode::kAdaptive, SamplingMode::kUniform};
    r.fail("must be \"both\" or a list of adaptive | uniform (got " + sj::describe(r.json()) +
           ")");
  }
  if (r.size() == 0) r.fail("must list at least one sampling mode (adaptive | uniform)");
  std::vector<SamplingMode> out;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JsonReader e = r.element(i);
    const std::string text = e.is_string() ? e.string() : "";
    if (text != "adaptive" && text != "uniform") {
      e.fail("must be one of adaptive | uniform (got " + sj::describe(e.json()) + ")");
    }
    const SamplingMode mode = text == "adaptive" ? SamplingMode::kAdaptive : SamplingMode::kUniform;
    if (std::find(out.begin(), out.end(), mode) != out.end()) e.fail("duplicate sampling mode");
    out.push_back(mode);
  }
  return out;
}

std::vector<int> read_seeds(const JsonReader& r) {
  std::vector<int> out;
  if (r.json().is_object()) {
    r.check_keys({"from", "to"});
    const int from = r.required_integer("from", 0, kMaxSeed);
    const JsonReader to_r = r.required("to");
    const int to = to_r.integer(from, kMaxSeed);
    if (static_cast<long long>(to) - from >= kMaxListValues) {
      to_r.fail("at most " + std::to_string(kMaxListValues) + " seeds (got " +
                std::to_string(static_cast<long long>(to) - from + 1) + ")");
    }
    // long long: an int counter would overflow after to = kMaxSeed, the largest seed.
    for (long long s = from; s <= to; ++s) out.push_back(static_cast<int>(s));
    return out;
  }
  if (!r.json().is_array()) {
    r.fail("must be a list of seeds or {\"from\", \"to\"} (got " + sj::describe(r.json()) + ")");
  }
  if (r.size() == 0) r.fail("must list at least one seed");
  if (r.size() > static_cast<std::size_t>(kMaxListValues)) {
    r.fail("at most " + std::to_string(kMaxListValues) + " seeds");
  }
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JsonReader e = r.element(i);
    const int s = e.integer(0, kMaxSeed);
    if (std::find(out.begin(), out.end(), s) != out.end()) e.fail("duplicate seed");
    out.push_back(s);
  }
  return out;
}

SweepParam read_param(const JsonReader& r, const ParamSpec& spec) {
  SweepParam p;
  p.spec = &spec;
  if (r.json().is_array()) {
    if (r.size() == 0) r.fail("must list at least one value");
    if (r.size() > static_cast<std::size_t>(kMaxListValues)) {
      r.fail("at most " + std::to_string(kMaxListValues) + " values");
    }
    for (std::size_t i = 0; i < r.size(); ++i) {
      const JsonReader e = r.element(i);
      const double v = spec_json::read_param_value(e, spec);
      if (std::find(p.values.begin(), p.values.end(), v) != p.values.end()) {
        e.fail("duplicate value (got " + sj::describe(e.json()) + ")");
      }
      p.values.push_back(v);
    }
    return p;
  }
  if (!r.json().is_object()) {
    r.fail("must be a list of values, a {\"from\", \"to\", \"steps\"} range or a {\"from\", "
           "\"to\"} draw (got " + sj::describe(r.json()) + ")");
  }
  if (spec.type == ParamType::kChoice) {
    std::string names;
    for (const auto& c : spec.choices) names += (names.empty() ? "" : " | ") + std::string(c);
    r.fail("a choice parameter takes a list of its names (" + names + ")");
  }
  r.check_keys({"from", "to", "steps", "scale"});
  const JsonReader from_r = r.required("from"), to_r = r.required("to");
  p.from = spec_json::read_param_value(from_r, spec);
  p.to = spec_json::read_param_value(to_r, spec);
  if (!(p.to > p.from)) {
    to_r.fail("must be > from = " + sj::format_number(p.from) + " (got " +
              sj::format_number(p.to) + ")");
  }
  p.scale = spec_json::read_scale(r);
  if (p.scale == ValueScale::kLog && !(p.from > 0.0)) {
    from_r.fail("must be > 0 with scale log (got " + sj::format_number(p.from) + ")");
  }
  const auto steps_r = r.optional("steps");
  if (!steps_r) {
    p.drawn = true;
    return p;
  }
  const int steps = steps_r->integer(2, kMaxListValues);
  p.values = linspace(p.from, p.to, steps, p.scale);
  if (spec.type == ParamType::kInteger) {
    for (double& v : p.values) v = std::round(v);
    if (std::adjacent_find(p.values.begin(), p.values.end()) != p.values.end()) {
      steps_r->fail("gives repeated values after rounding to integers (use at most " +
                    std::to_string(static_cast<long long>(p.to - p.from) + 1) + " steps)");
    }
  }
  return p;
}

std::vector<SweepParam> read_params(const JsonReader& r) {
  r.expect_object();
  std::vector<SweepParam> out;
  for (const auto& key : r.keys()) {
    const ParamSpec* spec = find_param(key);
    if (spec == nullptr) r.fail_at(key, "unknown parameter (apfplan params lists them)");
    if (spec->name == "simulation.seed") {
      r.fail_at(key, "simulation.seed is swept with /seeds, not in /parameters");
    }
    out.push_back(read_param(r.required(key), *spec));
  }
  std::sort(out.begin(), out.end(), [](const SweepParam& a, const SweepParam& b) {
    return registry_index(a.spec) < registry_index(b.spec);
  });
  return out;
}

DrawSpec read_draw(const JsonReader& r) {
  r.check_keys({"method", "samples", "seed"});
  DrawSpec d;
  d.method = r.required_choice("method", {"uniform", "latin_hypercube"}) == 0
                 ? DrawMethod::kUniform
                 : DrawMethod::kLatinHypercube;
  d.samples = static_cast<std::size_t>(r.required_integer("samples", 1, 1'000'000));
  d.seed = static_cast<std::uint64_t>(r.required_integer("seed", 0, kMaxSeed));
  return d;
}

SweepSpec read_sweep(const JsonReader& root, const std::filesystem::path& base_dir) {
  spec_json::check_schema(root, kSweepSchema);  // before the keys: another schema has others
  root.check_keys({"schema", "name", "description", "scenarios", "guides", "variants", "sampling",
                   "seeds", "parameters", "draw"});
  SweepSpec spec;
  spec.name = spec_json::read_name(root);
  spec.description = root.optional_string("description", "");
  spec.scenarios = spec_json::read_scenario_entries(root.required("scenarios"), base_dir);
  const auto guides = spec_json::optional_renamed(root, "guides", "variants");
  spec.guides = guides ? read_guides(*guides) : std::vector<Guide>{Guide::kApf};
  const auto sampling = root.optional("sampling");
  spec.sampling =
      sampling ? read_sampling(*sampling) : std::vector<SamplingMode>{SamplingMode::kAdaptive};
  if (const auto seeds = root.optional("seeds")) spec.seeds = read_seeds(*seeds);
  if (const auto params = root.optional("parameters")) spec.params = read_params(*params);
  if (const auto draw = root.optional("draw")) spec.draw = read_draw(*draw);

  const bool any_drawn = std::any_of(spec.params.begin(), spec.params.end(),
                                     [](const SweepParam& p) { return p.drawn; });
  if (spec.draw && !any_drawn) {
    root.fail_at("draw",
                 "no parameter is drawn (a drawn parameter is {\"from\", \"to\"} without "
                 "\"steps\")");
  }
  for (const SweepParam& p : spec.params) {
    if (p.drawn && !spec.draw) {
      root.required("parameters")
          .fail_at(p.spec->name,
                   "a range without \"steps\" is drawn at random and needs /draw {\"method\", "
                   "\"samples\", \"seed\"}");
    }
  }
  // The size of the product, without overflow.
  double runs =
      static_cast<double>(spec.scenarios.size() * spec.guides.size() * spec.sampling.size()) *
      static_cast<double>(std::max<std::size_t>(1, spec.seeds.size()));
  for (const SweepParam& p : spec.params) {
    if (!p.drawn) runs *= static_cast<double>(p.values.size());
  }
  if (spec.draw) runs *= static_cast<double>(spec.draw->samples);
  if (runs > static_cast<double>(kMaxRuns)) {
    root.fail("expands to " + sj::format_number(runs) + " runs, more than the limit of " +
              std::to_string(kMaxRuns));
  }
  return spec;
}

}  // namespace

Result<SweepSpec> parse_sweep(std::string_view text, std::string_view source,
                              const std::filesystem::path& base_dir) {
  return spec_json::parse_spec<SweepSpec>(
      text, source, "sweep", [&](const JsonReader& root) { return read_sweep(root, base_dir); });
}

Result<SweepSpec> load_sweep(const std::filesystem::path& path) {
  return spec_json::load_spec<SweepSpec>(path, parse_sweep);
}

std::string canonical_value(const ParamSpec& spec, double value) {
  if (spec.type == ParamType::kChoice) {
    const auto i = static_cast<std::size_t>(value);
    return i < spec.choices.size() ? std::string(spec.choices[i]) : "?";
  }
  if (spec.type == ParamType::kInteger) return std::to_string(std::llround(value));
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string run_id(std::string_view scenario_sha256, Guide guide, SamplingMode sampling, int seed,
                   const std::vector<const ParamSpec*>& params, const std::vector<double>& values) {
  // The id's text keeps the word it had before the guide line was called `guide` everywhere
  // (issue 28), so that run ids, and the resumption of sweeps by them, stay as they were.
  std::string text = "apfplan.run/1\nscenario_sha256=" + std::string(scenario_sha256) +
                     "\nvariant=" + std::string(to_string(guide)) +
                     "\nsampling=" + std::string(to_string(sampling)) +
                     "\nseed=" + std::to_string(seed) + "\n";
  std::vector<std::size_t> order(params.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return registry_index(params[a]) < registry_index(params[b]);
  });
  for (const std::size_t i : order) {
    text += std::string(params[i]->name) + "=" + canonical_value(*params[i], values[i]) + "\n";
  }
  return sha256_hex(text).substr(0, 16);
}

namespace {

Status apply_run(Params& params, const SweepPlan& plan, const SweepRun& run) {
  if (Status st = set_param(params, "simulation.seed", run.seed); !st) return st;
  for (std::size_t j = 0; j < plan.params.size(); ++j) {
    if (Status st = set_param(params, plan.params[j]->name, run.values[j]); !st) return st;
  }
  return check_params(params);
}

}  // namespace

Result<std::vector<Scenario>> load_scenarios(const std::vector<ScenarioEntry>& entries,
                                             std::string_view source) {
  std::vector<Scenario> out;
  std::map<std::string, std::size_t> by_sha, by_name;
  for (const ScenarioEntry& entry : entries) {
    const std::string pointer = "/scenarios/" + std::to_string(entry.entry);
    auto scenario = load_scenario(entry.path);
    if (!scenario) return make_error(source, pointer, scenario.error().message);
    if (const auto it = by_sha.find(scenario->sha256); it != by_sha.end()) {
      return make_error(source, pointer,
                        entry.path.string() + " has the same content as " +
                            out[it->second].source_path + " (their runs would be the same)");
    }
    if (const auto it = by_name.find(scenario->name); it != by_name.end()) {
      return make_error(source, pointer,
                        entry.path.string() + ": name '" + scenario->name +
                            "' is also that of " + out[it->second].source_path);
    }
    by_sha[scenario->sha256] = by_name[scenario->name] = out.size();
    out.push_back(std::move(scenario).value());
  }
  return out;
}

namespace {

// The drawn parameters' values (registry order within a sample): one row per sample.
std::vector<std::vector<double>> draw_values(const SweepSpec& spec,
                                             const std::vector<std::size_t>& drawn) {
  const std::size_t samples = spec.draw ? spec.draw->samples : 1;
  const std::vector<double> unit =
      spec.draw ? unit_design(spec.draw->method, samples, drawn.size(), spec.draw->seed)
                : std::vector<double>{};
  std::vector<std::vector<double>> values(samples, std::vector<double>(drawn.size()));
  for (std::size_t k = 0; k < samples && spec.draw; ++k) {
    for (std::size_t d = 0; d < drawn.size(); ++d) {
      const SweepParam& p = spec.params[drawn[d]];
      double v = map_unit(unit[k * drawn.size() + d], p.from, p.to, p.scale);
      v = p.spec->type == ParamType::kInteger ? std::round(v) : round_significant(v, 10);
      values[k][d] = std::clamp(v, p.from, p.to);
    }
  }
  return values;
}

// Appends the run with these values, or the error that its parameters give.
Status add_run(const SweepSpec& spec, std::size_t s, Guide guide, SamplingMode mode, int seed,
               const std::vector<double>& values, SweepPlan& plan) {
  const Scenario& scenario = plan.scenarios[s];
  SweepRun run;
  run.index = plan.runs.size();
  run.scenario = s;
  run.guide = guide;
  run.sampling = mode;
  run.seed = seed;
  run.values = values;
  Params params = scenario.params;
  if (Status st = apply_run(params, plan, run); !st) {
    const std::string message = st.error().message;
    const std::string name = message.substr(0, message.find(": "));
    const bool swept = std::any_of(plan.params.begin(), plan.params.end(),
                                   [&](const ParamSpec* p) { return p->name == name; });
    const std::string pointer =
        swept ? "/parameters/" + name : "/scenarios/" + std::to_string(spec.scenarios[s].entry);
    return make_error(
        spec.source_path, pointer,
        message + " in run " + std::to_string(run.index) + " (scenario " + scenario.name + ")");
  }
  run.id = run_id(scenario.sha256, guide, mode, seed, plan.params, values);
  plan.runs.push_back(std::move(run));
  return {};
}

}  // namespace

Result<SweepPlan> expand_sweep(const SweepSpec& spec) {
  SweepPlan plan;
  auto scenarios = load_scenarios(spec.scenarios, spec.source_path);
  if (!scenarios) return scenarios.error();
  plan.scenarios = std::move(scenarios).value();
  for (const SweepParam& p : spec.params) plan.params.push_back(p.spec);
  // The draw: one unit point per sample over the drawn parameters (registry order); the grid:
  // every combination of the others' values.
  std::vector<std::size_t> drawn, grid;
  std::size_t combinations = 1;
  for (std::size_t j = 0; j < spec.params.size(); ++j) {
    if (spec.params[j].drawn) {
      drawn.push_back(j);
    } else {
      grid.push_back(j);
      combinations *= spec.params[j].values.size();
    }
  }
  const std::vector<std::vector<double>> drawn_values = draw_values(spec, drawn);
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
    const std::vector<int> seeds = spec.seeds.empty()
                                       ? std::vector<int>{plan.scenarios[s].params.simulation.seed}
                                       : spec.seeds;
    for (const Guide guide : spec.guides) {
      for (const SamplingMode mode : spec.sampling) {
        for (const int seed : seeds) {
          for (std::size_t c = 0; c < combinations; ++c) {
            std::vector<double> values(spec.params.size(), 0.0);
            std::size_t rest = c;  // odometer: the last grid parameter varies fastest
            for (std::size_t g = grid.size(); g-- > 0;) {
              const auto& vs = spec.params[grid[g]].values;
              values[grid[g]] = vs[rest % vs.size()];
              rest /= vs.size();
            }
            for (const std::vector<double>& sample : drawn_values) {
              for (std::size_t d = 0; d < drawn.size(); ++d) values[drawn[d]] = sample[d];
              if (Status st = add_run(spec, s, guide, mode, seed, values, plan); !st) {
                return st.error();
              }
            }
          }
        }
      }
    }
  }
  return plan;
}

Result<Scenario> run_scenario(const SweepPlan& plan, const SweepRun& run) {
  Scenario scenario = plan.scenarios.at(run.scenario);
  if (Status st = apply_run(scenario.params, plan, run); !st) return st.error();
  return scenario;
}

Result<Shard> parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  auto number = [](std::string_view s, std::size_t& out) {
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
  };
  Shard shard;
  if (slash == std::string_view::npos || !number(text.substr(0, slash), shard.index) ||
      !number(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count) {
    return Error{"--shard: expected I/N with 1 <= I <= N, e.g. 1/4 (got '" +
                 sj::sanitize(text, 40) + "')"};
  }
  return shard;
}

}  // namespace apfplan::sweep
