// pipetrace export: the trace inside one HTML file, read back here as the viewer reads it (its
// data block). What the viewer does with it in chromium is web.export's; this is the C++ side,
// which the sanitizer run checks too.
#include <doctest/doctest.h>

#include <regex>
#include <set>
#include <string>

#include "cli_helpers.h"
#include "two_squares.h"

using nlohmann::json;

namespace {

struct Exported {
  std::string html;
  std::string block;  // the data block's text, as written
  json data;
};

Exported read_export(const std::string& file) {
  Exported e;
  e.html = slurp(file);
  const std::string open = R"(<script type="application/json" id="pipetrace-embedded">)";
  const size_t at = e.html.find(open);
  REQUIRE(at != std::string::npos);
  const size_t end = e.html.find("</script>", at);
  REQUIRE(end != std::string::npos);
  e.block = e.html.substr(at + open.size(), end - at - open.size());
  e.data = json::parse(e.block);
  return e;
}

}  // namespace

TEST_CASE("export: the data block holds the trace's files, its pictures and explain's answers") {
  Scratch s("export-block");
  std::ofstream(s / "scene.json") << kTwoSquares;
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t"), s).code == 0);
  const Run r = pipetrace("export " + quote(s / "t") + " " + quote(s / "t.html"), s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const Exported e = read_export(s / "t.html");
  CHECK(e.data["pipetrace_export"] == 1);
  CHECK(e.data["source"] == s / "t");
  CHECK(e.data["limit_bytes"] == 32 << 20);

  // Every JSON file of the folder, the same values.
  std::set<std::string> names;
  for (const auto& f : fs::directory_iterator(s / "t"))
    if (f.path().extension() == ".json") names.insert(f.path().filename().string());
  std::set<std::string> held;
  for (const auto& [name, value] : e.data["files"].items()) {
    held.insert(name);
    CHECK_MESSAGE(value == json::parse(slurp(s / ("t/" + name))), name);
  }
  CHECK(held == names);

  // Every picture: the frame and the stage folders' PNGs, as data: URLs of the PNG's bytes
  // ("iVBORw0KGgo" is base64 of the PNG signature 89 50 4E 47 0D 0A 1A 0A).
  std::set<std::string> pictures;
  for (const auto& f : fs::recursive_directory_iterator(s / "t"))
    if (f.path().extension() == ".png") pictures.insert(fs::relative(f.path(), s / "t").string());
  std::set<std::string> embedded;
  for (const auto& [name, url] : e.data["pictures"].items()) {
    embedded.insert(name);
    const std::string u = url.get<std::string>();
    CHECK(u.rfind("data:image/png;base64,iVBORw0KGgo", 0) == 0);
    const size_t bytes = fs::file_size(s / ("t/" + name));
    CHECK(u.size() - 22 == 4 * ((bytes + 2) / 3));
  }
  CHECK(embedded == pictures);
  CHECK(e.data["left_out"].empty());

  // No "<" in the block (each is \u003c), so no string can end it; the name reads back whole.
  CHECK(e.block.find('<') == std::string::npos);
  CHECK(e.data["files"]["01-world.json"]["objects"][0]["name"] == "near <b>red</b>");

  // explain --polygon's answer for each polygon, as the command gives it.
  const Run far = pipetrace("explain " + quote(s / "t") + " --polygon 1 --json", s);
  REQUIRE(far.code == 0);
  CHECK(e.data["explain"]["polygons"]["1"] == json::parse(far.out));
  CHECK(e.data["explain"]["polygons"].size() == 2);
}

TEST_CASE(
    "export: a trace whose JSON does not fit the limit, or an output inside the trace, is refused") {
  Scratch s("export-refused");
  std::ofstream(s / "scene.json") << kTwoSquares;
  REQUIRE(
      pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t") + " --no-pictures", s)
          .code == 0);
  // A manifest padded past 1 MB on its own: refused before anything is written.
  json manifest = json::parse(slurp(s / "t/trace.json"));
  manifest["padding"] = std::string(1100000, 'x');
  std::ofstream(s / "t/trace.json") << manifest.dump();
  Run r = pipetrace("export " + quote(s / "t") + " " + quote(s / "t.html") + " --limit-mb 1", s);
  CHECK(r.code == 1);
  CHECK(r.err.find("trace.json: 1.") != std::string::npos);
  CHECK(r.err.find("more than the file's limit of 1 MB") != std::string::npos);
  CHECK_FALSE(fs::exists(s / "t.html"));
  r = pipetrace("export " + quote(s / "t") + " " + quote(s / "t/inside.html"), s);
  CHECK(r.code == 1);
  CHECK(r.err.find("inside the trace folder") != std::string::npos);
  CHECK_FALSE(fs::exists(s / "t/inside.html"));
  r = pipetrace("export " + quote(s / "missing") + " " + quote(s / "x.html"), s);
  CHECK(r.code == 1);
  CHECK(r.err.find("no such trace folder") != std::string::npos);
}
