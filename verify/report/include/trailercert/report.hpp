// trailercert::report — SVG plots and one self-contained HTML file, with nothing but the C++
// standard library (plus POSIX for the atomic file write).  This header is the module's manual.
//
//   namespace report = trailercert::report;
//   report::LinePlot plane{.title = "Path and trajectory", .x_label = "x [m]", .y_label = "y [m]"};
//   plane.equal_aspect = true;
//   plane.series.push_back({.label = "reference", .x = rx, .y = ry, .dashed = true});
//   plane.series.push_back({.label = "closed loop", .x = cx, .y = cy});
//   plane.markers.push_back({cx.front(), cy.front(), "start"});
//
//   report::HtmlDocument doc("trailercert certificate");
//   doc.status_banner("certified: V decreases at rate >= 0.12 on the whole LDI", true);
//   doc.heading("Closed loop");
//   doc.raw_svg(report::svg(plane));
//   doc.table({"quantity", "value"}, {{"decay rate", report::format_number(0.12)}});
//   report::write_file_atomically("out/report.html", doc.str());
//
// All structs are aggregates whose members have default initializers, so designated initializers
// may leave any member out.
//
// Properties every function here keeps:
//  * Deterministic: the same input gives a byte-identical string.  Numbers are printed with
//    std::to_chars, never through a locale.
//  * Every piece of caller text (titles, labels, table cells, colours) is escaped.
//  * Nothing refers to an external resource: no scripts, fonts, stylesheets or images, and the
//    <svg> elements carry no xmlns (HTML5 does not need it inside HTML; use standalone_svg for an
//    .svg file of its own).
//  * Line plots: NaN/Inf points break a line and are never printed; on a log_y axis, points with
//    y <= 0 are skipped too and a note in the plot says how many.  Ticks are "nice" (steps of
//    1, 2 or 5 times a power of ten); a log axis has one tick per decade (labels thinned when
//    there are many decades).  Empty series and constant data are fine (the axis then spans
//    +-5% of the constant, or -0.5..0.5 around 0).  Coordinates are rounded to 0.1 px; a run of
//    more than kMaxRunPoints drawable points is decimated, see kMaxRunPoints.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trailercert/certificate_format.hpp"

namespace trailercert::report {

// ---- line plots ---------------------------------------------------------------------------------

struct Series {
  std::string label{};       // legend text; an empty label keeps the series out of the legend
  std::vector<double> x{}, y{};  // same length (the shorter length is used)
  std::string color{};       // any SVG colour, e.g. "#d62728"; empty: the next palette colour
  bool dashed = false;
};

struct Marker {  // a dot with a text label next to it, e.g. the start point
  double x = 0.0, y = 0.0;
  std::string label{};
};

// Decimation: a run of consecutive drawable points longer than kMaxRunPoints is split into
// kMaxRunPoints / 2 buckets of equal index length; each bucket keeps its first point and the points
// with its smallest and largest pixel y (in index order), and the run keeps its last point.  So
// every extreme of the curve survives and a polyline has at most ~1.5 * kMaxRunPoints points.
// Consecutive points that round to the same 0.1 px are written once.
inline constexpr std::size_t kMaxRunPoints = 2000;

struct LinePlot {
  std::string title{}, x_label{}, y_label{};
  std::vector<Series> series{};
  std::vector<Marker> markers{};
  bool log_y = false;  // decade ticks; y <= 0 skipped (and counted in a note)
  // One data unit is the same number of pixels in x and in y (ignored with log_y).
  bool equal_aspect = false;
  int width = 640, height = 400;  // pixels, the whole figure including title and legend
};

// One <svg> element (width/height attributes and a matching viewBox).
std::string svg(const LinePlot& plot);

// ---- interval bars (LDI entry ranges) -----------------------------------------------------------

struct RangeBar {
  std::string label{};         // e.g. "A[1][2]"
  double lo = 0.0, hi = 0.0;   // proved lower and upper bound
  std::optional<double> mark{};  // e.g. the nominal (straight-path) value
};

struct RangePlot {
  std::string title{}, x_label{};  // x_label is shown as a caption under the bars
  std::vector<RangeBar> bars{};
  std::string mark_label = "nominal";  // what RangeBar::mark means, for the legend and the numbers
  int width = 640;                     // the height follows from the number of bars
};

// One row per bar: label, the bar on the row's own axis, and "[lo, hi]" (and the mark) as numbers.
// Each row's axis runs from -M to +M with M the row's largest |value|, zero in the middle: entries
// of an LDI differ by orders of magnitude, and one shared axis would flatten the small ones to
// invisible slivers.  The symmetric per-row axis still shows the sign, whether zero is inside the
// range, the range width relative to the magnitude, and where the mark sits; the printed numbers
// give the scale.  Non-finite bounds are drawn to the axis end and printed as -inf/+inf symbols.
std::string svg(const RangePlot& plot);

// An <svg> element string made into the content of a standalone .svg file (XML declaration and
// the SVG namespace added).  Not needed for HtmlDocument::raw_svg.
std::string standalone_svg(std::string_view svg_element);

// ---- the HTML document --------------------------------------------------------------------------

// A single self-contained HTML5 page: inline CSS, no JavaScript, no external resources.  The
// title is the <title> and the first <h1>; the pieces appear in the order they are added.
class HtmlDocument {
 public:
  explicit HtmlDocument(std::string title);
  void heading(std::string_view text, int level = 2);  // level clamped to 1..6
  void paragraph(std::string_view text);
  // Rows may be shorter or longer than the header; cells that look like numbers are right-aligned.
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  void raw_svg(std::string_view svg_element);  // inserted verbatim: pass svg(...) output
  void preformatted(std::string_view text);
  void status_banner(std::string_view text, bool good);  // green (good) or red box
  std::string str() const;

 private:
  std::string title_;
  std::string body_;
};

// ---- helpers -----------------------------------------------------------------------------------

// Escapes & < > " ' for HTML/SVG text and attribute values; control characters other than tab,
// newline and carriage return (not allowed in XML) become '?'.
std::string escape_html(std::string_view text);

// Writes a temporary file, then renames it over `path` (certificate_format.hpp; one implementation
// for certificates and reports).
using certificate::write_file_atomically;

// Shortest form with at most `significant` (clamped to 1..17) significant digits, locale-
// independent: 0.125, 1e-6, 1.5e7, -3; never "-0".  Non-finite values give "NaN", "Inf", "-Inf".
std::string format_number(double v, int significant = 6);

}  // namespace trailercert::report
