// The docs side of hf_param_check (ROS-free): the rows a node's declarations give (Declarations::markdownRows)
// must be the rows of that node in the package document's `| node | parameter | type | default | meaning |`
// table (docs/hf_<pkg>.md, collected into docs/interfaces.md by docs/tools/merge_param_tables.py). The
// packages' gtests call docsTableDiff; `NODE --print-params` prints the rows, `NODE --write-docs FILE` rewrites
// them in FILE (then run docs/tools/merge_param_tables.py).
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hf_param_check {

// The rows of `node` in every parameter table of a markdown text (in order).
inline std::vector<std::string> docsRows(const std::string& markdown, const std::string& node) {
  std::vector<std::string> rows;
  std::istringstream in(markdown);
  std::string line;
  const std::string start = "| " + node + " |";
  while (std::getline(in, line))
    if (line.rfind(start, 0) == 0) rows.push_back(line);
  return rows;
}

// "" when `markdown` documents exactly `expected` for `node` (same rows, same order); else the first
// difference and how to regenerate.
inline std::string docsTableDiff(const std::string& markdown, const std::string& node,
                                 const std::vector<std::string>& expected) {
  const std::vector<std::string> got = docsRows(markdown, node);
  const std::string how = " (regenerate: `rosrun <pkg> " + node + " --write-docs docs/<pkg>.md`, then "
                          "`python3 docs/tools/merge_param_tables.py`)";
  for (std::size_t i = 0; i < std::max(got.size(), expected.size()); ++i) {
    if (i >= got.size()) return "docs lack row: " + expected[i] + how;
    if (i >= expected.size()) return "docs have an undeclared row: " + got[i] + how;
    if (got[i] != expected[i]) return "docs row\n  " + got[i] + "\ndeclarations give\n  " + expected[i] + how;
  }
  return "";
}

// `markdown` with the rows of `node` replaced by `rows` (at the place of its first row); "" when the text has
// no row of `node` yet (add one by hand where the table should be).
inline std::string rewriteDocsRows(const std::string& markdown, const std::string& node,
                                   const std::vector<std::string>& rows) {
  std::istringstream in(markdown);
  std::string line, out;
  const std::string start = "| " + node + " |";
  bool placed = false;
  while (std::getline(in, line)) {
    if (line.rfind(start, 0) != 0) {
      out += line + "\n";
      continue;
    }
    if (!placed)
      for (const auto& r : rows) out += r + "\n";
    placed = true;
  }
  if (!placed) return "";
  if (!markdown.empty() && markdown.back() != '\n') out.pop_back();
  return out;
}

// The whole file, or "" when it cannot be read.
inline std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace hf_param_check
