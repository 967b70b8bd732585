#include <cstdio>
#include <memory>

#include "atomic_output.h"
#include "commands.h"
#include "http_module.h"
#include "process_clock.h"
#include "terminal_progress.h"
#include "texmesh/bandwidth_trace.h"
#include "texmesh/stream_session.h"
#include "texmesh/user_error.h"
#include "units.h"

namespace texmesh::cli {
namespace {

bool is_url(const std::string& s) { return s.rfind("http://", 0) == 0 || s.rfind("https://", 0) == 0; }

// "http://host/dir/name.gltf" -> ("http://host/dir/", "name.gltf"); a local path the same way.
std::pair<std::string, std::string> split_source(const std::string& source) {
  const auto slash = source.find_last_of('/');
  if (is_url(source)) {
    const std::size_t host_end = source.find('/', source.find("://") + 3);
    if (host_end == std::string::npos || slash < host_end || slash + 1 == source.size())
      throw UserError("'" + source + "': the URL must name the bundle's .gltf or .glb");
    return {source.substr(0, slash + 1), source.substr(slash + 1)};
  }
  const std::filesystem::path p(source);
  if (!std::filesystem::is_regular_file(p)) throw UserError(source + ": no such bundle file");
  return {p.parent_path().empty() ? std::string(".") : p.parent_path().string(), p.filename().string()};
}

}  // namespace

Command add_stream_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string source, output, report, timeLimit = "10s", bandwidth, trace, policy = "progressive", tilesFrom;
    std::optional<double> distance;
    int level = -1;
    double traceOffset = 0, latency = 0, fov = 45, viewport = 1080, threshold = 1, stall = 5, meshShare = 0.5;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("stream", "Stream a bundle within a time limit: its mesh, then the texture tiles the time allows");
  sub->footer("Examples:\n  texmesh-gltf stream https://example.org/statue/statue.gltf --time-limit 10s --bandwidth 40KB/s -o received.glb --report r.json\n"
              "  texmesh-gltf stream bundles/statue/statue.gltf --trace traces/fcc/trace_7289 --time-limit 10s -o received.glb\n\n"
              "The time limit runs from the start of the process to the output complete on disk. Units: KB = 1000 bytes.\n"
              "Without --bandwidth, beta0 is the throughput measured while the core arrived.\n"
              "Exit codes: 0 the transfer completed or ran to the limit; 4 the source failed and the output holds less than\n"
              "planned; 2 not even the core could be had (nothing written); 130 interrupted (what arrived is written).");
  sub->add_option("source", o->source, "The bundle's .gltf or .glb: an http(s):// URL or a local path (e.g. bundles/statue/statue.gltf)")->required();
  sub->add_option("-o,--output", o->output, "The .glb to write with what arrived (e.g. -o received.glb)")->required();
  sub->add_option("--report", o->report, "Write the JSON report here (e.g. --report r.json)");
  sub->add_option("--time-limit", o->timeLimit, "From the start of the process to the output written: mesh, texture, output (e.g. --time-limit 10s)")->capture_default_str();
  sub->add_option("--mesh-share", o->meshShare, "At most this share of the time left after the core goes to finer levels (e.g. --mesh-share 0.3)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--bandwidth", o->bandwidth, "Estimated bandwidth beta0 (e.g. --bandwidth 40KB/s); default: measured while the core arrives");
  sub->add_option("--distance", o->distance, "Viewing distance in model units; default: the model fills the view (e.g. --distance 2.5)");
  sub->add_option("--level", o->level, "Aim for this level instead of choosing one by distance, 0 = the coarsest; the link may allow less (e.g. --level 2)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--fov", o->fov, "Vertical field of view in degrees (e.g. --fov 60)")->check(CLI::Range(1.0, 179.0))->capture_default_str();
  sub->add_option("--viewport", o->viewport, "Viewport height in pixels (e.g. --viewport 720)")->check(CLI::Range(1.0, 100000.0))->capture_default_str();
  sub->add_option("--pixel-threshold", o->threshold, "Largest tolerated geometric error on screen, pixels (e.g. --pixel-threshold 2)")
      ->check(CLI::Range(0.01, 1000.0))
      ->capture_default_str();
  sub->add_option("--policy", o->policy, "Texture scheduling: progressive (the default: the bundle's progressive stream, from convert --progressive; a bundle "
                  "without one runs rd), rd (rate-distortion over the tile ladder), deadline, paper, smoothed, equal or static (e.g. --policy paper)")->capture_default_str();
  auto* tiles_from = sub->add_option("--tiles-from", o->tilesFrom,
                                     "Fetch exactly the tiles this report lists as arrived, in its order and at its qualities, at the level it reached "
                                     "(a report of stream or of the browser runtime), instead of scheduling (e.g. --tiles-from page-report.json)");
  sub->get_option("--policy")->excludes(tiles_from);
  sub->add_option("--trace", o->trace, "Replay a local bundle over this bandwidth trace on a virtual clock (e.g. --trace traces/fcc/trace_7289)");
  sub->add_option("--trace-offset", o->traceOffset, "Start this many seconds into the trace (e.g. --trace-offset 120)")->check(CLI::NonNegativeNumber);
  sub->add_option("--latency", o->latency, "With --trace: seconds each request waits before its bytes flow (e.g. --latency 0.05)")->check(CLI::Range(0.0, 10.0));
  sub->add_option("--stall-timeout", o->stall, "HTTP: abandon a transfer that moves no bytes for this many seconds (e.g. --stall-timeout 2)")
      ->check(CLI::Range(1.0, 600.0))
      ->capture_default_str();
  return {sub, [o, &global]() {
            StreamOptions so;
            so.timeLimit = parse_seconds(o->timeLimit, "--time-limit");
            if (!o->bandwidth.empty()) so.bandwidth = parse_bytes_per_second(o->bandwidth, "--bandwidth");
            so.distance = o->distance;
            so.view = {o->fov, o->viewport, o->threshold};
            so.meshShare = o->meshShare;
            if (o->level >= 0) so.level = std::size_t(o->level);
            const auto policy = parse_policy(o->policy);
            if (!policy) throw UserError("--policy: unknown policy '" + o->policy + "' (rd, progressive, deadline, paper, smoothed, equal, static)");
            so.policy = *policy;
            if (!o->tilesFrom.empty()) {
              RecordedTiles recorded = read_recorded_tiles(o->tilesFrom);
              if (!so.level) so.level = recorded.level;
              if (recorded.streamSteps) so.recordedSteps = recorded.streamSteps;
              else so.recordedTiles = std::move(recorded.tiles);
            }
            so.cancelled = cancel_requested;
            const auto [base, core] = split_source(o->source);
            std::unique_ptr<Transport> transport;
            const bool replay = !o->trace.empty();
            if (is_url(o->source)) {
              if (replay) throw UserError("--trace replays a local bundle; it cannot pace a URL");
              HttpOptions ho;
              ho.stallTimeout = o->stall;
              ho.cancelled = cancel_requested;
              transport = load_http_transport()(base, ho);
            } else if (replay) {
              transport = make_trace_transport(base, BandwidthTrace::load(o->trace), o->traceOffset, o->latency);
            } else {
              transport = make_local_transport(base);
            }
            // A replay's clock is virtual: it starts with the transfer, and writing costs it nothing. A real
            // transfer's limit runs on the user's clock, from the start of the process.
            if (!replay) {
              so.clockOrigin = transport->now() - seconds_since_process_start();
              so.outputSeconds = planned_output_seconds;
            }
            TerminalProgress progress(global.quiet, global.verbose);
            const StreamResult r = stream_bundle(*transport, core, so, progress);
            save_glb_atomically(r.received, o->output);
            if (!o->report.empty()) write_text_atomically(o->report, r.report.dump(2) + "\n");
            const double done = replay ? transport->now() : seconds_since_process_start();
            if (!global.quiet || r.status != StreamStatus::Complete) {
              const TransferOutcome& t = r.texture;
              const auto faults = r.report["texture"].value("faults", nlohmann::json::array());
              std::string first_fault = faults.empty() ? "" : ", first: " + faults.front().value("fault", std::string());
              const std::string kept = t.keptFallback ? " (" + std::to_string(t.keptFallback) + " more keep the fallback, as good as any of their tiles)" : "";
              std::fprintf(stderr,
                           "texmesh-gltf: wrote %s (%s): level %zu of %zu wanted; %zu of %zu tiles%s, mean quality %.1f; done at %.2f s of the %.2f s limit (%+.1f%%)%s; "
                           "%zu tile faults%s\n",
                           o->output.c_str(), status_name(r.status), r.level, r.wantedLevel, t.delivered, t.delivered + t.dropped, kept.c_str(), t.meanQuality, done,
                           so.timeLimit, (done - so.timeLimit) / so.timeLimit * 100, replay ? " on the trace's clock" : "", faults.size(), first_fault.c_str());
              for (const std::string& p : r.problems) std::fprintf(stderr, "texmesh-gltf: missing: %s\n", p.c_str());
            }
            switch (r.status) {
              case StreamStatus::Complete: return 0;
              case StreamStatus::SourceFailed: return 4;
              case StreamStatus::Interrupted: return 130;
            }
            return 3;
          }};
}

}  // namespace texmesh::cli
