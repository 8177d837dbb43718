// SVG line plots and range bars.  See trailercert/report.hpp for the contract.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "trailercert/report.hpp"

namespace trailercert::report {
namespace {

constexpr std::array<const char*, 8> kPalette = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                 "#9467bd", "#8c564b", "#e377c2", "#17becf"};

// A pixel coordinate rounded to 0.1 px: "12.3", "12" (no ".0"), never "-0".
std::string px(double v) {
  v = std::round(std::clamp(v, -1e6, 1e6) * 10.0) / 10.0;
  if (v == 0.0) return "0";
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 1);
  std::string s(buf, res.ptr);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

double text_width(std::string_view s, double char_px) {
  return static_cast<double>(s.size()) * char_px;
}

struct Tick {
  double value;       // in axis units (log10 y on a log axis)
  std::string label;  // empty: grid line only
};

// An axis maps [lo, hi] (axis units) linearly onto [p0, p1] (pixels).
struct Axis {
  double lo = 0.0, hi = 1.0, p0 = 0.0, p1 = 1.0;
  std::vector<Tick> ticks;
  double map(double v) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

// Widens a degenerate (empty, constant or relatively tiny) range so nothing divides by zero.
void widen(double& lo, double& hi) {
  if (!(lo <= hi)) {
    lo = 0.0;
    hi = 1.0;
    return;
  }
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (!std::isfinite(hi - lo) || hi - lo <= 1e-12 * scale || hi - lo < 1e-300) {
    const double mid = 0.5 * lo + 0.5 * hi;
    const double half = mid == 0.0 || !std::isfinite(mid) ? 0.5 : 0.05 * std::abs(mid);
    lo = std::isfinite(mid) ? mid - half : -0.5;
    hi = std::isfinite(mid) ? mid + half : 0.5;
  }
}

// Ticks at multiples of 1, 2 or 5 times a power of ten, about `target` of them.
void linear_ticks(Axis& a, double target) {
  const double raw = (a.hi - a.lo) / std::max(target, 2.0);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r <= 1.0 ? 1.0 : r <= 2.0 ? 2.0 : r <= 5.0 ? 5.0 : 10.0) * mag;
  for (double k = std::ceil(a.lo / step); k * step <= a.hi + 1e-9 * step && a.ticks.size() < 100;
       k += 1.0)
    a.ticks.push_back({k * step, format_number(k * step, 6)});
}

// One tick per decade of [lo, hi] (integers, in log10 units); labels thinned to about `target`.
void decade_ticks(Axis& a, double target) {
  const auto first = static_cast<long>(a.lo), last = static_cast<long>(a.hi);
  const long every = std::max(
      1L, static_cast<long>(std::ceil(static_cast<double>(last - first) / std::max(target, 2.0))));
  for (long k = first; k <= last; ++k) {
    std::string label;
    if ((k - first) % every == 0)
      label = k >= -3 && k <= 3 ? format_number(std::pow(10.0, static_cast<double>(k)))
                                : "1e" + std::to_string(k);
    a.ticks.push_back({static_cast<double>(k), std::move(label)});
  }
}

// Writes one run of consecutive drawable points, decimated as documented in the header.
void emit_run(std::string& out, const std::vector<std::pair<double, double>>& run) {
  std::vector<std::pair<double, double>> kept;
  if (run.size() > kMaxRunPoints) {
    const std::size_t buckets = kMaxRunPoints / 2, n = run.size();
    const std::size_t len = (n + buckets - 1) / buckets;
    for (std::size_t s = 0; s < n; s += len) {
      const std::size_t e = std::min(s + len, n);
      std::size_t imin = s, imax = s;
      for (std::size_t i = s; i < e; ++i) {
        if (run[i].second < run[imin].second) imin = i;
        if (run[i].second > run[imax].second) imax = i;
      }
      std::array<std::size_t, 3> idx = {s, imin, imax};
      std::sort(idx.begin(), idx.end());
      for (std::size_t j = 0; j < 3; ++j)
        if (j == 0 || idx[j] != idx[j - 1]) kept.push_back(run[idx[j]]);
    }
    if (kept.back() != run.back()) kept.push_back(run.back());
  } else {
    kept = run;
  }
  std::string pts, prev;
  std::size_t count = 0;
  for (const auto& [x, y] : kept) {
    std::string p = px(x) + "," + px(y);
    if (p == prev) continue;
    if (count++ > 0) pts += ' ';
    pts += p;
    prev = std::move(p);
  }
  if (count == 1) {
    const auto comma = prev.find(',');
    out += "<circle cx=\"" + prev.substr(0, comma) + "\" cy=\"" + prev.substr(comma + 1) +
           "\" r=\"1.5\" stroke=\"none\" fill=\"currentColor\"/>";
  } else if (count > 1) {
    out += "<polyline points=\"" + pts + "\"/>";
  }
}

std::string text(double x, double y, std::string_view s, std::string_view attrs = {}) {
  std::string out = "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\"";
  if (!attrs.empty()) out += " " + std::string(attrs);
  return out + ">" + escape_html(s) + "</text>";
}

std::string svg_open(int w, int h) {
  const std::string ws = std::to_string(w), hs = std::to_string(h);
  return "<svg width=\"" + ws + "\" height=\"" + hs + "\" viewBox=\"0 0 " + ws + " " + hs +
         "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"" + ws + "\" height=\"" +
         hs + "\" fill=\"#fff\"/>\n";
}

}  // namespace

std::string svg(const LinePlot& plot) {
  const int w = std::max(plot.width, 120), h = std::max(plot.height, 100);
  const bool log_y = plot.log_y;
  auto drawable = [log_y](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
  };
  auto ty = [log_y](double y) { return log_y ? std::log10(y) : y; };

  // Data ranges over drawable points and markers.
  constexpr double inf = std::numeric_limits<double>::infinity();
  double xlo = inf, xhi = -inf, ylo = inf, yhi = -inf;
  std::size_t skipped = 0, drawn = 0;
  auto extend = [&](double x, double y) {
    if (!drawable(x, y)) {
      if (log_y && std::isfinite(x) && std::isfinite(y)) ++skipped;
      return;
    }
    ++drawn;
    xlo = std::min(xlo, x), xhi = std::max(xhi, x);
    ylo = std::min(ylo, ty(y)), yhi = std::max(yhi, ty(y));
  };
  for (const Series& s : plot.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) extend(s.x[i], s.y[i]);
  for (const Marker& m : plot.markers) extend(m.x, m.y);

  // Legend layout (rows below the x label), then the plot area.
  struct Entry {
    std::size_t series;
    double x;
    int row;
  };
  std::vector<Entry> legend;
  const double left = 66.0, right = 16.0, top = plot.title.empty() ? 12.0 : 30.0;
  double lx = left;
  int rows = 0;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    if (plot.series[i].label.empty()) continue;
    const double ew = 30.0 + text_width(plot.series[i].label, 6.5) + 16.0;
    if (rows == 0) rows = 1;
    if (lx > left && lx + ew > w - right) {
      lx = left;
      ++rows;
    }
    legend.push_back({i, lx, rows - 1});
    lx += ew;
  }
  const double bottom = 40.0 + 18.0 * rows;
  Axis ax{.lo = xlo, .hi = xhi, .p0 = left, .p1 = std::max(w - right, left + 10.0), .ticks = {}};
  Axis ay{.lo = ylo, .hi = yhi, .p0 = std::max(h - bottom, top + 10.0), .p1 = top, .ticks = {}};
  const double pw = ax.p1 - ax.p0, ph = ay.p0 - ay.p1;

  widen(ax.lo, ax.hi);
  if (log_y) {
    if (!(ylo <= yhi)) ay.lo = 0.0, ay.hi = 1.0;
    ay.lo = std::floor(std::max(ay.lo, -320.0)), ay.hi = std::ceil(std::min(ay.hi, 310.0));
    if (ay.hi <= ay.lo) ay.hi = ay.lo + 1.0;
  } else {
    widen(ay.lo, ay.hi);
  }
  auto pad = [](Axis& a) {
    const double d = 0.03 * (a.hi - a.lo);
    a.lo -= d, a.hi += d;
  };
  pad(ax);
  if (!log_y) pad(ay);
  if (plot.equal_aspect && !log_y) {
    // Same pixels per unit on both axes: grow the range of the axis that would be stretched.
    const double s = std::min(pw / (ax.hi - ax.lo), ph / (ay.hi - ay.lo));
    const double cx = 0.5 * (ax.lo + ax.hi), cy = 0.5 * (ay.lo + ay.hi);
    ax.lo = cx - 0.5 * pw / s, ax.hi = cx + 0.5 * pw / s;
    ay.lo = cy - 0.5 * ph / s, ay.hi = cy + 0.5 * ph / s;
  }
  linear_ticks(ax, pw / 90.0);
  if (log_y)
    decade_ticks(ay, ph / 28.0);
  else
    linear_ticks(ay, ph / 50.0);

  std::string out = svg_open(w, h);
  if (!plot.title.empty())
    out += text(w / 2.0, 19.0, plot.title,
                "text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\"") +
           "\n";
  // Grid, frame and tick labels.
  std::string grid;
  for (const Tick& t : ax.ticks)
    grid += "M" + px(ax.map(t.value)) + " " + px(ay.p1) + "V" + px(ay.p0);
  for (const Tick& t : ay.ticks)
    grid += "M" + px(ax.p0) + " " + px(ay.map(t.value)) + "H" + px(ax.p1);
  if (!grid.empty()) out += "<path d=\"" + grid + "\" stroke=\"#e4e4e4\" fill=\"none\"/>\n";
  out += "<rect x=\"" + px(ax.p0) + "\" y=\"" + px(ay.p1) + "\" width=\"" + px(pw) +
         "\" height=\"" + px(ph) + "\" fill=\"none\" stroke=\"#888\"/>\n<g text-anchor=\"middle\">";
  for (const Tick& t : ax.ticks) out += text(ax.map(t.value), ay.p0 + 14.0, t.label);
  out += "</g>\n<g text-anchor=\"end\">";
  for (const Tick& t : ay.ticks)
    if (!t.label.empty()) out += text(ax.p0 - 5.0, ay.map(t.value) + 4.0, t.label);
  out += "</g>\n";
  if (!plot.x_label.empty())
    out += text(ax.p0 + pw / 2.0, ay.p0 + 30.0, plot.x_label,
                "text-anchor=\"middle\" font-size=\"12\"") +
           "\n";
  if (!plot.y_label.empty()) {
    const double yl = ay.p1 + ph / 2.0;
    out += text(14.0, yl, plot.y_label,
                "text-anchor=\"middle\" font-size=\"12\" transform=\"rotate(-90 14 " + px(yl) +
                    ")\"") +
           "\n";
  }

  // Series: one group per series, one polyline per run between non-drawable points.
  auto color_of = [&](std::size_t i) {
    const Series& s = plot.series[i];
    return s.color.empty() ? std::string(kPalette[i % kPalette.size()]) : escape_html(s.color);
  };
  auto stroke_attrs = [&](std::size_t i) {
    return "fill=\"none\" stroke=\"" + color_of(i) + "\" color=\"" + color_of(i) +
           "\" stroke-width=\"1.5\"" + (plot.series[i].dashed ? " stroke-dasharray=\"6 3\"" : "");
  };
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const Series& s = plot.series[i];
    out += "<g " + stroke_attrs(i) + " stroke-linejoin=\"round\">";
    std::vector<std::pair<double, double>> run;
    for (std::size_t j = 0; j <= std::min(s.x.size(), s.y.size()); ++j) {
      if (j < std::min(s.x.size(), s.y.size()) && drawable(s.x[j], s.y[j])) {
        run.emplace_back(ax.map(s.x[j]), ay.map(ty(s.y[j])));
      } else if (!run.empty()) {
        emit_run(out, run);
        run.clear();
      }
    }
    out += "</g>\n";
  }
  for (const Marker& m : plot.markers) {
    if (!drawable(m.x, m.y)) continue;
    const double mx = ax.map(m.x), my = ay.map(ty(m.y));
    out += "<circle cx=\"" + px(mx) + "\" cy=\"" + px(my) + "\" r=\"3.5\" fill=\"#000\"/>";
    if (!m.label.empty()) out += text(mx + 6.0, my - 6.0, m.label);
    out += "\n";
  }
  for (const Entry& e : legend) {
    const double y = ay.p0 + 50.0 + 18.0 * e.row;
    out += "<line x1=\"" + px(e.x) + "\" y1=\"" + px(y - 4.0) + "\" x2=\"" + px(e.x + 24.0) +
           "\" y2=\"" + px(y - 4.0) + "\" " + stroke_attrs(e.series) + "/>" +
           text(e.x + 30.0, y, plot.series[e.series].label, "font-size=\"12\"") + "\n";
  }
  std::string note;
  if (drawn == 0) note = "no data to draw";
  if (skipped > 0)
    note += (note.empty() ? "" : "; ") + std::to_string(skipped) +
            (skipped == 1 ? " value <= 0 skipped (log axis)" : " values <= 0 skipped (log axis)");
  if (!note.empty())
    out += text(ax.p1 - 6.0, ay.p1 + 14.0, note,
                "text-anchor=\"end\" fill=\"#a00\" font-style=\"italic\"") +
           "\n";
  return out + "</svg>\n";
}

std::string svg(const RangePlot& plot) {
  const int w = std::max(plot.width, 200);
  const double row_h = 22.0, top = plot.title.empty() ? 8.0 : 30.0;
  std::size_t longest = 0;
  bool any_mark = false;
  for (const RangeBar& b : plot.bars)
    longest = std::max(longest, b.label.size()), any_mark |= b.mark.has_value();
  const double label_w = std::clamp(7.0 * static_cast<double>(longest) + 14.0, 60.0, w / 3.0);
  const double x0 = label_w, x1 = std::max(w - 240.0, x0 + 60.0), xm = 0.5 * (x0 + x1);
  const double bars_end = top + row_h * static_cast<double>(plot.bars.size());
  const int h = static_cast<int>(bars_end + (plot.x_label.empty() ? 46.0 : 64.0));

  auto num = [](double v) {
    return std::isfinite(v) ? escape_html(format_number(v, 4))
           : std::isnan(v)  ? "?"
           : v > 0          ? "+&#8734;"
                            : "-&#8734;";
  };
  std::string out = svg_open(w, h);
  if (!plot.title.empty())
    out += text(w / 2.0, 19.0, plot.title,
                "text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\"") +
           "\n";
  for (std::size_t i = 0; i < plot.bars.size(); ++i) {
    const RangeBar& b = plot.bars[i];
    const double cy = top + row_h * static_cast<double>(i) + row_h / 2.0;
    // The row's own axis: -M..M, M the largest finite |value| of the row.  Why not one shared
    // axis: LDI entries differ by orders of magnitude and small ranges would vanish; this way
    // every bar is readable, sign and zero crossing stay visible, and the numbers give the scale.
    double m = 0.0;
    for (double v : {b.lo, b.hi, b.mark.value_or(0.0)})
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
    if (m == 0.0) m = 1.0;
    auto map = [&](double v) { return v >= m ? x1 : v <= -m ? x0 : xm + 0.5 * (x1 - x0) * v / m; };
    out += text(x0 - 8.0, cy + 4.0, b.label, "text-anchor=\"end\" font-family=\"monospace\"");
    out += "<path d=\"M" + px(x0) + " " + px(cy) + "H" + px(x1) + "M" + px(xm) + " " +
           px(cy - 7.0) + "V" + px(cy + 7.0) + "\" stroke=\"#aaa\"/>";
    if (!std::isnan(b.lo) && !std::isnan(b.hi)) {
      const double a = map(std::min(b.lo, b.hi)), c = map(std::max(b.lo, b.hi));
      const double bw = std::max(c - a, 2.0), bx = std::min(a, x1 - 2.0);
      out += "<rect x=\"" + px(bx) + "\" y=\"" + px(cy - 5.0) + "\" width=\"" + px(bw) +
             "\" height=\"10\" fill=\"#4c78a8\" fill-opacity=\"0.75\"/>";
    }
    std::string numbers = "[" + num(b.lo) + ", " + num(b.hi) + "]";
    if (b.mark && std::isfinite(*b.mark)) {
      const double mx = map(*b.mark);
      out += "<path d=\"M" + px(mx) + " " + px(cy - 8.0) + "V" + px(cy + 8.0) +
             "\" stroke=\"#d62728\" stroke-width=\"2\"/>";
    }
    if (b.mark) numbers += "  " + escape_html(plot.mark_label) + " " + num(*b.mark);
    // `numbers` is already escaped (it may hold the &#8734; entity).
    out += "<text x=\"" + px(x1 + 10.0) + "\" y=\"" + px(cy + 4.0) + "\">" + numbers + "</text>\n";
  }
  // Legend and caption.
  const double ly = bars_end + 18.0;
  out += "<rect x=\"" + px(x0) + "\" y=\"" + px(ly - 9.0) +
         "\" width=\"20\" height=\"10\" fill=\"#4c78a8\" fill-opacity=\"0.75\"/>";
  out += text(x0 + 26.0, ly, "proved range");
  if (any_mark)
    out += "<path d=\"M" + px(x0 + 130.0) + " " + px(ly - 11.0) + "V" + px(ly + 3.0) +
           "\" stroke=\"#d62728\" stroke-width=\"2\"/>" + text(x0 + 137.0, ly, plot.mark_label);
  out += "\n" +
         text(x0, ly + 17.0,
              "each row on its own axis -M..M, M = the row's largest |value|; centre tick = 0",
              "fill=\"#555\"") +
         "\n";
  if (!plot.x_label.empty())
    out += text(xm, ly + 36.0, plot.x_label, "text-anchor=\"middle\" font-size=\"12\"") + "\n";
  return out + "</svg>\n";
}

std::string standalone_svg(std::string_view svg_element) {
  std::string s(svg_element);
  if (s.rfind("<svg", 0) == 0 && s.find("xmlns") == std::string::npos)
    s.insert(4, " xmlns=\"http://www.w3.org/2000/svg\"");
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + s;
}

}  // namespace trailercert::report
