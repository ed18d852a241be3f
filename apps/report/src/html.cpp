#include "gridfuse/report/html.hpp"

#include <cstdint>
#include <sstream>
#include <string_view>

namespace gridfuse::report {

std::string base64(const std::string& in) {
  static constexpr char kT[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = (static_cast<std::uint8_t>(in[i]) << 16) |
                            (static_cast<std::uint8_t>(in[i + 1]) << 8) |
                            static_cast<std::uint8_t>(in[i + 2]);
    out += {kT[v >> 18], kT[(v >> 12) & 63], kT[(v >> 6) & 63], kT[v & 63]};
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = static_cast<std::uint8_t>(in[i]) << 16;
    out += {kT[v >> 18], kT[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const std::uint32_t v =
        (static_cast<std::uint8_t>(in[i]) << 16) | (static_cast<std::uint8_t>(in[i + 1]) << 8);
    out += {kT[v >> 18], kT[(v >> 12) & 63], kT[(v >> 6) & 63], '='};
  }
  return out;
}

namespace {

// Text as HTML: the characters that could open a tag, an entity or end an attribute escaped.
std::string escape(std::string_view s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Inline Markdown of one line: images → inline SVG / data URI, **bold** → <b>, `code` → <code>;
// everything else is escaped text (an unclosed marker is text too).
std::string inlineMarkdown(const std::string& s, const std::map<std::string, std::string>& svgs,
                           const std::map<std::string, std::string>& pngs) {
  std::string o;
  for (std::size_t i = 0; i < s.size();) {
    if (s.compare(i, 2, "![") == 0) {
      const auto close = s.find("](", i);
      const auto end = close == std::string::npos ? close : s.find(')', close);
      if (end != std::string::npos) {
        const std::string alt = s.substr(i + 2, close - i - 2),
                          src = s.substr(close + 2, end - close - 2);
        if (const auto svg = svgs.find(src); svg != svgs.end()) {
          o += svg->second;
        } else if (const auto png = pngs.find(src); png != pngs.end()) {
          o += "<img alt=\"" + escape(alt) + "\" src=\"data:image/png;base64," +
               base64(png->second) + "\">";
        }
        i = end + 1;
        continue;
      }
    } else if (s.compare(i, 2, "**") == 0) {
      if (const auto end = s.find("**", i + 2); end != std::string::npos) {
        o += "<b>" + escape(std::string_view(s).substr(i + 2, end - i - 2)) + "</b>";
        i = end + 2;
        continue;
      }
    } else if (s[i] == '`') {
      if (const auto end = s.find('`', i + 1); end != std::string::npos) {
        o += "<code>" + escape(std::string_view(s).substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    }
    o += escape(std::string_view(s).substr(i++, 1));
  }
  return o;
}

}  // namespace

std::string markdownToHtml(const std::string& markdown, const std::string& title,
                           const std::map<std::string, std::string>& svgs,
                           const std::map<std::string, std::string>& pngs) {
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << escape(title)
       << "</title><style>body{font-family:sans-serif;max-width:1100px;margin:2em "
          "auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:2px "
          "6px}img{image-rendering:pixelated}</style></head><body>\n";
  std::istringstream lines(markdown);
  std::string line;
  bool in_table = false;
  const auto md = [&](const std::string& s) { return inlineMarkdown(s, svgs, pngs); };
  while (std::getline(lines, line)) {
    if (line.rfind("|---", 0) == 0) continue;
    if (line.rfind("| ", 0) == 0) {
      if (!in_table) html << "<table>";
      in_table = true;
      html << "<tr>";
      std::size_t p = 1;
      while (true) {
        const auto q = line.find(" |", p);
        if (q == std::string::npos) break;
        html << "<td>" << md(line.substr(p + 1, q - p - 1)) << "</td>";
        p = q + 2;
      }
      html << "</tr>\n";
      continue;
    }
    if (in_table) html << "</table>\n";
    in_table = false;
    if (line.rfind("### ", 0) == 0) {
      html << "<h3>" << md(line.substr(4)) << "</h3>\n";
    } else if (line.rfind("## ", 0) == 0) {
      html << "<h2>" << md(line.substr(3)) << "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      html << "<h1>" << md(line.substr(2)) << "</h1>\n";
    } else if (!line.empty()) {
      html << "<p>" << md(line) << "</p>\n";
    }
  }
  if (in_table) html << "</table>\n";
  html << "</body></html>\n";
  return html.str();
}

}  // namespace gridfuse::report
