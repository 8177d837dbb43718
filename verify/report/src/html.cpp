// The HTML document, escaping and number formatting.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "trailercert/report.hpp"

namespace trailercert::report {

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: {
        const auto u = static_cast<unsigned char>(c);
        out += (u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f ? '?' : c;
      }
    }
  }
  return out;
}

std::string format_number(double v, int significant) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  if (v == 0.0) return "0";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general,
                                 std::clamp(significant, 1, 17));
  std::string s(buf, res.ptr);
  // Compact exponent: "1e-06" -> "1e-6", "1.5e+07" -> "1.5e7".
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::string mant = s.substr(0, e), expo = s.substr(e + 1);
    const bool neg = !expo.empty() && expo[0] == '-';
    if (!expo.empty() && (expo[0] == '-' || expo[0] == '+')) expo.erase(0, 1);
    expo.erase(0, std::min(expo.find_first_not_of('0'), expo.size() - 1));
    s = mant + "e" + (neg ? "-" : "") + expo;
  }
  return s;
}

HtmlDocument::HtmlDocument(std::string title) : title_(std::move(title)) {}

void HtmlDocument::heading(std::string_view text, int level) {
  const std::string h = "h" + std::to_string(std::clamp(level, 1, 6));
  body_ += "<" + h + ">" + escape_html(text) + "</" + h + ">\n";
}

void HtmlDocument::paragraph(std::string_view text) {
  body_ += "<p>" + escape_html(text) + "</p>\n";
}

void HtmlDocument::table(const std::vector<std::string>& header,
                         const std::vector<std::vector<std::string>>& rows) {
  auto is_number = [](const std::string& s) {
    double v = 0.0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
  };
  body_ += "<table>\n";
  if (!header.empty()) {
    body_ += "<thead><tr>";
    for (const auto& h : header) body_ += "<th>" + escape_html(h) + "</th>";
    body_ += "</tr></thead>\n";
  }
  body_ += "<tbody>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (const auto& cell : row)
      body_ += (is_number(cell) ? "<td class=\"num\">" : "<td>") + escape_html(cell) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table>\n";
}

void HtmlDocument::raw_svg(std::string_view svg_element) {
  body_ += "<figure>\n" + std::string(svg_element) + "</figure>\n";
}

void HtmlDocument::preformatted(std::string_view text) {
  body_ += "<pre>" + escape_html(text) + "</pre>\n";
}

void HtmlDocument::status_banner(std::string_view text, bool good) {
  body_ += std::string("<div class=\"banner ") + (good ? "good" : "bad") + "\">" +
           escape_html(text) + "</div>\n";
}

std::string HtmlDocument::str() const {
  static constexpr const char* kStyle =
      "body{font-family:system-ui,sans-serif;max-width:1000px;margin:1.5em auto;padding:0 1em;"
      "color:#222;line-height:1.4}\n"
      "h1{font-size:1.6em}h2{margin-top:1.6em;border-bottom:1px solid #ddd}\n"
      "table{border-collapse:collapse;margin:.6em 0}th,td{border:1px solid #ccc;padding:.2em .6em;"
      "text-align:left}th{background:#f2f2f2}td.num{text-align:right;"
      "font-variant-numeric:tabular-nums}\n"
      "pre{background:#f6f6f6;padding:.6em;overflow-x:auto}\n"
      "figure{margin:.8em 0}figure svg{max-width:100%;height:auto}\n"
      ".banner{padding:.6em 1em;border-radius:4px;font-weight:bold;margin:1em 0}\n"
      ".good{background:#e3f4e1;border:1px solid #4a9a3f;color:#1d5a16}\n"
      ".bad{background:#fbe3e3;border:1px solid #c0392b;color:#7d1a10}\n";
  const std::string t = escape_html(title_);
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         t + "</title>\n<style>\n" + kStyle + "</style>\n</head>\n<body>\n<h1>" + t + "</h1>\n" +
         body_ + "</body>\n</html>\n";
}


}  // namespace trailercert::report
