#pragma once
// The report's content as a small document model (headings, paragraphs, lists, tables, figures),
// rendered once to Markdown and once to self-contained HTML, so both files say the same thing.
// Text is plain: the renderers escape it (Markdown punctuation, HTML entities).
#include <string>
#include <utility>
#include <vector>

namespace uchosma::verifier::report {

struct Cell {
  Cell(std::string t = {}, bool c = false, std::string k = {}) // NOLINT(google-explicit-constructor)
      : text(std::move(t)), code(c), cls(std::move(k)) {}
  std::string text;
  bool code = false;  ///< an identifier (`sta_gain_1`): monospace, never escaped in Markdown
  std::string cls;    ///< HTML class: "ok", "bad", "warn" or empty
};

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<Cell>> rows;
};

struct Figure {
  std::string file;     ///< the .svg beside the report (Markdown links to it)
  std::string svg;      ///< the SVG document (HTML inlines it)
  std::string caption;
};

struct Block {
  enum class Kind { heading, paragraph, list, table, figure };
  Kind kind = Kind::paragraph;
  int level = 2;                   ///< heading level
  std::string text;                ///< heading / paragraph
  std::string cls;                 ///< paragraph / list class ("verdict-…", "warn", "note")
  std::vector<std::string> items;  ///< list
  Table table;
  Figure figure;
};

class Document {
 public:
  void heading(int level, std::string text);
  void paragraph(std::string text, std::string cls = {});
  void list(std::vector<std::string> items, std::string cls = {});
  void table(Table t);
  void figure(Figure f);

  std::string markdown() const;
  /// A complete HTML5 page: inline CSS, inline SVG, no script, no external resource.
  std::string html(const std::string& title) const;

  int figures() const;

 private:
  std::vector<Block> blocks_;
};

std::string escape_html(const std::string& text);
std::string escape_markdown(const std::string& text);

}  // namespace uchosma::verifier::report
