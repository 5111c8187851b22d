// The comparison of one scene's two traces, the submission's against the reference's: one
// Comparer walks the stages in order (run), each stage's part in a file of its own
// (compare_cull.cpp ... compare_shade.cpp), sharing what an earlier stage found (the polygons and
// pixels already diverged, which later stages leave out) and the checks' results.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "grade/compare.h"
#include "grade/diagnose.h"
#include "grade/folder.h"
#include "grade/json_diff.h"

namespace pt::grade {

// "03-cull.json": a stage's file in a trace folder.
std::string stage_file(Stage s);

class Comparer {
 public:
  Comparer(const TraceFolder& ref, const TraceFolder& sub, SceneResult& res, std::string scratch)
      : ref_(ref), sub_(sub), res_(res), scratch_(std::move(scratch)) {}

  void run();

 private:
  const TraceFolder &ref_, &sub_;
  SceneResult& res_;
  std::string scratch_;
  const Json *rman_ = nullptr, *sman_ = nullptr;
  int W_ = 0, H_ = 0;
  // every span of the trace is in it (no window, or a window over the whole image)
  bool complete_ = true;
  // why a stage file of the submission could not be read: nothing later is compared
  std::string broken_;
  std::set<int64_t> bad_;  // polygons left out of every later comparison
  std::vector<uint8_t> bad_px_;

  CheckResult& check(const char* id);
  void fail(const char* id, const std::string& message);
  void ok(const char* id, size_t n = 1);
  // The later parts of a stage that a polygon (or fragment) never reached, because an earlier
  // part diverged there: they fail too, since their inputs did not agree.
  void unreached(std::initializer_list<const char*> ids, const std::string& at);
  bool bad(int64_t p) const;
  bool bad_px(int i, int j) const;
  void set_bad_px(int i, int j);

  // What a diagnosis (diagnose.h) reads at a divergence: the field, both values, their records.
  static Divergence divergence(const char* check, const Diff& d, const Json* r, const Json* s);

  void all_checks_of(Stage s, const std::function<void(CheckResult&)>& f);

  const Json* ref_file(const std::string& name);

  static bool traced(const Json* manifest, Stage s);

  // The records of stage s from both traces, or false with the stage's checks settled.
  bool load(Stage s, const Json*& r, const Json*& sb);
  // Another stage's records, for the evidence of what a stage passed on; nullptr if unreadable.
  const Json* records(const TraceFolder& f, const Json* manifest, Stage s);
  const Json* header(const TraceFolder& f, Stage s, const char* key);
  // Stage s's records of both traces by polygon, for what the stage before it passed on;
  // `both`: each trace has them (otherwise there is no evidence to compare).
  struct PassedOn {
    Index ref, sub;
    bool both;
  };
  PassedOn passed_on(Stage s);

  // The shared loop of the stages with one record per polygon (cull, clip, screen, depth,
  // shade): each reference record with a polygon id, except those of polygons already diverged
  // when `skip_bad`, and the submission's record of the same polygon, with "STAGE: polygon N"
  // for messages. Where the submission has none, `missing` fails ("no record in 04-clip.json")
  // and `on_missing` runs; else `visit` compares the two.
  using Visit = std::function<void(int64_t p, const Json& r, const Json& s, const std::string& at)>;
  void each_polygon(Stage stage, const Json& R, const Index& sub, const char* missing,
                    bool skip_bad, const Visit& visit,
                    const std::function<void(int64_t p, const Json& r)>& on_missing = {});

  // ---- trace.json ----

  bool manifests();

  // ---- cull: E9 ----

  void cull();
  static std::pair<size_t, size_t> inverted_verdicts(const Json& R, const Index& sub);
  static bool edge_on(const Json& r);

  // ---- clip: E10-E13 ----

  void clip();

  bool clip_polygon(const Json& r, const Json& s, const std::string& at);

  bool crossings(const Json& a, const Json& b, const std::string& where, const Json* before,
                 const Json* sbefore);

  static bool has_crossings(const Json& r, const char* key);

  static std::string crossing_text(const Diff& d);

  bool clip_passed_on(const Json& r, int64_t p, const std::string& at, bool have, const Index& rs,
                      const Index& ss);

  // ---- screen: E14, E15 ----

  void screen();

  bool screen_polygon(const Json& r, const Json& s, const std::string& at);

  bool screen_passed_on(int64_t p, const std::string& at, bool have, const Index& rs,
                        const Index& ss);

  // ---- raster: E16, E17, E18, E20 ----

  using Spans = std::map<int64_t, std::map<int64_t, const Json*>>;  // polygon -> scanline -> span
  static Spans spans_of(const Json* records);

  void raster();

  bool raster_polygon(int64_t p, const std::map<int64_t, const Json*>& a,
                      const std::map<int64_t, const Json*>& b);

  using Intervals = std::vector<std::pair<int64_t, int64_t>>;
  std::string coverage_diagnosed(const std::string& message, const Json* r, const Json* s,
                                 const Intervals& missing, const Intervals& extra);

  bool raster_passed_on(int64_t p, const Index& rd, const Index& sd);

  void mark_pixels_of_bad_polygons();

  // ---- depth: E18, E19 ----

  using Fragments = std::map<std::tuple<int64_t, int, int>, const Json*>;  // (polygon, i, j)
  Fragments shade_fragments(const TraceFolder& f);

  void depth();

  bool fragment(const Json& a, const Json& b, const std::string& px, const Json* span, bool tested);

  Divergence depth_divergence(const Diff& d, const Json& a, const Json& b, const Json* span);

  // The final image `name` of both traces, on the grid the stages drew (not a resolved image of
  // several samples per pixel); false if there is none to compare, with `check` failed (naming
  // `stage`) where the submission's cannot be read.
  bool final_images(const std::string& name, const char* check, const char* stage, Image& ref,
                    Image& sub);
  void final_depth();

  // ---- shade: E21, E22, E24-E26 ----

  void shade();

  void final_colour();
};

}  // namespace pt::grade
