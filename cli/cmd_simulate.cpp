#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "texmesh/experiments.h"
#include "texmesh/streaming_bundle_file.h"
#include "texmesh/user_error.h"
#include "units.h"

namespace texmesh::cli {
namespace {

std::vector<double> parse_range(const std::string& text) {
  // FIRST:LAST:STEP in KB/s
  double a = 0, b = 0, s = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%lf", &a, &b, &s) != 3 || !(a > 0) || b < a || !(s > 0))
    throw UserError("--beta0 '" + text + "': expected FIRST:LAST:STEP in KB/s, e.g. 20:53:3");
  std::vector<double> out;
  for (double v = a; v <= b + 1e-9; v += s) out.push_back(v * 1000);
  return out;
}

std::vector<SchedulePolicy> parse_policies(const std::string& text) {
  std::vector<SchedulePolicy> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto p = parse_policy(name);
    if (!p) throw UserError("--policies: unknown policy '" + name + "' (paper, smoothed, equal, static, deadline, rd, progressive)");
    out.push_back(*p);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

Command add_simulate_command(CLI::App& app, const GlobalOptions&) {
  struct Options {
    std::string bundle, protocol = "paper", beta0 = "20:53:3", timeLimit = "auto", policies = "paper,smoothed,equal,deadline,static,rd,progressive", traceMean;
    std::vector<std::string> traces;
    int level = -1, offsets = 40;
    double latency = 0;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("simulate", "Replay a bundle's texture transfer over bandwidth traces with each scheduling policy");
  sub->footer("Examples:\n  texmesh-gltf simulate bundles/statue/statue.gltf --trace traces/puffer_6wbuKu1z --trace-mean 42KB/s --beta0 20:53:3\n"
              "  texmesh-gltf simulate bundles/statue/statue.gltf --protocol realistic --trace traces/*/* --time-limit 10s --json\n\n"
              "Units: KB = 1000 bytes. Policies: paper (Algorithm 1), smoothed (harmonic mean of the last 5 throughputs),\n"
              "equal (deficit shared equally), static (default qualities), deadline (texmesh's re-planning policy over Gamma),\n"
              "rd (the same over the rate-distortion tables, anytime order), progressive (the bundle's progressive stream\n"
              "read until the deadline, the stream default; a bundle without one runs rd).");
  sub->add_option("bundle", o->bundle, "The bundle's .gltf or .glb (e.g. bundles/statue/statue.gltf)")->required();
  sub->add_option("--trace", o->traces, "Bandwidth trace file(s), two-column or Mahimahi (e.g. --trace traces/fcc/trace_7289)")->required();
  sub->add_option("--protocol", o->protocol, "'paper' (one trace, beta0 swept, T0 = D/beta0) or 'realistic' (random starts in every trace) (e.g. --protocol realistic)")
      ->check(CLI::IsMember({"paper", "realistic"}))
      ->capture_default_str();
  sub->add_option("--beta0", o->beta0, "Paper protocol: the historic bandwidths to try, FIRST:LAST:STEP in KB/s (e.g. --beta0 20:53:3)")->capture_default_str();
  sub->add_option("--time-limit", o->timeLimit, "Paper: 'auto' (T0 = D/beta0); realistic: the texture's time budget(s), comma-separated (e.g. --time-limit 10s,30s)")
      ->capture_default_str();
  sub->add_option("--trace-mean", o->traceMean, "Scale the traces to this mean bandwidth, keeping their shape (e.g. --trace-mean 42KB/s)");
  sub->add_option("--level", o->level, "Level whose tile tables to use, 0 = the coarsest; default the finest (e.g. --level 2)")->check(CLI::NonNegativeNumber);
  sub->add_option("--latency", o->latency, "Seconds each request waits before its bytes flow (e.g. --latency 0.05)")->check(CLI::Range(0.0, 10.0));
  sub->add_option("--offsets", o->offsets, "Realistic protocol: random start offsets per trace (e.g. --offsets 100)")->check(CLI::Range(1, 100000))->capture_default_str();
  sub->add_option("--policies", o->policies, "Policies to compare (e.g. --policies paper,deadline)")->capture_default_str();
  sub->add_flag("--json", o->json, "Print the results as JSON, every run included (e.g. --json)");
  return {sub, [o]() {
            const StreamingBundle bundle = load_streaming_bundle(o->bundle);
            const std::size_t level = o->level < 0 ? bundle.ext.levels.size() - 1 : std::size_t(o->level);
            if (level >= bundle.ext.levels.size()) throw UserError("--level " + std::to_string(level) + ": the bundle has " + std::to_string(bundle.ext.levels.size()) + " levels");
            std::vector<BandwidthTrace> traces;
            for (const auto& t : o->traces) {
              BandwidthTrace trace = BandwidthTrace::load(t);
              if (!o->traceMean.empty()) trace = trace.scaled(parse_bytes_per_second(o->traceMean, "--trace-mean") / trace.mean_rate(0, trace.duration()));
              traces.push_back(std::move(trace));
            }
            const std::vector<SchedulePolicy> policies = parse_policies(o->policies);
            if (o->protocol == "paper") {
              if (o->timeLimit != "auto") throw UserError("--time-limit: the paper protocol sets T0 = D/beta0 ('auto')");
              const auto rows = paper_protocol(bundle, level, traces.front(), parse_range(o->beta0), policies, o->latency);
              if (o->json) {
                std::printf("%s\n", to_json(rows).dump(2).c_str());
                return 0;
              }
              std::printf("trace %s, mean %.2f KB/s; level %zu; Pi = T0 - finish, %% of the time limit (+ finished early)\n", traces.front().name().c_str(),
                          traces.front().mean_rate(0, traces.front().duration()) / 1000, level);
              std::printf("%10s %12s %14s", "beta0 KB/s", "Lambda s", "time limit s");
              for (SchedulePolicy p : policies) std::printf(" %10s %%", policy_name(p));
              std::printf("\n");
              for (const PaperRow& r : rows) {
                std::printf("%10.0f %12.4f %14.2f", r.beta0 / 1000, r.Lambda, r.T0);
                for (const auto& [p, v] : r.piPercent) std::printf(" %12.3f", v);
                std::printf("\n");
              }
              return 0;
            }
            RealisticOptions ro;
            ro.offsetsPerTrace = o->offsets;
            ro.latency = o->latency;
            if (o->timeLimit != "auto") {
              ro.limits.clear();
              std::size_t start = 0;
              while (start <= o->timeLimit.size()) {
                const auto comma = o->timeLimit.find(',', start);
                ro.limits.push_back(parse_seconds(o->timeLimit.substr(start, comma == std::string::npos ? std::string::npos : comma - start), "--time-limit"));
                if (comma == std::string::npos) break;
                start = comma + 1;
              }
            }
            const auto runs = realistic_protocol(bundle, level, traces, policies, ro);
            const auto summary = summarize_runs(runs);
            if (o->json) {
              std::printf("%s\n", to_json(runs, summary).dump(2).c_str());
              return 0;
            }
            std::printf("%zu traces x %d starts; overrun and unused time as %% of T0 (median / p95 / max); KB = 1000 bytes\n", traces.size(), ro.offsetsPerTrace);
            std::printf("%6s %-11s %-9s %6s %26s %26s %8s %10s %8s\n", "T0 s", "policy", "runs", "", "overrun %", "unused %", "quality", "KB", "dropped");
            for (const PolicySummary& s : summary) {
              // The stream's tiles have scans, not a ladder quality.
              char quality[16];
              std::snprintf(quality, sizeof quality, s.policy == SchedulePolicy::Progressive ? "-" : "%.1f", s.meanQuality);
              std::printf("%6.0f %-11s %-9s %6zu %8.2f / %6.2f / %6.2f %8.2f / %6.2f / %6.2f %8s %10.1f %8.1f\n", s.T0, policy_name(s.policy),
                          s.feasibleOnly ? "feasible" : "all", s.runs, s.overrun.median, s.overrun.p95, s.overrun.max, s.unused.median, s.unused.p95,
                          s.unused.max, quality, s.meanBytes / 1000, s.meanDropped);
            }
            return 0;
          }};
}

}  // namespace texmesh::cli
