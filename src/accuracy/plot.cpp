#include "accuracy/plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace pt {
namespace {

constexpr double kW = 760, kH = 500, kLeft = 80, kRight = 190, kTop = 40, kBottom = 60;

// Okabe-Ito colours and a mark per knob, so the knobs differ in shape as well as colour.
struct Style {
  const char* colour;
  const char* mark;  // circle, square, triangle, diamond, cross, star
};
const std::map<std::string, Style> kStyles = {
    {"baseline", {"#000000", "star"}},        {"shading", {"#E69F00", "circle"}},
    {"interpolation", {"#56B4E9", "square"}}, {"arithmetic", {"#009E73", "triangle"}},
    {"samples", {"#0072B2", "diamond"}},      {"tessellation", {"#D55E00", "cross"}},
    {"depth", {"#CC79A7", "circle"}}};
Style style_of(const std::string& knob) {
  auto it = kStyles.find(knob);
  return it == kStyles.end() ? Style{"#777777", "circle"} : it->second;
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s)
    o += c == '<'   ? "&lt;"
         : c == '>' ? "&gt;"
         : c == '&' ? "&amp;"
         : c == '"' ? "&quot;"
                    : std::string(1, c);
  return o;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string mark(const Style& st, double x, double y) {
  std::ostringstream s;
  const std::string fill = std::string("fill=\"") + st.colour + "\"";
  const std::string m = st.mark;
  if (m == "square")
    s << "<rect x=\"" << x - 5 << "\" y=\"" << y - 5 << "\" width=\"10\" height=\"10\" " << fill
      << "/>";
  else if (m == "triangle")
    s << "<polygon points=\"" << x << "," << y - 6 << " " << x + 6 << "," << y + 5 << " " << x - 6
      << "," << y + 5 << "\" " << fill << "/>";
  else if (m == "diamond")
    s << "<polygon points=\"" << x << "," << y - 7 << " " << x + 6 << "," << y << " " << x << ","
      << y + 7 << " " << x - 6 << "," << y << "\" " << fill << "/>";
  else if (m == "cross")
    s << "<path d=\"M" << x - 5 << " " << y - 5 << "L" << x + 5 << " " << y + 5 << "M" << x - 5
      << " " << y + 5 << "L" << x + 5 << " " << y - 5 << "\" stroke=\"" << st.colour
      << "\" stroke-width=\"3\"/>";
  else if (m == "star")
    s << "<polygon points=\"" << x << "," << y - 8 << " " << x + 2.5 << "," << y - 2.5 << " "
      << x + 8 << "," << y - 2 << " " << x + 4 << "," << y + 2 << " " << x + 5 << "," << y + 8
      << " " << x << "," << y + 5 << " " << x - 5 << "," << y + 8 << " " << x - 4 << "," << y + 2
      << " " << x - 8 << "," << y - 2 << " " << x - 2.5 << "," << y - 2.5 << "\" " << fill << "/>";
  else
    s << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" " << fill << "/>";
  return s.str();
}

// An axis from lo to hi onto [a, b] pixels; logarithmic when the data span more than 10x.
struct Axis {
  double lo, hi, a, b;
  bool log;
  double operator()(double v) const {
    const double f = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return a + f * (b - a);
  }
  std::vector<double> ticks() const {
    std::vector<double> t;
    if (log) {
      for (double d = std::pow(10, std::floor(std::log10(lo))); d <= hi * 1.0001; d *= 10)
        for (double m : {1.0, 2.0, 5.0})
          if (m * d >= lo * 0.9999 && m * d <= hi * 1.0001) t.push_back(m * d);
    } else {
      const double raw = (hi - lo) / 5, p = std::pow(10, std::floor(std::log10(raw)));
      const double step = raw / p < 2 ? 2 * p : raw / p < 5 ? 5 * p : 10 * p;
      for (double v = std::ceil(lo / step) * step; v <= hi * 1.0001; v += step) t.push_back(v);
    }
    return t;
  }
};

Axis time_axis(const std::vector<double>& t) {
  double lo = *std::min_element(t.begin(), t.end()), hi = *std::max_element(t.begin(), t.end());
  lo = std::max(lo, 1e-6);
  const bool log = hi / lo > 10;
  if (log) return {lo / 1.25, hi * 1.25, kLeft, kW - kRight, true};
  const double pad = std::max((hi - lo) * 0.1, hi * 0.05);
  return {std::max(0.0, lo - pad), hi + pad, kLeft, kW - kRight, false};
}

// [low, high] of a time's total (its spread), in ms; the median at both ends where no range is
// given.
std::pair<double, double> total_range(const ojson& times) {
  const double median = times["time_ms"]["total"].get<double>();
  const ojson* r = times.contains("time_range_ms") ? &times["time_range_ms"] : nullptr;
  if (!r || !r->contains("total") || !(*r)["total"].is_array() || (*r)["total"].size() != 2)
    return {median, median};
  return {(*r)["total"][0].get<double>(), (*r)["total"][1].get<double>()};
}

// A bar from x0 to x1 at y, with a tick at each end: the spread of a time's runs.
std::string range_bar(double x0, double x1, double y, const std::string& stroke, const char* dash) {
  std::ostringstream s;
  s << "<path d=\"M" << x0 << " " << y << " H" << x1 << "\" stroke=\"" << stroke
    << "\" stroke-width=\"1.3\"" << dash << "/>"
    << "<path d=\"M" << x0 << " " << y - 4 << " V" << y + 4 << " M" << x1 << " " << y - 4 << " V"
    << y + 4 << "\" stroke=\"" << stroke << "\" stroke-width=\"1.3\"/>";
  return s.str();
}

}  // namespace

void write_accuracy_svg(const std::string& path, const ojson& acc) {
  const ojson& settings = acc.at("settings");
  std::vector<double> times, errors, ends;
  std::vector<std::pair<double, double>> ranges;
  for (const ojson& s : settings) {
    times.push_back(s["time_ms"]["total"].get<double>()),
        errors.push_back(s["error"]["rmse_mean"].get<double>());
    ranges.push_back(total_range(s));
    ends.push_back(ranges.back().first), ends.push_back(ranges.back().second);
  }
  if (times.empty()) return;
  // The baseline timed again after every other setting: its bar too, so the axis holds it.
  const bool has_last = acc.contains("baseline_timed_last");
  const std::pair<double, double> last =
      has_last ? total_range(acc["baseline_timed_last"]) : std::pair<double, double>{};
  if (has_last) ends.push_back(last.first), ends.push_back(last.second);
  // The time axis covers every bar's ends, not only the medians.
  const Axis x = time_axis(ends);
  const double emax = std::max(*std::max_element(errors.begin(), errors.end()), 1e-9);
  const Axis y{0, emax * 1.1, kH - kBottom, kTop, false};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"12\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << kLeft
    << "\" y=\"22\" font-size=\"15\">What accuracy costs: " << esc(acc.value("scene_file", ""))
    << "</text>\n";
  for (double t : x.ticks())
    o << "<line x1=\"" << x(t) << "\" x2=\"" << x(t) << "\" y1=\"" << kTop << "\" y2=\""
      << kH - kBottom << "\" stroke=\"#eee\"/>"
      << "<text x=\"" << x(t) << "\" y=\"" << kH - kBottom + 16 << "\" text-anchor=\"middle\">"
      << num(t) << "</text>\n";
  for (double e : y.ticks())
    o << "<line x1=\"" << kLeft << "\" x2=\"" << kW - kRight << "\" y1=\"" << y(e) << "\" y2=\""
      << y(e) << "\" stroke=\"#eee\"/>"
      << "<text x=\"" << kLeft - 6 << "\" y=\"" << y(e) + 4 << "\" text-anchor=\"end\">" << num(e)
      << "</text>\n";
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kW - kRight - kLeft
    << "\" height=\"" << kH - kBottom - kTop << "\" fill=\"none\" stroke=\"#000\"/>\n";
  o << "<text x=\"" << (kLeft + kW - kRight) / 2 << "\" y=\"" << kH - 18
    << "\" text-anchor=\"middle\">time per frame, ms: the median; bars: the spread of the runs"
    << (x.log ? " (log scale)" : "") << "</text>\n";
  o << "<text transform=\"translate(20 " << (kTop + kH - kBottom) / 2
    << ") rotate(-90)\" text-anchor=\"middle\">error: RMSE against the reference</text>\n";
  // The Pareto front: its points in time order, joined by steps (each is the best error so far).
  std::vector<std::pair<double, double>> front;
  for (size_t i = 0; i < settings.size(); ++i)
    if (settings[i].value("pareto", false)) front.push_back({times[i], errors[i]});
  std::sort(front.begin(), front.end());
  if (!front.empty()) {
    o << "<path d=\"M" << x(front[0].first) << " " << y(front[0].second);
    for (size_t i = 1; i < front.size(); ++i)
      o << " H" << x(front[i].first) << " V" << y(front[i].second);
    o << "\" fill=\"none\" stroke=\"#444\" stroke-dasharray=\"5 3\"/>\n";
  }
  // The bars under the marks, in each knob's colour; the baseline timed last dashed, just below it.
  for (size_t i = 0; i < settings.size(); ++i) {
    o << range_bar(x(ranges[i].first), x(ranges[i].second), y(errors[i]),
                   style_of(settings[i]["knob"]).colour, "")
      << "\n";
    if (has_last && settings[i].value("baseline", false))
      o << range_bar(x(last.first), x(last.second), y(errors[i]) + 11, "#000000",
                     " stroke-dasharray=\"3 2\"")
        << "<circle cx=\"" << x(acc["baseline_timed_last"]["time_ms"]["total"].get<double>())
        << "\" cy=\"" << y(errors[i]) + 11 << "\" r=\"3\" fill=\"white\" stroke=\"#000000\"/>\n";
  }
  for (size_t i = 0; i < settings.size(); ++i) {
    const ojson& s = settings[i];
    const std::string knob = s["knob"], value = s["value"];
    o << mark(style_of(knob), x(times[i]), y(errors[i])) << "<text x=\"" << x(times[i]) + 8
      << "\" y=\"" << y(errors[i]) - 6 << "\" font-size=\"10\">"
      << esc(knob == "baseline" ? "baseline" : value) << "</text>\n";
  }
  double ly = kTop + 10;
  for (const char* k :
       {"baseline", "shading", "interpolation", "arithmetic", "samples", "tessellation", "depth"}) {
    o << mark(style_of(k), kW - kRight + 20, ly) << "<text x=\"" << kW - kRight + 32 << "\" y=\""
      << ly + 4 << "\">" << k << "</text>\n";
    ly += 20;
  }
  o << "<path d=\"M" << kW - kRight + 12 << " " << ly << " H" << kW - kRight + 28
    << "\" stroke=\"#444\" stroke-dasharray=\"5 3\"/><text x=\"" << kW - kRight + 32 << "\" y=\""
    << ly + 4 << "\">Pareto front</text>\n";
  ly += 20;
  o << range_bar(kW - kRight + 12, kW - kRight + 28, ly, "#444444", "") << "<text x=\""
    << kW - kRight + 32 << "\" y=\"" << ly + 4 << "\">the spread of the runs</text>\n";
  if (has_last) {
    ly += 20;
    o << range_bar(kW - kRight + 12, kW - kRight + 28, ly, "#000000", " stroke-dasharray=\"3 2\"")
      << "<text x=\"" << kW - kRight + 32 << "\" y=\"" << ly + 4
      << "\">baseline timed last</text>\n";
  }
  o << "</svg>\n";
  std::ofstream(path) << o.str();
}

}  // namespace pt
