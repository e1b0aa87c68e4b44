#include "report_document.hpp"

#include <cctype>
#include <string_view>

#include "uchosma/report/gnuplot.hpp"

namespace uchosma::verifier::report {

void Document::heading(int level, std::string text) {
  Block b;
  b.kind = Block::Kind::heading;
  b.level = level;
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
}

void Document::paragraph(std::string text, std::string cls) {
  Block b;
  b.kind = Block::Kind::paragraph;
  b.text = std::move(text);
  b.cls = std::move(cls);
  blocks_.push_back(std::move(b));
}

void Document::list(std::vector<std::string> items, std::string cls) {
  if (items.empty()) return;
  Block b;
  b.kind = Block::Kind::list;
  b.items = std::move(items);
  b.cls = std::move(cls);
  blocks_.push_back(std::move(b));
}

void Document::table(Table t) {
  Block b;
  b.kind = Block::Kind::table;
  b.table = std::move(t);
  blocks_.push_back(std::move(b));
}

void Document::figure(Figure f) {
  Block b;
  b.kind = Block::Kind::figure;
  b.figure = std::move(f);
  blocks_.push_back(std::move(b));
}

int Document::figures() const {
  int n = 0;
  for (const auto& b : blocks_) n += b.kind == Block::Kind::figure ? 1 : 0;
  return n;
}

std::string escape_html(const std::string& text) {
  std::string s;
  s.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': s += "&amp;"; break;
      case '<': s += "&lt;"; break;
      case '>': s += "&gt;"; break;
      case '"': s += "&quot;"; break;
      case '\'': s += "&#39;"; break;
      default: s += c;
    }
  }
  return s;
}

std::string escape_markdown(const std::string& text) {
  // Backslash-escape what Markdown would interpret: inline markup anywhere, `_` only at a word
  // boundary (GFM ignores intraword underscores, so sta_gain_1 stays readable), block markers only
  // at the start.
  static constexpr std::string_view always = "\\`*[]<|";
  auto alnum = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
  std::string s;
  s.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      s += ' ';
      continue;
    }
    bool esc = always.find(c) != std::string_view::npos;
    if (c == '_') esc = i == 0 || i + 1 == text.size() || !alnum(text[i - 1]) || !alnum(text[i + 1]);
    if (i == 0 && (c == '#' || c == '>' || c == '-' || c == '+')) esc = true;
    if (esc) s += '\\';
    s += c;
  }
  return s;
}

namespace {

// s += a + b + … without temporaries (GCC 12 -O3 raises false -Wrestrict on chained operator+).
template <typename... Parts>
void append(std::string& s, const Parts&... parts) {
  (s.append(std::string_view(parts)), ...);
}

std::string md_cell(const Cell& c) {
  if (!c.code) return escape_markdown(c.text);
  std::string s;
  append(s, "`", c.text, "`");
  return s;
}

std::string md_table(const Table& t) {
  std::string s = "|";
  for (const auto& h : t.header) append(s, " ", escape_markdown(h), " |");
  s += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& row : t.rows) {
    s += "|";
    for (const auto& c : row) append(s, " ", md_cell(c), " |");
    s += "\n";
  }
  return s;
}

std::string html_cell(const Cell& c, const char* tag) {
  std::string s;
  append(s, "<", tag);
  if (!c.cls.empty()) append(s, " class=\"", escape_html(c.cls), "\"");
  s += ">";
  if (c.code) append(s, "<code>", escape_html(c.text), "</code>");
  else s += escape_html(c.text);
  append(s, "</", tag, ">");
  return s;
}

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; max-width: 1100px; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; } h3 { margin-top: 1.2em; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.ok { color: #11632b; font-weight: bold; } td.bad { color: #b00020; font-weight: bold; }
td.warn, p.warn, ul.warn { color: #8a5a00; }
p.note { color: #555; font-size: 0.92em; }
p.verdict { font-size: 1.3em; font-weight: bold; padding: 0.4em 0.7em; border-radius: 4px; display: inline-block; }
p.verdict-verified { background: #d9f2df; color: #11632b; }
p.verdict-violated { background: #fbe0e4; color: #b00020; }
p.verdict-inconclusive { background: #fff1cc; color: #8a5a00; }
figure { margin: 1em 0; } figure svg { width: 100%; max-width: 980px; height: auto; display: block; }
figcaption { font-size: 0.92em; color: #444; margin-top: 0.3em; }
code { font-family: monospace; background: #f4f4f4; padding: 0 0.2em; }
)css";

}  // namespace

std::string Document::markdown() const {
  std::string s;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case Block::Kind::heading:
        append(s, std::string(static_cast<std::size_t>(b.level), '#'), " ", escape_markdown(b.text), "\n\n");
        break;
      case Block::Kind::paragraph:
        if (b.cls.rfind("verdict", 0) == 0) append(s, "**", escape_markdown(b.text), "**\n\n");
        else append(s, escape_markdown(b.text), "\n\n");
        break;
      case Block::Kind::list:
        for (const auto& it : b.items) append(s, "- ", escape_markdown(it), "\n");
        s += "\n";
        break;
      case Block::Kind::table:
        append(s, md_table(b.table), "\n");
        break;
      case Block::Kind::figure:
        append(s, "![", escape_markdown(b.figure.caption), "](", b.figure.file, ")\n\n");
        append(s, "*", escape_markdown(b.figure.caption), "*\n\n");
        break;
    }
  }
  return s;
}

std::string Document::html(const std::string& title) const {
  std::string s;
  append(s, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", escape_html(title),
         "</title>\n<style>", kStyle, "</style>\n</head>\n<body>\n");
  int fig = 0;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case Block::Kind::heading: {
        std::string h = std::to_string(b.level);
        h.insert(h.begin(), 'h');
        append(s, "<", h, ">", escape_html(b.text), "</", h, ">\n");
        break;
      }
      case Block::Kind::paragraph:
        if (b.cls.rfind("verdict", 0) == 0) {
          append(s, "<p class=\"verdict ", escape_html(b.cls), "\">", escape_html(b.text), "</p>\n");
        } else {
          if (b.cls.empty()) s += "<p>";
          else append(s, "<p class=\"", escape_html(b.cls), "\">");
          append(s, escape_html(b.text), "</p>\n");
        }
        break;
      case Block::Kind::list:
        if (b.cls.empty()) s += "<ul>\n";
        else append(s, "<ul class=\"", escape_html(b.cls), "\">\n");
        for (const auto& it : b.items) append(s, "<li>", escape_html(it), "</li>\n");
        s += "</ul>\n";
        break;
      case Block::Kind::table:
        s += "<table>\n<tr>";
        for (const auto& h : b.table.header) s += html_cell(Cell{h}, "th");
        s += "</tr>\n";
        for (const auto& row : b.table.rows) {
          s += "<tr>";
          for (const auto& c : row) s += html_cell(c, "td");
          s += "</tr>\n";
        }
        s += "</table>\n";
        break;
      case Block::Kind::figure: {
        ++fig;
        std::string prefix = std::to_string(fig);
        prefix.insert(prefix.begin(), 'f');
        prefix.push_back('_');
        append(s, "<figure id=\"figure-", std::to_string(fig), "\">\n", svg_for_inline(b.figure.svg, prefix),
               "\n<figcaption>",
               escape_html(b.figure.caption), "</figcaption>\n</figure>\n");
        break;
      }
    }
  }
  s += "</body>\n</html>\n";
  return s;
}

}  // namespace uchosma::verifier::report
