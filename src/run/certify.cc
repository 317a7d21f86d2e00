#include "run/certify.h"

#include <map>
#include <set>

#include "base/reason_text.h"
#include "io/json_writer.h"

namespace adit::run {
namespace {

std::string Trim(std::string s) {
  const std::size_t a = s.find_first_not_of(" \t*-#");
  if (a == std::string::npos) return "";
  s = s.substr(a);
  while (!s.empty() && (s.back() == ' ' || s.back() == '*' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string Object(JsonLine line) {
  std::string text = line.Finish();
  text.pop_back();
  return text;
}

// One expectation's verdict on one run.
struct Check {
  const CertifiedRun* run;
  const ExpectationResult* result;
};

// Checks grouped by requirement id ("" for expectations that name none), in run order.
std::map<std::string, std::vector<Check>> ByRequirement(const CertifyInput& in) {
  std::map<std::string, std::vector<Check>> checks;
  for (const CertifiedRun& run : in.runs) {
    for (const ExpectationResult& x : run.result.expectations) checks[x.requirement].push_back({&run, &x});
  }
  return checks;
}

std::string Verdict(const std::vector<Check>& checks) {
  if (checks.empty()) return "not shown";
  for (const Check& c : checks) {
    if (!c.result->pass) return "fail";
  }
  return "pass";
}

std::string EscapeCell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

void MarkdownRequirement(const Requirement& req, const std::vector<Check>& checks, std::string* md) {
  std::int64_t failed = 0;
  for (const Check& c : checks) failed += c.result->pass ? 0 : 1;
  *md += "## " + req.id + ": " + req.statement + "\n\n";
  const std::string verdict = Verdict(checks);
  *md += "**Verdict: " + verdict + "**";
  if (!checks.empty()) *md += " (" + std::to_string(checks.size() - failed) + " of " + std::to_string(checks.size()) + " checks pass)";
  *md += "\n\n";
  if (checks.empty()) {
    *md += "No scenario of the catalogue shows this requirement.\n\n";
    return;
  }
  *md += "| scenario | expectation | seed | verdict | expected | measured |\n|---|---|---|---|---|---|\n";
  for (const Check& c : checks) {
    *md += "| " + c.run->scenario + " | " + c.result->id + " | " + std::to_string(c.run->result.seed) + " | " +
           (c.result->pass ? "pass" : "**FAIL**") + " | " + EscapeCell(c.result->expected) + " | " +
           EscapeCell(c.result->measured) + " |\n";
  }
  *md += "\n";
}

std::string Markdown(const CertifyInput& in, const std::map<std::string, std::vector<Check>>& checks,
                     std::int64_t failed_total, std::int64_t total) {
  std::string md = "# Certification report\n\n";
  md += "Catalogue `" + in.catalogue + "`, " + std::to_string(in.runs.size() / std::max<std::int64_t>(1, in.seeds)) +
        " scenarios x seeds 1.." + std::to_string(in.seeds) + ", commit " + in.commit + ".\n\n";
  md += std::to_string(total - failed_total) + " of " + std::to_string(total) +
        " checks (expectation x seed) pass. Every expectation is reported as measured, from the simulator's ground "
        "truth; none is relaxed to pass. A failing check is a requirement today's core does not meet in that "
        "scenario (see docs/requirements.md for what is known to be missing).\n\n";
  md += "| requirement | verdict | checks passed |\n|---|---|---|\n";
  for (const Requirement& req : in.requirements) {
    auto it = checks.find(req.id);
    const std::vector<Check> none;
    const std::vector<Check>& list = it == checks.end() ? none : it->second;
    std::int64_t passed = 0;
    for (const Check& c : list) passed += c.result->pass ? 1 : 0;
    md += "| " + req.id + " | " + Verdict(list) + " | " + std::to_string(passed) + " / " + std::to_string(list.size()) + " |\n";
  }
  md += "\n";
  for (const Requirement& req : in.requirements) {
    auto it = checks.find(req.id);
    MarkdownRequirement(req, it == checks.end() ? std::vector<Check>{} : it->second, &md);
  }
  return md;
}

void MarkdownRuns(const CertifyInput& in, std::string* md) {
  *md += "## Runs\n\n| scenario | seed | outcome | final state | time s | driven m | collision | passed | failed |\n"
         "|---|---|---|---|---|---|---|---|---|\n";
  for (const CertifiedRun& run : in.runs) {
    const RunFacts& f = run.result.facts;
    std::int64_t passed = 0;
    for (const ExpectationResult& x : run.result.expectations) passed += x.pass ? 1 : 0;
    *md += "| " + run.scenario + " | " + std::to_string(run.result.seed) + " | " + f.outcome + " | " +
           MissionStateName(f.final_state) + " | " + Seconds2(f.end_us) + " | " + Fixed2(f.driven_m) + " | " +
           EscapeCell(f.collided ? f.collision_what : "none") + " | " + std::to_string(passed) + " | " +
           std::to_string(run.result.expectations.size() - passed) + " |\n";
  }
  *md += "\n## Failures and how to reproduce them\n\n";
  bool any = false;
  for (const CertifiedRun& run : in.runs) {
    for (const ExpectationResult& x : run.result.expectations) {
      if (x.pass) continue;
      any = true;
      *md += "- " + run.scenario + " seed " + std::to_string(run.result.seed) + ", " + x.id +
             (x.requirement.empty() ? "" : " (" + x.requirement + ")") + ": " + x.measured + "\n  `" + run.reproduce + "`\n";
    }
  }
  if (!any) *md += "None.\n";
}

}  // namespace

Outcome<std::vector<Requirement>> ParseRequirements(const std::string& text, const std::string& file_name) {
  std::vector<Requirement> out;
  std::set<std::string> seen;
  std::size_t begin = 0;
  for (int line = 1; begin < text.size(); ++line) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string t = Trim(text.substr(begin, end - begin));
    begin = end + 1;
    if (t.rfind("REQ-", 0) != 0) continue;
    const std::size_t colon = t.find(':');
    if (colon == std::string::npos) return Error{file_name + ":" + std::to_string(line) + ": expected 'REQ-n: statement'"};
    Requirement req{Trim(t.substr(0, colon)), Trim(t.substr(colon + 1))};
    if (!seen.insert(req.id).second) return Error{file_name + ":" + std::to_string(line) + ": duplicate " + req.id};
    out.push_back(req);
  }
  if (out.empty()) return Error{file_name + ": no requirements (lines 'REQ-n: statement')"};
  return out;
}

CertifyReport BuildCertifyReport(const CertifyInput& in) {
  const std::map<std::string, std::vector<Check>> checks = ByRequirement(in);
  CertifyReport report;
  std::int64_t total = 0;
  for (const CertifiedRun& run : in.runs) {
    for (const ExpectationResult& x : run.result.expectations) {
      ++total;
      report.checks_failed += x.pass ? 0 : 1;
    }
  }
  report.markdown = Markdown(in, checks, report.checks_failed, total);
  std::set<std::string> known;
  for (const Requirement& r : in.requirements) known.insert(r.id);
  for (const auto& [id, list] : checks) {
    if (known.count(id)) continue;
    Requirement orphan{id.empty() ? "(none)" : id, id.empty() ? "expectations that name no requirement"
                                                              : "not in the requirements file"};
    MarkdownRequirement(orphan, list, &report.markdown);
  }
  MarkdownRuns(in, &report.markdown);

  std::string reqs = "[";
  for (const Requirement& req : in.requirements) {
    auto it = checks.find(req.id);
    const std::vector<Check> none;
    const std::vector<Check>& list = it == checks.end() ? none : it->second;
    std::string items = "[";
    for (const Check& c : list) {
      if (items.size() > 1) items += ",";
      JsonLine line;
      line.Str("scenario", c.run->scenario).Str("expectation", c.result->id).Int("seed", static_cast<std::int64_t>(c.run->result.seed));
      line.Bool("pass", c.result->pass).Str("expected", c.result->expected).Str("measured", c.result->measured);
      if (c.result->value) line.Num("value", *c.result->value);
      items += Object(std::move(line));
    }
    items += "]";
    if (reqs.size() > 1) reqs += ",";
    reqs += Object(JsonLine().Str("id", req.id).Str("statement", req.statement).Str("verdict", Verdict(list)).Raw("checks", items));
  }
  reqs += "]";
  std::string runs = "[";
  for (const CertifiedRun& run : in.runs) {
    if (runs.size() > 1) runs += ",";
    std::int64_t failed = 0;
    for (const ExpectationResult& x : run.result.expectations) failed += x.pass ? 0 : 1;
    runs += Object(JsonLine()
                       .Str("scenario", run.scenario)
                       .Int("seed", static_cast<std::int64_t>(run.result.seed))
                       .Str("outcome", run.result.facts.outcome)
                       .Str("final_state", MissionStateName(run.result.facts.final_state))
                       .Int("time_us", run.result.facts.end_us)
                       .Num("distance_m", run.result.facts.driven_m)
                       .Int("expectations_failed", failed)
                       .Str("reproduce", run.reproduce));
  }
  runs += "]";
  report.json = JsonLine()
                    .Str("catalogue", in.catalogue)
                    .Str("commit", in.commit)
                    .Int("seeds", in.seeds)
                    .Int("checks", total)
                    .Int("checks_failed", report.checks_failed)
                    .Raw("requirements", reqs)
                    .Raw("runs", runs)
                    .Finish();
  return report;
}

}  // namespace adit::run
