// `adit certify CATALOGUE --seeds N --out DIR [--jobs J] [--frames]`: every scenario file of
// the catalogue folder over seeds 1..N (each run in DIR/runs/<scenario>/seed-<n>/, as `adit
// run` writes it, without the frame log unless --frames), then DIR/report.md and
// DIR/report.json, requirement by requirement (run/certify.h). J runs at once on threads
// (the command line may use threads; the core and simulator never do). Exit 0 only when
// every check passes.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "io/file.h"
#include "run/certify.h"
#include "run/scenario_yaml.h"

namespace adit::cli {

const char* GitCommit();

namespace {

std::vector<std::string> ScenarioFiles(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());  // directory order is not stable across file systems
  return files;
}

// One (scenario, seed) run of the catalogue, and what it gave.
struct CertifyJob {
  std::size_t scenario = 0;
  std::int64_t seed = 1;
  std::string out_dir;
  std::optional<Outcome<run::RunResult>> result;
};

// Runs the jobs on `threads` threads, each taking the next job not yet taken. Each run is a
// pure function of its scenario and seed (a core and a simulator of its own; the worlds are
// read-only), so which thread runs it changes no byte of its output; the report reads the
// results in job order, never in completion order.
void RunJobs(const std::vector<run::Scenario>& scenarios, const std::vector<sim::World>& worlds,
             std::vector<CertifyJob>* jobs, const CertifyArgs& args) {
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex print_mutex;
  const auto wall_start = std::chrono::steady_clock::now();
  auto work = [&]() {
    for (std::size_t i = next++; i < jobs->size(); i = next++) {
      CertifyJob& job = (*jobs)[i];
      const run::Scenario& s = scenarios[job.scenario];
      run::RunOptions options;
      options.out_dir = job.out_dir;
      options.seed = static_cast<std::uint64_t>(job.seed);
      options.write_frames = args.frames;
      job.result = run::RunScenario(s, worlds[job.scenario], options);
      const std::size_t finished = ++done;
      if (args.quiet || !job.result->ok()) continue;
      std::int64_t failed = 0;
      for (const run::ExpectationResult& x : job.result->value().expectations) failed += x.pass ? 0 : 1;
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      const std::lock_guard<std::mutex> lock(print_mutex);
      std::fprintf(stderr, "certify: %-16s seed %lld: %-14s %lld of %zu expectations fail  (%zu of %zu runs, %.1f s wall)\n",
                   s.name.c_str(), static_cast<long long>(job.seed), job.result->value().facts.outcome.c_str(),
                   static_cast<long long>(failed), job.result->value().expectations.size(), finished, jobs->size(), wall_s);
    }
  };
  std::vector<std::thread> threads;
  for (std::int64_t t = 1; t < args.jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
}

}  // namespace

int RunCertify(const CertifyArgs& args) {
  Outcome<std::string> req_text = ReadFile(args.requirements);
  if (!req_text.ok()) {
    std::fprintf(stderr, "adit: %s\n", req_text.error().message.c_str());
    return 2;
  }
  Outcome<std::vector<run::Requirement>> reqs = run::ParseRequirements(req_text.value(), args.requirements);
  if (!reqs.ok()) {
    std::fprintf(stderr, "adit: %s\n", reqs.error().message.c_str());
    return 1;
  }
  const std::vector<std::string> files = ScenarioFiles(args.catalogue);
  if (files.empty()) {
    std::fprintf(stderr, "adit: %s: no scenario files (*.yaml)\n", args.catalogue.c_str());
    return 2;
  }
  // Every scenario is read and its world built before the first run: a bad file fails at once.
  std::vector<run::Scenario> scenarios;
  std::vector<sim::World> worlds;
  for (const std::string& file : files) {
    Outcome<run::Scenario> scenario = run::LoadScenario(file);
    if (!scenario.ok()) {
      std::fprintf(stderr, "adit: %s\n", scenario.error().message.c_str());
      return 1;
    }
    Outcome<sim::World> world = run::BuildScenarioWorld(scenario.value());
    if (!world.ok()) {
      std::fprintf(stderr, "adit: %s\n", world.error().message.c_str());
      return 1;
    }
    scenarios.push_back(std::move(scenario).value());
    worlds.push_back(std::move(world).value());
  }
  std::vector<CertifyJob> jobs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (std::int64_t seed = 1; seed <= args.seeds; ++seed) {
      CertifyJob job;
      job.scenario = i;
      job.seed = seed;
      job.out_dir = args.out_dir + "/runs/" + scenarios[i].name + "/seed-" + std::to_string(seed);
      jobs.push_back(std::move(job));
    }
  }
  RunJobs(scenarios, worlds, &jobs, args);

  run::CertifyInput input;
  input.catalogue = args.catalogue;
  input.commit = GitCommit();
  input.seeds = args.seeds;
  input.requirements = reqs.value();
  for (CertifyJob& job : jobs) {
    if (!job.result->ok()) {
      std::fprintf(stderr, "adit: %s\n", job.result->error().message.c_str());
      return 2;
    }
    const run::Scenario& s = scenarios[job.scenario];
    input.runs.push_back({s.name, s.description, ReproduceLine(files[job.scenario], static_cast<std::uint64_t>(job.seed), job.out_dir),
                          job.result->value()});
  }
  const run::CertifyReport report = run::BuildCertifyReport(input);
  for (const auto& [name, text] : {std::pair<const char*, const std::string*>{"report.md", &report.markdown},
                                   {"report.json", &report.json}}) {
    if (Status st = WriteFileAtomic(args.out_dir + "/" + name, *text)) {
      std::fprintf(stderr, "adit: %s\n", st->message.c_str());
      return 2;
    }
  }
  std::printf("certify: %zu scenarios x %lld seeds; %lld checks fail; report %s/report.md\n", files.size(),
              static_cast<long long>(args.seeds), static_cast<long long>(report.checks_failed), args.out_dir.c_str());
  return report.checks_failed > 0 ? 1 : 0;
}

}  // namespace adit::cli
