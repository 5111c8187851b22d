// pipetrace_lesson_check: runs a lesson README's commands and checks every marked number
// against the traces they write (see markers.h). tools/gallery uses it for the gallery, whose
// wrong pictures come from wrong builds that the unit tests do not have:
//
//   pipetrace_lesson_check --source . --out DIR --binary build/pipetrace=build/pipetrace
//       --binary build-gallery/clip-after-divide/pipetrace=... [--pictures]
//       lessons/gallery/README.md
//
// Only commands whose binary is given are run; the markers on their traces are checked. Exit
// status 0 when every command ran and every checked marker holds, 1 otherwise (each problem on
// its own line, naming the README, the line and both values).
#include <cstdio>
#include <cstring>
#include <iostream>

#include "markers.h"

int main(int argc, char** argv) {
  namespace lm = lesson_markers;
  lm::RunOptions o;
  std::vector<std::string> readmes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--source")
      o.source = value();
    else if (a == "--out")
      o.scratch = value();
    else if (a == "--pictures")
      o.pictures = true;
    else if (a == "--binary") {
      const std::string b = value();
      const size_t eq = b.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "--binary: expected README_NAME=EXECUTABLE, got %s\n", b.c_str());
        return 2;
      }
      o.binaries[b.substr(0, eq)] = b.substr(eq + 1);
    } else
      readmes.push_back(a);
  }
  if (o.source.empty() || o.scratch.empty() || readmes.empty() || o.binaries.empty()) {
    std::fprintf(
        stderr,
        "usage: pipetrace_lesson_check --source DIR --out DIR --binary NAME=EXE... [--pictures] README...\n");
    return 2;
  }
  int failures = 0, checked_total = 0;
  for (const std::string& file : readmes) {
    const lm::Readme r = lm::parse_readme(file, file);
    std::vector<std::string> unmapped;
    std::vector<std::string> problems = r.problems;
    for (const std::string& p : lm::run_commands(r, o, unmapped)) problems.push_back(p);
    int checked = 0;
    for (const std::string& p : lm::check_claims(r, o.scratch, unmapped, &checked))
      problems.push_back(p);
    for (const std::string& p : problems) std::cout << p << "\n";
    std::cout << file << ": " << r.commands.size() - unmapped.size() << " commands run, " << checked
              << " markers checked, " << problems.size() << " problems\n";
    failures += int(problems.size());
    checked_total += checked;
  }
  return failures == 0 && checked_total > 0 ? 0 : 1;
}
