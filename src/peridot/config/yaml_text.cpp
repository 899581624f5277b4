#include "peridot/config/yaml_text.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "peridot/core/error.hpp"

namespace peridot::config {

namespace {

struct Place {
  int line = 1, column = 1;  // 1-based
};

struct Bracket {
  char bracket;
  Place at;
};

// What a scan of the text up to some point found: the first quoted string that runs past the
// end of its line (or is never closed), the first bracket closed by the wrong kind, and the
// brackets still open.
struct Scan {
  struct Quote {
    char quote;
    Place open;
    std::optional<Place> close;  // empty: never closed
  };
  std::optional<Quote> quote;
  struct Mismatch {
    Bracket open;
    char close;
    Place at;
  };
  std::optional<Mismatch> mismatch;
  std::vector<Bracket> open;
};

// A light scan of YAML flow syntax: quoted strings and comments are skipped, a quote or bracket
// counts only at the start of a value. It is a heuristic that names where a quote or bracket
// opened; yaml-cpp decides whether the text is valid.
Scan scan(const std::string& text, std::size_t end) {
  Scan out;
  int line = 1, column = 0;
  char quote = 0, last = '\n';  // last: the last non-blank character outside strings
  Place quote_at;
  bool quote_spans = false, comment = false;
  end = std::min(end, text.size());
  auto close_quote = [&](Place at) {
    if (quote_spans && !out.quote) out.quote = Scan::Quote{quote, quote_at, at};
    quote = 0;
    last = '"';
  };
  for (std::size_t k = 0; k < end; ++k) {
    const char ch = text[k];
    const char prev = k ? text[k - 1] : '\n';
    if (ch == '\n') {
      ++line;
      column = 0;
      comment = false;
      if (quote)
        quote_spans = true;
      else
        last = '\n';
      continue;
    }
    ++column;
    if (comment) continue;
    if (quote == '"') {
      if (ch == '\\' && k + 1 < end && text[k + 1] != '\n') {
        ++k;  // an escaped character
        ++column;
      } else if (ch == '"') {
        close_quote({line, column});
      }
      continue;
    }
    if (quote == '\'') {
      if (ch == '\'' && k + 1 < end && text[k + 1] == '\'') {
        ++k;  // '' is a quote inside the string
        ++column;
      } else if (ch == '\'') {
        close_quote({line, column});
      }
      continue;
    }
    if (ch == ' ' || ch == '\t') continue;
    const bool value_start =
        last == '\n' || last == ':' || last == '-' || last == ',' || last == '[' || last == '{';
    if (ch == '#' && (prev == ' ' || prev == '\t' || prev == '\n')) {
      comment = true;
      continue;
    }
    if ((ch == '"' || ch == '\'') && value_start) {
      quote = ch;
      quote_at = {line, column};
      quote_spans = false;
    } else if ((ch == '[' || ch == '{') && value_start) {
      out.open.push_back({ch, {line, column}});
    } else if ((ch == ']' || ch == '}') && !out.open.empty()) {
      if (out.open.back().bracket != (ch == ']' ? '[' : '{')) {
        out.mismatch = Scan::Mismatch{out.open.back(), ch, {line, column}};
        return out;
      }
      out.open.pop_back();
    }
    last = ch;
  }
  if (quote && !out.quote) out.quote = Scan::Quote{quote, quote_at, std::nullopt};
  return out;
}

// A quote character as the messages show it: '"' or "'".
std::string shown(char quote) {
  return quote == '"' ? "'\"'" : "\"'\"";
}

[[noreturn]] void parse_failure(const YAML::ParserException& e, const std::string& text,
                                const std::string& file) {
  SourceLoc at{file, e.mark.line + 1, e.mark.column + 1, ""};
  const std::string stopped = fmt::format("{} at line {}, column {}", e.msg, at.line, at.column);
  std::string message = fmt::format("malformed YAML: {}", e.msg);
  if (e.mark.pos >= 0) {
    // One past the error: a bracket that closes the wrong kind is the error's own character.
    const Scan s = scan(text, static_cast<std::size_t>(e.mark.pos) + 1);
    if (s.quote) {
      at.line = s.quote->open.line;
      at.column = s.quote->open.column;
      message = s.quote->close ? fmt::format(
                                     "malformed YAML: this {} is closed only at line {}, column "
                                     "{}: a quoted value must end on its own line ({})",
                                     shown(s.quote->quote), s.quote->close->line,
                                     s.quote->close->column, stopped)
                               : fmt::format("malformed YAML: this {} is never closed ({})",
                                             shown(s.quote->quote), stopped);
    } else if (s.mismatch) {
      at.line = s.mismatch->open.at.line;
      at.column = s.mismatch->open.at.column;
      message = fmt::format("malformed YAML: this '{}' is closed by '{}' at line {}, column {}",
                            s.mismatch->open.bracket, s.mismatch->close, s.mismatch->at.line,
                            s.mismatch->at.column);
    } else if ((e.msg == YAML::ErrorMsg::END_OF_SEQ_FLOW ||
                e.msg == YAML::ErrorMsg::END_OF_MAP_FLOW) &&
               !s.open.empty()) {
      at.line = s.open.back().at.line;
      at.column = s.open.back().at.column;
      message = fmt::format("malformed YAML: this '{}' is never closed ({})", s.open.back().bracket,
                            stopped);
    }
  }
  throw InputError(at, message);
}

SourceLoc place_of(const YAML::Node& n, const std::string& file, const std::string& key) {
  SourceLoc loc{file, 0, 0, key};
  const YAML::Mark m = n.Mark();
  if (m.line >= 0) {
    loc.line = m.line + 1;
    loc.column = m.column + 1;
  }
  return loc;
}

// Duplicate keys and quoted strings that run past their line, over the whole tree.
void check_tree(const YAML::Node& n, const std::string& path, const std::string& text,
                const std::string& file) {
  if (n.IsMap()) {
    std::map<std::string, int> seen;  // key -> line
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      const std::string sub = path.empty() ? key : path + "." + key;
      const SourceLoc loc = place_of(it->first, file, sub);
      if (it->first.IsScalar()) {
        const auto [where, fresh] = seen.emplace(key, loc.line);
        if (!fresh)
          throw InputError(loc, fmt::format("the key '{}' is given twice in this map (first at "
                                            "line {}); give each key once",
                                            key, where->second));
      }
      check_tree(it->first, sub, text, file);
      check_tree(it->second, sub, text, file);
    }
    return;
  }
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_tree(n[i], fmt::format("{}[{}]", path, i), text, file);
    return;
  }
  if (!n.IsScalar() || n.Tag() != "!") return;  // only quoted (and block) scalars
  const YAML::Mark m = n.Mark();
  if (m.pos < 0 || static_cast<std::size_t>(m.pos) >= text.size()) return;
  const std::size_t start = static_cast<std::size_t>(m.pos);
  const char q = text[start];
  if (q != '"' && q != '\'') return;
  int line = m.line + 1, column = m.column + 1;
  bool spans = false;
  for (std::size_t k = start + 1; k < text.size(); ++k) {
    const char ch = text[k];
    ++column;
    if (ch == '\n') {
      spans = true;
      ++line;
      column = 0;
    } else if (q == '"' && ch == '\\') {
      ++k;
      ++column;
    } else if (q == '\'' && ch == '\'' && k + 1 < text.size() && text[k + 1] == '\'') {
      ++k;
      ++column;
    } else if (ch == q) {
      if (spans)
        throw InputError(place_of(n, file, path),
                         fmt::format("this {} is closed only at line {}, column {}: a quoted "
                                     "value must end on the line where it starts (is a quote "
                                     "missing?)",
                                     shown(q), line, column));
      return;
    }
  }
  throw InputError(place_of(n, file, path),
                   fmt::format("malformed YAML: this {} is never closed (the string runs to the "
                               "end of the file)",
                               shown(q)));
}

// The documents of a text, from the parser's events: where each starts, and its first node.
// yaml-cpp's LoadAll is not used to find them: on a token that cannot start a node (a deck
// that starts with ',') its parser does not advance, and LoadAll appends the same empty
// document forever (yaml-cpp 0.7, jbeder/yaml-cpp#1040).
class Documents : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start, node;  // node: its first node's
    bool seen = false;       // a node
    bool empty = true;       // nothing, or a null
  };
  std::vector<Document> list;

  void OnDocumentStart(const YAML::Mark& mark) override { list.push_back({mark, mark}); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, true); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark, false);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark, false);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark, bool null) {
    Document& d = list.back();
    if (d.seen) return;
    d = {d.start, mark, true, null};
  }
};

}  // namespace

YAML::Node load_yaml_deck(const std::string& text, const std::string& file_name) {
  Documents docs;
  YAML::Node root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(docs)) {
      const auto& d = docs.list;
      if (d.size() < 2 || d[d.size() - 1].start.pos != d[d.size() - 2].start.pos) continue;
      const YAML::Mark m = d.back().start;
      throw InputError(SourceLoc{file_name, m.line + 1, m.column + 1, ""},
                       fmt::format("malformed YAML: '{}' cannot start a value",
                                   static_cast<std::size_t>(m.pos) < text.size()
                                       ? std::string(1, text[static_cast<std::size_t>(m.pos)])
                                       : std::string("the end of the file")));
    }
    if (!docs.list.empty()) root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    parse_failure(e, text, file_name);
  }
  for (std::size_t d = 1; d < docs.list.size(); ++d) {
    if (docs.list[d].empty) continue;
    const YAML::Mark m = docs.list[d].node;
    SourceLoc loc{file_name, m.line + 1, m.column + 1, ""};
    if (m.pos > 0) {
      // Point at the '---' that starts the document.
      const std::size_t dash = text.rfind("---", static_cast<std::size_t>(m.pos));
      if (dash != std::string::npos && (dash == 0 || text[dash - 1] == '\n')) {
        loc.line = 1 + static_cast<int>(
                           std::count(text.begin(), text.begin() + static_cast<long>(dash), '\n'));
        loc.column = 1;
      }
    }
    throw InputError(loc,
                     "a second YAML document starts here ('---'): a deck is one document, and "
                     "what follows would be ignored");
  }
  if (root.IsDefined()) check_tree(root, "", text, file_name);
  return root;
}

}  // namespace peridot::config
