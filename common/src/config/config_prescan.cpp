#include "config_prescan.hpp"

#include <cstddef>
#include <string_view>
#include <vector>

#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"

namespace teleop::config_detail {
namespace {

using config_limits::kMaxConfigBytes;
using config_limits::kMaxConfigDepth;

// "---" or "..." at column 0, alone or followed by a space, a tab or a comment.
bool is_marker(std::string_view line, std::string_view marker) {
  if (line.substr(0, 3) != marker) return false;
  return line.size() == 3 || line[3] == ' ' || line[3] == '\t';
}

bool starts_token(char prev) {
  return prev == ' ' || prev == '\t' || prev == '[' || prev == '{' || prev == ',' || prev == ':' || prev == '-' ||
         prev == '?';
}

class Scanner {
 public:
  Scanner(const std::string& source, const std::string& key, const std::string& what)
      : source_(source), key_(key), what_(what) {}

  void line(std::string_view text, int line_no) {
    line_no_ = line_no;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    std::size_t ind = 0;
    while (ind < text.size() && text[ind] == ' ') ++ind;
    const bool blank = ind == text.size();
    if (block_scalar_indent_ >= 0) {  // inside a | or > scalar: its lines are text, not structure
      if (blank || static_cast<int>(ind) > block_scalar_indent_) return;
      block_scalar_indent_ = -1;
    }
    std::size_t from = ind;
    if (quote_ == 0 && flow_ == 0) {
      if (is_marker(text, "---")) {
        start_document();
        from = 3;
      } else if (is_marker(text, "...")) {
        in_document_ = false;
        return;
      } else if (!text.empty() && text[0] == '%' && !in_document_) {
        return;  // a directive (%YAML, %TAG)
      }
    }
    if (quote_ == 0 && flow_ == 0 && from == ind && !blank && text[ind] != '#') indent(static_cast<int>(ind));
    scan(text, from, static_cast<int>(ind));
  }

  void finish(bool allow_empty) const {
    if (!content_ && !allow_empty)
      fail("is empty (only blank lines or comments): a config must be one YAML document, a map of sections "
           "(write {} to take every default)", 0);
  }

 private:
  [[noreturn]] void fail(const std::string& detail, int line) const {
    throw ConfigError(source_, key_, what_ + detail, line);
  }

  void start_document() {
    if (++documents_ > 1)
      fail("holds more than one YAML document (another one starts here); a config must be exactly one", line_no_);
    in_document_ = true;
  }

  void note_content() {
    if (!in_document_) start_document();
    content_ = true;
  }

  void check_depth() const {
    const int depth = static_cast<int>(indents_.size()) + flow_;
    if (depth > kMaxConfigDepth)
      fail("nests deeper than " + std::to_string(kMaxConfigDepth) + " levels (maps, lists and brackets together)",
           line_no_);
  }

  // A block line at `ind`: close deeper levels, open a new one when it is deeper.
  void indent(int ind) {
    while (!indents_.empty() && indents_.back() > ind) indents_.pop_back();
    if (indents_.empty() || indents_.back() < ind) indents_.push_back(ind);
    check_depth();
  }

  void scan(std::string_view text, std::size_t from, int ind) {
    char prev = ' ';
    bool leading_dashes = quote_ == 0 && flow_ == 0;
    char last = 0;  // last significant character outside quotes and comments
    for (std::size_t i = from; i < text.size(); ++i) {
      const char c = text[i];
      if (quote_ != 0) {
        if (quote_ == '"' && c == '\\') {
          ++i;
        } else if (c == quote_) {
          if (quote_ == '\'' && i + 1 < text.size() && text[i + 1] == '\'') ++i;  // '' inside '...'
          else quote_ = 0;
        }
        prev = c;
        continue;
      }
      if (c == ' ' || c == '\t') {
        prev = c;
        continue;
      }
      if (c == '#' && (prev == ' ' || prev == '\t' || i == from)) break;  // comment
      note_content();
      if (leading_dashes && c == '-' && (i + 1 == text.size() || text[i + 1] == ' ')) {
        indent(static_cast<int>(i) + 2);  // "- - x": each entry opens a level
        prev = c;
        continue;
      }
      leading_dashes = false;
      if ((c == '\'' || c == '"') && starts_token(prev)) {
        quote_ = c;
      } else if (c == '[' || c == '{') {
        ++flow_;
        check_depth();
      } else if ((c == ']' || c == '}') && flow_ > 0) {
        --flow_;
      }
      last = c;
      prev = c;
    }
    // "key: |", "- >-": the following, more indented lines are the scalar's text.
    if (quote_ == 0 && flow_ == 0 && last != 0) {
      std::size_t end = text.size();
      const std::size_t hash = text.find(" #");
      if (hash != std::string_view::npos) end = hash;
      while (end > 0 && (text[end - 1] == ' ' || text[end - 1] == '\t')) --end;
      std::size_t j = end;
      while (j > 0 && (text[j - 1] == '+' || text[j - 1] == '-' || (text[j - 1] >= '1' && text[j - 1] <= '9'))) --j;
      if (j > 0 && (text[j - 1] == '|' || text[j - 1] == '>') && (j == 1 || text[j - 2] == ' '))
        block_scalar_indent_ = ind;
    }
  }

  const std::string& source_;
  const std::string& key_;
  const std::string& what_;
  std::vector<int> indents_;
  int flow_ = 0;
  char quote_ = 0;
  int block_scalar_indent_ = -1;
  int documents_ = 0;
  bool in_document_ = false;
  bool content_ = false;
  int line_no_ = 0;
};

}  // namespace

void prescan_yaml_text(const std::string& text, const std::string& source, const std::string& key,
                       const std::string& what, PrescanRules rules) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(source, key,
                      what + "is " + std::to_string(text.size()) + " bytes, more than the " +
                          std::to_string(kMaxConfigBytes) + " bytes (1 MiB) a config may have");
  Scanner scanner(source, key, what);
  std::size_t pos = 0;
  int line_no = 0;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    scanner.line(std::string_view(text).substr(pos, eol - pos), ++line_no);
    pos = eol + 1;
  }
  scanner.finish(rules.allow_empty);
}

}  // namespace teleop::config_detail
