#include "cli/batch.h"

#include <fstream>
#include <iostream>

#include "scene/scene.h"

namespace pt {

std::vector<std::pair<std::string, std::string>> read_batch(const std::string& list) {
  std::ifstream in(list, std::ios::binary);
  if (!in)
    throw InputError("--batch " + list +
                     ": cannot read this file; give a file of SCENE<TAB>OUTDIR lines");
  std::vector<std::pair<std::string, std::string>> jobs;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const size_t tab = line.find('\t');
    if (tab == std::string::npos || tab == 0 || tab + 1 == line.size() ||
        line.find('\t', tab + 1) != std::string::npos)
      throw InputError("--batch " + list + ", line " + std::to_string(n) +
                       ": expected SCENE<TAB>OUTDIR (one tab between two paths)");
    if (jobs.size() == 10000)
      throw InputError("--batch " + list + ": more than 10000 lines; split it");
    jobs.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return jobs;
}

int run_batch(
    const std::string& list,
    const std::function<void(const std::string& scene, const std::string& out)>& trace_one) {
  const auto jobs = read_batch(list);
  int failed = 0;
  for (size_t k = 0; k < jobs.size(); ++k) {
    try {
      trace_one(jobs[k].first, jobs[k].second);
      std::cout << "trace: " << jobs[k].second << "/trace.json\n";
    } catch (const InputError& e) {
      std::cerr << "pipetrace: error: --batch " << list << ", scene " << k + 1 << " ("
                << jobs[k].first << "): " << e.what() << "\n";
      ++failed;
    }
  }
  std::cout << "batch: " << jobs.size() - size_t(failed) << " of " << jobs.size()
            << " scenes traced\n";
  return failed ? 1 : 0;
}

}  // namespace pt
