#include "llvmpipe/options.h"

#include <map>
#include <string>

namespace pt::llvmpipe {
namespace {

const char* const kUsage =
    "usage: pipetrace-llvmpipe --frequency F --cull on|off --size N --runs R";

[[noreturn]] void refuse(const std::string& what) { throw UsageError(what + "\n" + kUsage); }

// A whole decimal integer from lo to hi, or refused naming the option.
int integer(const std::string& name, const std::string& text, int lo, int hi) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || v < lo || v > hi)
    refuse(name + ": \"" + text + "\" is not a whole number from " + std::to_string(lo) + " to " +
           std::to_string(hi));
  return int(v);
}

}  // namespace

Options parse_options(int argc, const char* const* argv) {
  std::map<std::string, std::string> given;
  for (int i = 1; i < argc; i += 2) {
    const std::string name = argv[i];
    if (name != "--frequency" && name != "--cull" && name != "--size" && name != "--runs")
      refuse("unknown option \"" + name + "\"");
    if (i + 1 >= argc) refuse(name + " needs a value");
    if (!given.emplace(name, argv[i + 1]).second) refuse(name + " is given twice");
  }
  for (const char* name : {"--frequency", "--cull", "--size", "--runs"})
    if (!given.count(name)) refuse(std::string(name) + " is missing");
  const std::string& cull = given["--cull"];
  if (cull != "on" && cull != "off") refuse("--cull: \"" + cull + "\" is not on or off");
  Options o;
  // The same limits as bench --scaling's --sizes; 400 is 3.2M triangles, past the series' 1M.
  o.frequency = integer("--frequency", given["--frequency"], 1, 400);
  o.cull = cull == "on";
  o.size = integer("--size", given["--size"], 16, 8192);
  o.runs = integer("--runs", given["--runs"], 1, 1000);
  return o;
}

}  // namespace pt::llvmpipe
