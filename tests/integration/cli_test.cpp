// The command line as users meet it: exit codes, one-line errors, help text, output that appears whole
// or not at all (even when the run is killed), inspect's JSON, and --verbose's time per step.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <sstream>

#include "../../converter/test/test_files.h"
#include "process.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;
using test::run;
using test::TempDir;

const std::string kCli = TEXMESH_CLI;

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const auto nl = s.find('\n', start);
    out.push_back(s.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return out;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

// Waits (up to 5 s) until a convert writing `target` is under way: its staging folder exists beside the
// target. Before that the process may still be starting (it restarts itself with huge pages, and a
// restarted image has no Ctrl-C handler until main), which a slow build such as the sanitizers'
// stretches past any fixed delay from the spawn. Returns the staging folder.
fs::path wait_until_under_way(const test::Process& p, const fs::path& target) {
  const fs::path staging = target.parent_path() / ("." + target.filename().string() + ".texmesh-staging-" + std::to_string(p.pid()));
  for (int i = 0; i < 5000 && !fs::exists(staging); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return staging;
}

TEST(Cli, HelpForEverySubcommandHasExamples) {
  for (const char* sub : {"convert", "inspect"}) {
    const auto r = run({kCli, sub, "--help"});
    EXPECT_EQ(r.exitCode, 0) << sub;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << sub;
    // every option's entry (its line and any wrapped continuation) carries an example
    std::vector<std::string> entries;
    for (const auto& line : lines(r.out)) {
      if (line.rfind("  -", 0) == 0) entries.push_back(line);
      else if (line.rfind("        ", 0) == 0 && !entries.empty()) entries.back() += line;
    }
    for (const auto& entry : entries) {
      if (entry.find("--help") == std::string::npos) {
        EXPECT_NE(entry.find("e.g."), std::string::npos) << sub << ": " << entry;
      }
    }
  }
  EXPECT_EQ(run({kCli, "--version"}).exitCode, 0);
}

TEST(Cli, UsageErrorsAreOneLineWithExitCode2) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{kCli}, {kCli, "convert"}, {kCli, "convert", "a.obj"},
                                                {kCli, "bogus"}, {kCli, "convert", "a.obj", "-o", "x", "--no-such-flag"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  }
}

TEST(Cli, EveryEdgeCaseConvertsOrFailsWithOneLineNamingFileAndLine) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const std::map<std::string, std::string> failing = {
      {"cube_mtllib_after_g.obj", ":2: material library"}, {"number_formats.obj", ":11: malformed number '3.1+e2'"},
      {"point_cloud.obj", ": no faces"}, {"testline.obj", ": no faces"}, {"testpoints.obj", ": no faces"}};
  for (const auto& e : fs::directory_iterator(test::shared_data() / "obj-edge-cases")) {
    if (e.path().extension() != ".obj") continue;
    const std::string name = e.path().filename().string();
    const fs::path target = out.path() / e.path().stem();
    const auto r = run({kCli, "-q", "convert", e.path().string(), "-o", target.string()});
    const auto it = failing.find(name);
    if (it == failing.end()) {
      EXPECT_EQ(r.exitCode, 0) << name << ": " << r.err;
      EXPECT_TRUE(fs::exists(target / (e.path().stem().string() + ".gltf"))) << name;
      continue;
    }
    EXPECT_EQ(r.exitCode, 2) << name;
    const auto err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << name << ": " << r.err;
    EXPECT_EQ(err[0].rfind("texmesh-gltf: error: " + e.path().string() + it->second, 0), 0u) << err[0];
    EXPECT_FALSE(fs::exists(target)) << name << ": a failed run must not create its output";
  }
  EXPECT_EQ(entries(out.path()), 17u) << "17 bundles and no staging folders";
}

// Paths the system refuses are bad input, not internal errors: an mtllib name too long for the file
// system, a loop of links.
TEST(Cli, PathsTheSystemRefusesAreInputErrorsNamingThePath) {
  TempDir dir;
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir.path() / "long.obj") << "mtllib " << std::string(300, 'a') << ".mtl\n" << triangle;
  fs::create_symlink(dir.path() / "loop2.mtl", dir.path() / "loop1.mtl");
  fs::create_symlink(dir.path() / "loop1.mtl", dir.path() / "loop2.mtl");
  std::ofstream(dir.path() / "loop.obj") << "mtllib loop1.mtl\n" << triangle;
  for (const auto& [obj, why] : {std::pair<std::string, std::string>{"long.obj", "File name too long"}, {"loop.obj", "Too many levels of symbolic links"}}) {
    const auto r = run({kCli, "-q", "convert", (dir.path() / obj).string(), "-o", (dir.path() / "out").string()});
    EXPECT_EQ(r.exitCode, 2) << obj << ": " << r.err;
    const auto err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << r.err;
    EXPECT_NE(err[0].find(why), std::string::npos) << err[0];
    EXPECT_EQ(err[0].find("internal error"), std::string::npos) << err[0];
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
  }
}

// The library names the option that gets past an error by its field; the CLI names the flag.
TEST(Cli, ErrorsAnOptionGetsPastNameTheFlag) {
  TempDir dir;
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n";
  std::ofstream(dir.path() / "scan.mtl") << "newmtl m\nmap_Kd gone.png\n";
  std::ofstream(dir.path() / "scan.obj") << "mtllib scan.mtl\n" << triangle;
  std::ofstream(dir.path() / "outside.obj") << "mtllib ../elsewhere.mtl\n" << triangle;
  for (const auto& [obj, said] :
       {std::pair<std::string, std::string>{"scan.obj", ":2: texture 'gone.png' not found (pass --allow-missing-texture to use a flat material)"},
        {"outside.obj", " (pass --allow-outside-paths to allow it)"}}) {
    const auto r = run({kCli, "-q", "convert", (dir.path() / obj).string(), "-o", (dir.path() / "out").string()});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const auto err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << r.err;
    EXPECT_TRUE(err[0].ends_with(said)) << err[0];
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
  }
  const auto r = run({kCli, "-q", "convert", (dir.path() / "scan.obj").string(), "-o", (dir.path() / "out").string(), "--allow-missing-texture"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(Cli, MoreMaterialsThanABundleHoldsIsAnInputErrorNamingTheFile) {
  TempDir dir;
  std::ofstream mtl(dir.path() / "many.mtl"), obj(dir.path() / "many.obj");
  obj << "mtllib many.mtl\n";
  for (int i = 0; i < 4097; ++i) {
    mtl << "newmtl m" << i << "\nKd 0.5 0.5 0.5\n";
    obj << "v " << i << " 0 0\nv " << i + 1 << " 0 0\nv " << i << " 1 0\nusemtl m" << i << "\nf " << 3 * i + 1 << " " << 3 * i + 2 << " " << 3 * i + 3 << "\n";
  }
  mtl.close();
  obj.close();
  const auto r = run({kCli, "-q", "convert", (dir.path() / "many.obj").string(), "-o", (dir.path() / "out").string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  const auto err = lines(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_EQ(err[0], "texmesh-gltf: error: " + (dir.path() / "many.obj").string() + ": uses 4097 materials; a bundle holds at most 4096 (one glTF primitive each)");
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(Cli, GlbScansConvertAndWhatIsNotAScanFailsWithOneLine) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir dir;
  const fs::path glb = test::shared_data() / "meshes/smithsonian_usnm_1145291/USNM_1145291-150k-2048-medium-100k-2048_draco.glb";
  const auto ok = run({kCli, "convert", glb.string(), "-o", (dir.path() / "usnm").string(), "--glb"});
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_NE(ok.err.find("100000 triangles"), std::string::npos) << ok.err;
  EXPECT_TRUE(fs::is_regular_file(dir.path() / "usnm" / (glb.stem().string() + ".glb")));
  for (const auto& e : fs::recursive_directory_iterator(dir.path() / "usnm")) EXPECT_EQ(e.path().string().find("embedded-images"), std::string::npos) << e.path();
  // What is not a scan: a cut GLB, a bundle texmesh wrote, a format it does not read.
  const auto bytes = test::file_bytes(glb);
  std::ofstream(dir.path() / "cut.glb", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), 100000);
  std::ofstream(dir.path() / "scan.stl") << "solid x\nendsolid x\n";
  const std::vector<std::pair<fs::path, std::string>> refused{{dir.path() / "cut.glb", "not a valid GLB: header says"},
                                                              {dir.path() / "usnm" / (glb.stem().string() + ".glb"), "is already a texmesh bundle"},
                                                              {dir.path() / "scan.stl", "'.stl' is not a scan format texmesh reads"}};
  for (const auto& [input, why] : refused) {
    const auto r = run({kCli, "-q", "convert", input.string(), "-o", (dir.path() / "out").string()});
    EXPECT_EQ(r.exitCode, 2) << input << ": " << r.err;
    const auto err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << r.err;
    EXPECT_NE(err[0].find(why), std::string::npos) << err[0];
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
  }
}

// A scan exported to GLB by another tool converts to the bundle its OBJ converts to: the same levels (the
// triangle counts the targets give, vertex counts and errors as close as quantization leaves them) and
// the same texture tiling.
TEST(Cli, GltfpackExportsConvertToTheBundleOfTheirObj) {
  TEXMESH_REQUIRE_SHARED_DATA();
  if (std::system("gltfpack -v >/dev/null 2>&1") != 0) GTEST_SKIP() << "gltfpack is not installed (scripts/install-deps.sh installs it)";
  TempDir dir;
  const fs::path obj = test::shared_data() / "meshes/spot/spot.obj";
  auto bundle_summary = [&](const fs::path& input, const std::string& name) {
    const auto converted = run({kCli, "-q", "convert", input.string(), "-o", (dir.path() / name).string()});
    EXPECT_EQ(converted.exitCode, 0) << converted.err;
    const auto inspected = run({kCli, "inspect", (dir.path() / name / (input.stem().string() + ".gltf")).string(), "--json"});
    return nlohmann::json::parse(inspected.out)["streaming"];
  };
  const nlohmann::json reference = bundle_summary(obj, "obj");
  for (const std::string flags : {"-noq", "", "-c"}) {
    const fs::path glb = dir.path() / ("spot" + flags + ".glb");
    ASSERT_EQ(std::system(("gltfpack -i '" + obj.string() + "' -o '" + glb.string() + "' " + flags + " >/dev/null 2>&1").c_str()), 0);
    const nlohmann::json s = bundle_summary(glb, "glb" + flags);
    ASSERT_EQ(s["levels"].size(), reference["levels"].size()) << flags;
    for (std::size_t k = 0; k < s["levels"].size(); ++k) {
      const auto &a = s["levels"][k], &b = reference["levels"][k];
      EXPECT_EQ(a["triangles"], b["triangles"]) << flags << " level " << k;
      EXPECT_NEAR(a["vertices"].get<double>(), b["vertices"].get<double>(), 0.02 * b["vertices"].get<double>()) << flags << " level " << k;
      EXPECT_NEAR(a["errorMax"].get<double>(), b["errorMax"].get<double>(), 0.5 * b["errorMax"].get<double>() + 1e-6) << flags << " level " << k;
    }
    ASSERT_EQ(s["textures"].size(), 1u) << flags;
    for (const char* key : {"width", "height", "columns", "rows"}) EXPECT_EQ(s["textures"][0][key], reference["textures"][0][key]) << flags << " " << key;
  }
}

TEST(Cli, OptionsAreCheckedBeforeTheScanIsReadAndNamedByTheirFlag) {
  TempDir dir;
  const std::string missing = (dir.path() / "missing.obj").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--quality", "30"}, "--quality: 30 is outside the quality range 40..100"},
      {{"--quality-range", "42:100"}, "--quality-range: bound 42 is not on the ladder"},
      {{"--levels", "0.25,0.5"}, "--levels: fractions must descend"},
      {{"--tile-size", "100"}, "--tile-size: 100 is not a multiple of 16"},
  };
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> argv{kCli, "-q", "convert", missing, "-o", (dir.path() / "out").string()};
    argv.insert(argv.end(), flags.begin(), flags.end());
    const auto r = run(argv);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const auto err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << r.err;
    EXPECT_EQ(err[0], "texmesh-gltf: error: " + message);
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
  }
}

TEST(Cli, VerboseConvertTellsWhereItsTimeWent) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const auto r = run({kCli, "-v", "convert", (test::shared_data() / "meshes/spot/spot.obj").string(), "-o", (out.path() / "spot").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::size_t table = r.err.find("texmesh-gltf: time per step:\n");
  ASSERT_NE(table, std::string::npos) << r.err;
  EXPECT_GT(table, r.err.find("texmesh-gltf: wrote ")) << "the table comes after the summary";
  // Every stage of the chain, once, in the order it ran, with seconds and a share of the whole.
  std::size_t at = table;
  for (const char* step : {"loading the converter", "parsing", "scale space", "levels of detail", "level error and vertex-cache order", "writing glTF",
                           "checking the written bundle", "outside the steps", "total, since the process started"}) {
    const std::size_t line = r.err.find(std::string("\n  ") + step + " ", at);
    ASSERT_NE(line, std::string::npos) << step << "\n" << r.err;
    at = line + 1;
  }
  // With more than one core the texture's own stages run beside the level chain, and are listed apart
  // after the total (their time overlaps the steps'); with one they are steps like the others.
  const std::size_t total_line = at, beside = r.err.find("\n  beside the steps above, on another thread:\n", table);
  const std::size_t encoding = r.err.find(" encoding tiles ", table);
  ASSERT_NE(encoding, std::string::npos) << r.err;
  if (beside != std::string::npos) {
    EXPECT_GT(beside, total_line) << r.err;
    EXPECT_GT(encoding, beside) << r.err;
  } else {
    EXPECT_LT(encoding, total_line) << r.err;
  }
  double total = 0, sum = 0;
  std::istringstream lines(r.err.substr(table, (beside == std::string::npos ? r.err.size() : beside) - table));
  for (std::string line; std::getline(lines, line);) {
    const std::size_t s = line.rfind(" s");
    if (line.rfind("  ", 0) != 0 || s == std::string::npos) continue;
    const std::size_t start = line.find_last_of(' ', s - 1) + 1;
    const double seconds = std::stod(line.substr(start, s - start));
    (line.find("total, since") != std::string::npos ? total : sum) += seconds;
  }
  EXPECT_GT(total, 0.0);
  EXPECT_NEAR(sum, total, 0.01) << "the steps and the time outside them add up to the total";
  // Without -v there is no table.
  EXPECT_EQ(run({kCli, "convert", (test::shared_data() / "meshes/spot/spot.obj").string(), "-o", (out.path() / "quiet").string()}).err.find("time per step"),
            std::string::npos);
}

TEST(Cli, FailedRunLeavesAnExistingOutputAsItWas) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const fs::path target = out.path() / "bundle";
  fs::create_directory(target);
  std::ofstream(target / "precious.txt") << "keep me";
  // Without --force a non-empty target is refused before any work.
  auto r = run({kCli, "convert", (test::shared_data() / "meshes/spot/spot.obj").string(), "-o", target.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("exists and is not empty (pass --force to replace it)"), std::string::npos);
  // With --force but a broken input, it stays as it was too.
  r = run({kCli, "convert", (test::shared_data() / "obj-edge-cases/number_formats.obj").string(), "-o", target.string(), "--force"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(entries(target), 1u);
  EXPECT_EQ(entries(out.path()), 1u) << "no staging folder is left behind";
}

TEST(Cli, KilledOrInterruptedRunLeavesNoPartialOutput) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const std::string scan = (test::shared_data() / "meshes/smithsonian_usnm_1145291/usnm_1145291.obj").string();
  const fs::path target = out.path() / "bundle";
  for (int sig : {SIGKILL, SIGINT, SIGTERM}) {
    test::Process p({kCli, "convert", scan, "-o", target.string()});
    const fs::path staging = wait_until_under_way(p, target);
    p.signal(sig);
    const auto r = p.wait();
    if (r.exitCode == 0) continue;  // finished before the signal: nothing to check on this machine
    EXPECT_FALSE(fs::exists(target)) << "signal " << sig;
    if (sig != SIGKILL) {
      EXPECT_EQ(r.exitCode, 130) << r.err;
      EXPECT_NE(r.err.find("interrupted"), std::string::npos);
      EXPECT_FALSE(fs::exists(staging)) << "an interrupted run removes its staging folder";
    }
  }
  // The next run succeeds and sweeps away what a killed run left.
  const auto r = run({kCli, "-q", "convert", scan, "-o", target.string(), "--force"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(entries(out.path()), 1u);
}

// The texture's work runs on threads of its own beside the levels (decimation, error measurement) and
// after them: a Ctrl-C at any of those moments stops all of it, promptly, and leaves nothing behind.
TEST(Cli, InterruptedRunStopsTheTextureWorkBesideTheLevels) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const std::string scan = (test::shared_data() / "meshes/smithsonian_usnm_1145291/usnm_1145291.obj").string();
  const fs::path target = out.path() / "bundle";
  for (int ms : {200, 350, 500, 650, 800}) {
    test::Process p({kCli, "convert", scan, "-o", target.string()});
    wait_until_under_way(p, target);  // timed from there, not from the spawn
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    const auto signalled = std::chrono::steady_clock::now();
    p.signal(SIGINT);
    const auto r = p.wait();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    if (r.exitCode == 0) continue;  // finished before the signal
    EXPECT_EQ(r.exitCode, 130) << "at " << ms << " ms\n" << r.err;
    EXPECT_LT(seconds, 2.0) << "at " << ms << " ms: the threads beside the levels must stop too";
    EXPECT_FALSE(fs::exists(target));
    EXPECT_EQ(entries(out.path()), 0u) << "at " << ms << " ms: no staging folder is left behind";
  }
}

TEST(Cli, InspectPrintsTextAndJson) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const fs::path target = out.path() / "spot";
  ASSERT_EQ(run({kCli, "-q", "convert", (test::shared_data() / "meshes/spot/spot.obj").string(), "-o", target.string(), "--glb"}).exitCode, 0);
  const auto text = run({kCli, "inspect", (target / "spot.glb").string()});
  EXPECT_EQ(text.exitCode, 0);
  EXPECT_NE(text.out.find("292 triangles"), std::string::npos) << "the core shows the coarsest level\n" << text.out;
  EXPECT_NE(text.out.find("levels of detail (TEXMESH_adaptive_streaming; the core shows level 0)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("1024x1024 image/jpeg"), std::string::npos) << "the core shows the reduced JPEG\n" << text.out;
  const auto r = run({kCli, "inspect", (target / "spot.glb").string(), "--json"});
  ASSERT_EQ(r.exitCode, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["container"], "glb");
  EXPECT_EQ(j["meshes"][0]["triangles"], 292);
  EXPECT_EQ(j["streaming"]["levels"].back()["triangles"], 5856);
  EXPECT_EQ(j["streaming"]["levels"].back()["verticesRemoved"], 0);
  EXPECT_EQ(j["textures"][0]["width"], 1024);
  EXPECT_GT(j["buffers"][0]["bytes"].get<int>(), 20000);  // the embedded texture is in the binary chunk

  const auto missing = run({kCli, "inspect", (out.path() / "nope.gltf").string()});
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_EQ(lines(missing.err).size(), 1u);
}

// A bundle whose stored tables a disk or a server garbled: inspect refuses it in one line (it once read
// past its distortion table, indexing with a rate-distortion choice off the ladder), and validate names
// the value under rule 10.
TEST(Cli, InspectRefusesGarbledTilesTablesInOneLine) {
  TEXMESH_REQUIRE_SHARED_DATA();
  TempDir out;
  const fs::path target = out.path() / "spot";
  ASSERT_EQ(run({kCli, "-q", "convert", (test::shared_data() / "meshes/spot/spot.obj").string(), "-o", target.string()}).exitCode, 0);
  const fs::path core = target / "spot.gltf";
  const tinygltf::Model model = load_gltf(core);
  const StreamingExtension ext = read_extension(model);
  ASSERT_TRUE(ext.textures.at(0).rateDistortion);
  const tinygltf::BufferView& view = model.bufferViews.at(std::size_t(ext.textures[0].rateDistortion->lambda.qualities));
  {
    std::fstream tables(target / model.buffers.at(std::size_t(view.buffer)).uri, std::ios::binary | std::ios::in | std::ios::out);
    tables.seekp(std::streamoff(view.byteOffset));
    tables.put(char(200));
  }
  const auto inspected = run({kCli, "inspect", core.string()});
  EXPECT_EQ(inspected.exitCode, 2) << inspected.out << inspected.err;
  EXPECT_EQ(lines(inspected.err).size(), 1u) << inspected.err;
  EXPECT_NE(inspected.err.find("a rate-distortion choice 200 past the ladder"), std::string::npos) << inspected.err;
  const auto validated = run({kCli, "validate", core.string()});
  EXPECT_NE(validated.exitCode, 0);
  EXPECT_NE(validated.out.find("is neither a ladder index nor 255"), std::string::npos) << validated.out << validated.err;
}

}  // namespace
}  // namespace texmesh
