// The lessons' number check: every number (or fact) a lesson README quotes from a trace carries
// a marker right after it, an HTML comment naming the trace file and the value's place in it:
//
//   Np . V = -4.5<!-- out/04/03-cull.json: records[polygon=2].Np_dot_V -->
//   the cube lands at (-1.09, -1, 1.71)<!-- out/01/01-world.json: records[vertex=4].world -->
//   `culled`<!-- out/04/03-cull.json: records[polygon=2].verdict -->
//   8<!-- out/04/03-cull.json: count records[verdict=culled] --> polygons are culled
//
// What a marker checks is the text just before it: a number, a bracketed tuple of numbers, a
// word, or a `code` word. A number must equal the trace's value to the precision it is printed
// with (0.69 for 0.6928; 12 for 12 exactly); a tuple element by element; a word exactly (a JSON
// string, or true/false). `count PATH` is the number of elements PATH selects.
//
// PATH: keys joined by '.', ["key"] for keys such as "uv/w", [3] for an index, [*] for every
// element, and [key=value,key=value] for the elements of an array whose fields match (a number,
// a word, or numbers joined by ';' for an array, as in [pixel=30;22]). Without `count` a path
// must select exactly one value.
//
// The trace files are written by the README's own commands: every line of a fenced code block
// that starts with `build/pipetrace` (or another binary the caller maps, as tools/gallery does
// for its wrong builds) is run, from the top of the source tree, with `out/...` inside a scratch
// folder. A marker's file must lie under the `-o` folder of one of them. Traces are made with
// --no-pictures --snapshot-every 0 added unless the caller wants pictures: the records are the
// same, only the pictures and snapshot images are left out.
//
// Outside code blocks, a decimal number without a marker is an error: no number typed by hand.
#pragma once
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lesson_markers {

using json = nlohmann::json;

struct Claim {
  int line = 0;
  std::string shown;   // the text the marker vouches for (a tuple without its brackets)
  bool tuple = false;  // shown was "(a, b, c)" or "[a, b, c]"
  std::string file;    // as written: out/04/03-cull.json
  std::string path;    // records[polygon=2].Np_dot_V
  bool count = false;
};

struct Command {
  int line = 0;
  std::string binary;  // the first word: build/pipetrace
  std::vector<std::string> args;
};

struct Readme {
  std::string name;  // as shown in messages: lessons/04-culling/README.md
  std::vector<Claim> claims;
  std::vector<Command> commands;
  std::vector<std::string> problems;  // unmarked numbers, malformed markers
};

inline std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep)
      out.push_back(cur), cur.clear();
    else
      cur += c;
  }
  out.push_back(cur);
  return out;
}

inline bool is_number(const std::string& s) {
  static const std::regex number(R"(^[+-]?[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?$)");
  return std::regex_match(s, number);
}

// The text a marker at `at` vouches for, and where it starts; empty when there is none.
inline std::pair<std::string, size_t> shown_before(const std::string& line, size_t at,
                                                   bool& tuple) {
  tuple = false;
  if (at == 0) return {"", at};
  const char last = line[at - 1];
  if (last == ')' || last == ']') {
    const char open = last == ')' ? '(' : '[';
    const size_t start = line.rfind(open, at - 1);
    if (start == std::string::npos) return {"", at};
    tuple = true;
    return {line.substr(start + 1, at - 2 - start), start};
  }
  if (last == '`') {
    const size_t start = line.rfind('`', at - 2);
    if (start == std::string::npos || at < 2) return {"", at};
    return {line.substr(start + 1, at - 2 - start), start};
  }
  size_t start = at;
  while (start > 0 && (std::isalnum(static_cast<unsigned char>(line[start - 1])) ||
                       std::string("_.+-").find(line[start - 1]) != std::string::npos))
    --start;
  return {line.substr(start, at - start), start};
}

// Decimal numbers outside code blocks and markers: each must carry a marker.
inline void find_unmarked(const std::string& name, int lineno, const std::string& blanked,
                          std::vector<std::string>& problems) {
  // not 127.0.0.1
  static const std::regex decimal(R"((^|[^0-9A-Za-z_.])(-?[0-9]+\.[0-9]+)(?![.0-9]))");
  for (auto it = std::sregex_iterator(blanked.begin(), blanked.end(), decimal);
       it != std::sregex_iterator(); ++it)
    problems.push_back(
        name + ":" + std::to_string(lineno) + ": the number " + (*it)[2].str() +
        " has no marker: follow it with <!-- FILE: PATH --> naming the trace value it quotes");
}

inline Readme parse_readme(const std::string& file, const std::string& name) {
  Readme r;
  r.name = name;
  std::ifstream in(file);
  if (!in) {
    r.problems.push_back(name + ": cannot be read");
    return r;
  }
  static const std::regex marker(R"(<!--(.*?)-->)");
  std::string line;
  int lineno = 0;
  bool fenced = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (fenced) {
      std::istringstream words(line);
      Command c{lineno, "", {}};
      words >> c.binary;
      if (c.binary.find("pipetrace") != std::string::npos &&
          c.binary.find('/') != std::string::npos) {
        for (std::string w; words >> w;) c.args.push_back(w);
        r.commands.push_back(c);
      }
      continue;
    }
    std::string blanked = line;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), marker);
         it != std::sregex_iterator(); ++it) {
      const size_t at = size_t(it->position(0));
      const std::string body = trim((*it)[1].str());
      const size_t colon = body.find(".json:");
      Claim c;
      c.line = lineno;
      if (colon == std::string::npos) {
        r.problems.push_back(name + ":" + std::to_string(lineno) +
                             ": a comment that is not a marker <!-- FILE.json: PATH -->: " + body);
        continue;
      }
      c.file = trim(body.substr(0, colon + 5));
      std::string path = trim(body.substr(colon + 6));
      if (path.rfind("count ", 0) == 0) c.count = true, path = trim(path.substr(6));
      c.path = path;
      size_t start = at;
      std::tie(c.shown, start) = shown_before(line, at, c.tuple);
      if (trim(c.shown).empty()) {
        r.problems.push_back(name + ":" + std::to_string(lineno) + ": the marker for " + c.path +
                             " follows no number or word");
        continue;
      }
      for (size_t k = start; k < at + size_t(it->length(0)); ++k) blanked[k] = ' ';
      r.claims.push_back(c);
    }
    // Inline code spans stay checked: a number in `...` is a number too.
    find_unmarked(name, lineno, blanked, r.problems);
  }
  return r;
}

// --- evaluating a path ------------------------------------------------------------------

struct Condition {
  std::string key, value;
};

inline bool matches(const json& element, const Condition& c) {
  if (!element.is_object() || !element.contains(c.key)) return false;
  const json& v = element[c.key];
  if (c.value.find(';') != std::string::npos) {
    const std::vector<std::string> parts = split(c.value, ';');
    if (!v.is_array() || v.size() != parts.size()) return false;
    for (size_t k = 0; k < parts.size(); ++k)
      if (!v[k].is_number() || !is_number(parts[k]) || v[k].get<double>() != std::stod(parts[k]))
        return false;
    return true;
  }
  if (is_number(c.value)) return v.is_number() && v.get<double>() == std::stod(c.value);
  if (c.value == "true" || c.value == "false")
    return v.is_boolean() && v.get<bool>() == (c.value == "true");
  return v.is_string() && v.get<std::string>() == c.value;
}

// The values `path` selects in `root`; an error message instead when a step finds nothing.
inline std::vector<const json*> select(const json& root, const std::string& path,
                                       std::string& error) {
  std::vector<const json*> nodes{&root};
  size_t i = 0;
  auto fail = [&](const std::string& why) {
    error = why + " (at \"" + path.substr(0, i) + "\")";
    return std::vector<const json*>{};
  };
  auto by_key = [&](const std::string& key) {
    std::vector<const json*> next;
    for (const json* n : nodes)
      if (n->is_object() && n->contains(key)) next.push_back(&(*n)[key]);
    return next;
  };
  while (i < path.size()) {
    if (path[i] == '.') ++i;
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos) return fail("no closing ]");
      const std::string inside = path.substr(i + 1, close - i - 1);
      i = close + 1;
      std::vector<const json*> next;
      if (inside.size() > 1 && inside.front() == '"' && inside.back() == '"') {
        next = by_key(inside.substr(1, inside.size() - 2));
      } else if (inside == "*") {
        for (const json* n : nodes)
          if (n->is_array())
            for (const json& e : *n) next.push_back(&e);
      } else if (std::regex_match(inside, std::regex("[0-9]+"))) {
        const size_t k = std::stoul(inside);
        for (const json* n : nodes)
          if (n->is_array() && k < n->size()) next.push_back(&(*n)[k]);
      } else {
        std::vector<Condition> conds;
        for (const std::string& part : split(inside, ',')) {
          const size_t eq = part.find('=');
          if (eq == std::string::npos) return fail("a filter needs key=value");
          conds.push_back({trim(part.substr(0, eq)), trim(part.substr(eq + 1))});
        }
        for (const json* n : nodes)
          if (n->is_array())
            for (const json& e : *n) {
              bool all = true;
              for (const Condition& c : conds) all = all && matches(e, c);
              if (all) next.push_back(&e);
            }
      }
      if (next.empty()) return fail("nothing matches [" + inside + "]");
      nodes = next;
      continue;
    }
    size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
    const std::string key = path.substr(i, end - i);
    i = end;
    nodes = by_key(key);
    if (nodes.empty()) return fail("no key \"" + key + "\"");
  }
  return nodes;
}

// How far a printed number may lie from the value: half a unit in its last printed digit.
inline double tolerance(const std::string& shown) {
  std::string mantissa = shown;
  int exponent = 0;
  const size_t e = shown.find_first_of("eE");
  if (e != std::string::npos)
    mantissa = shown.substr(0, e), exponent = std::stoi(shown.substr(e + 1));
  const size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : int(mantissa.size() - dot - 1);
  return 0.5 * std::pow(10.0, exponent - decimals) * (1 + 1e-9);
}

// "" when `shown` (one number or word) agrees with `value`, else what the trace has.
inline std::string compare_one(const std::string& shown_raw, const json& value) {
  const std::string shown = trim(shown_raw);
  if (is_number(shown)) {
    if (!value.is_number()) return value.dump();
    const double v = value.get<double>();
    if (std::abs(v - std::stod(shown)) <= tolerance(shown)) return "";
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  }
  if (value.is_string()) return value.get<std::string>() == shown ? "" : value.dump();
  if (value.is_boolean())
    return (shown == (value.get<bool>() ? "true" : "false")) ? "" : value.dump();
  return value.dump();
}

// Checks each claim against the files under `out_root`. A claim whose file lies under one of
// `skipped` (traces another binary makes) is not checked here; `checked` counts the others.
inline std::vector<std::string> check_claims(const Readme& r, const std::filesystem::path& out_root,
                                             const std::vector<std::string>& skipped,
                                             int* checked = nullptr) {
  std::vector<std::string> problems;
  std::map<std::string, json> cache;
  for (const Claim& c : r.claims) {
    bool skip = false;
    for (const std::string& s : skipped) skip = skip || c.file.rfind(s + "/", 0) == 0;
    if (skip) continue;
    const std::string where = r.name + ":" + std::to_string(c.line) + ": ";
    auto it = cache.find(c.file);
    if (it == cache.end()) {
      std::ifstream in(out_root / c.file);
      json j;
      if (!in) {
        problems.push_back(where + c.file + " was not written by any command of the README");
        continue;
      }
      try {
        j = json::parse(in);
      } catch (const std::exception& e) {
        problems.push_back(where + c.file + ": " + e.what());
        continue;
      }
      it = cache.emplace(c.file, std::move(j)).first;
    }
    std::string error;
    const std::vector<const json*> nodes = select(it->second, c.path, error);
    const std::string what = c.file + ": " + (c.count ? "count " : "") + c.path;
    if (!error.empty()) {
      problems.push_back(where + what + ": " + error);
      continue;
    }
    if (checked) ++*checked;
    if (c.count) {
      const std::string got = compare_one(c.shown, json(nodes.size()));
      if (!got.empty())
        problems.push_back(where + "shows " + c.shown + ", but " + what + " is " + got);
      continue;
    }
    if (nodes.size() != 1) {
      problems.push_back(where + what + " selects " + std::to_string(nodes.size()) +
                         " values, not one: narrow it");
      continue;
    }
    const json& v = *nodes[0];
    if (c.tuple) {
      const std::vector<std::string> parts = split(c.shown, ',');
      if (!v.is_array() || v.size() != parts.size()) {
        problems.push_back(where + "shows (" + c.shown + "), but " + what + " is " + v.dump());
        continue;
      }
      for (size_t k = 0; k < parts.size(); ++k)
        if (const std::string got = compare_one(parts[k], v[k]); !got.empty())
          problems.push_back(where + "shows (" + c.shown + "), but " + what + "[" +
                             std::to_string(k) + "] is " + got);
      continue;
    }
    if (const std::string got = compare_one(c.shown, v); !got.empty())
      problems.push_back(where + "shows " + trim(c.shown) + ", but " + what + " is " + got);
  }
  return problems;
}

// --- running the README's commands --------------------------------------------------------

struct RunOptions {
  std::filesystem::path source;                 // the top of the source tree
  std::filesystem::path scratch;                // out/... goes here
  std::map<std::string, std::string> binaries;  // README binary -> executable to run
  bool pictures = false;                        // keep pictures and snapshots
  // if given: run only the commands writing under these
  std::vector<std::string> only;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The command as run: lessons/... from the source tree, out/... in the scratch folder.
inline std::string command_line(const Command& c, const RunOptions& o, const std::string& exe) {
  std::string cmd = shell_quote(exe);
  bool trace = false, pictures = false, snapshots = false;
  for (const std::string& a : c.args) {
    std::string arg = a;
    if (a.rfind("lessons/", 0) == 0) arg = (o.source / a).string();
    if (a.rfind("out/", 0) == 0) arg = (o.scratch / a).string();
    trace = trace || a == "trace";
    pictures = pictures || a == "--no-pictures";
    snapshots = snapshots || a == "--snapshot-every";
    cmd += " " + shell_quote(arg);
  }
  if (trace && !o.pictures && !pictures) cmd += " --no-pictures";
  if (trace && !o.pictures && !snapshots) cmd += " --snapshot-every 0";
  return cmd;
}

// The `-o` folder a command writes, as written (out/04), or "".
inline std::string output_of(const Command& c) {
  for (size_t k = 0; k + 1 < c.args.size(); ++k)
    if (c.args[k] == "-o") return c.args[k + 1];
  return "";
}

// Runs every command whose binary is mapped (and, with `only`, whose output is wanted; `view` is
// left out: it serves until stopped).
// Returns the problems (a command that failed, with its output), and in `unmapped` the output
// folders of the commands that were not run.
inline std::vector<std::string> run_commands(const Readme& r, const RunOptions& o,
                                             std::vector<std::string>& unmapped) {
  std::vector<std::string> problems;
  for (const Command& c : r.commands) {
    auto exe = o.binaries.find(c.binary);
    bool wanted = o.only.empty();
    for (const std::string& prefix : o.only) wanted = wanted || output_of(c).rfind(prefix, 0) == 0;
    if (exe == o.binaries.end() || !wanted) {
      if (!output_of(c).empty()) unmapped.push_back(output_of(c));
      continue;
    }
    if (!c.args.empty() && c.args[0] == "view") continue;
    const std::filesystem::path log = o.scratch / "command.log";
    std::filesystem::create_directories(o.scratch);
    const std::string cmd =
        command_line(c, o, exe->second) + " > " + shell_quote(log.string()) + " 2>&1";
    const int status = std::system(cmd.c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    // `diff` exits 1 when the two traces differ, as diff(1) does: what a lesson shows it for.
    const bool differ = !c.args.empty() && c.args[0] == "diff" && code == 1;
    if (code != 0 && !differ) {
      std::ifstream in(log);
      std::stringstream out;
      out << in.rdbuf();
      std::string shown = c.binary;
      for (const std::string& a : c.args) shown += " " + a;
      problems.push_back(r.name + ":" + std::to_string(c.line) + ": `" + shown + "` exits with " +
                         std::to_string(code) + ": " + out.str());
    }
  }
  return problems;
}

}  // namespace lesson_markers
