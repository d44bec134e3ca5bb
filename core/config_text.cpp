#include "core/config_text.hpp"

#include <cctype>
#include <cstdint>
#include <string_view>

#include <trailswarm/config.hpp>

namespace trailswarm {
namespace {

constexpr int kMaxDepth = 16;  // deeper nesting is never a configuration; bounds the recursion

[[noreturn]] void malformed(const char* format, int line, const std::string& what) {
  throw ConfigError(std::string("config: malformed ") + format + ", line " + std::to_string(line) +
                    ": " + what);
}

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// The character a one-letter backslash escape stands for (JSON's set, which YAML's double-quoted
// scalars share), or '\0' for none.
char escaped(char e) {
  switch (e) {
    case '"':
      return '"';
    case '\\':
      return '\\';
    case '/':
      return '/';
    case 'b':
      return '\b';
    case 'f':
      return '\f';
    case 'n':
      return '\n';
    case 'r':
      return '\r';
    case 't':
      return '\t';
    default:
      return '\0';
  }
}

// ---------------------------------------------------------------------------------------------
// YAML subset. Lines are read once into (number, indent, content); blocks are parsed by indent.

struct YamlLine {
  int number;
  int indent;
  std::string_view content;  // without indentation and trailing blanks
};

bool is_list_item(std::string_view content) {
  return content[0] == '-' && (content.size() == 1 || is_space(content[1]));
}

// Removes a trailing " # comment" from a plain value.
std::string_view strip_comment(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] == '#' && (i == 0 || is_space(s[i - 1]))) return trim(s.substr(0, i));
  return s;
}

// Lines that carry content: not blank, not a comment, not a directive or document marker.
std::vector<YamlLine> content_lines(const std::string& text) {
  std::vector<YamlLine> lines;
  std::string_view rest(text);
  bool in_document = false;
  for (int number = 1; !rest.empty() || number == 1; ++number) {
    const auto end = rest.find('\n');
    std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    for (char c : line)
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
        malformed("yaml", number, "control character in the text");
    const auto indent = line.find_first_not_of(' ');
    if (indent == std::string_view::npos) continue;
    if (line[indent] == '\t') malformed("yaml", number, "tab in the indentation (use spaces)");
    const std::string_view content = trim(line.substr(indent));
    if (content.empty() || content[0] == '#') continue;
    const bool marker = indent == 0 && (line.substr(0, 3) == "---" || line.substr(0, 3) == "...") &&
                        (line.size() == 3 || is_space(line[3]));
    if (marker && in_document && line[0] == '-' && !lines.empty())
      malformed("yaml", number, "a second document ('---'); a configuration is one document");
    if (marker && !strip_comment(trim(line.substr(3))).empty())
      malformed("yaml", number, "content after a document marker");
    if (marker) {
      in_document = true;
      continue;
    }
    if (indent == 0 && line[0] == '%') {  // a directive such as OpenCV's %YAML:1.0
      if (!lines.empty() || in_document)
        malformed("yaml", number, "a directive ('%') after the document started");
      continue;
    }
    in_document = true;
    lines.push_back({number, static_cast<int>(indent), content});
  }
  return lines;
}

// A quoted scalar starting at s[0]; returns the text after the closing quote.
std::string_view read_quoted(std::string_view s, int line, TextNode& node) {
  const char quote = s[0];
  node.quoted = true;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const char c = s[i];
    if (quote == '\'' && c == '\'') {
      if (i + 1 < s.size() && s[i + 1] == '\'') {  // '' is an escaped quote
        node.text += '\'';
        ++i;
        continue;
      }
      return s.substr(i + 1);
    }
    if (quote == '"' && c == '"') return s.substr(i + 1);
    if (quote == '"' && c == '\\') {
      if (++i == s.size()) break;
      const char e = escaped(s[i]);
      if (!e) malformed("yaml", line, "unsupported escape '\\" + std::string(1, s[i]) + "'");
      node.text += e;
      continue;
    }
    node.text += c;
  }
  malformed("yaml", line, "unterminated " + std::string(1, quote) + "quoted string");
}

TextNode yaml_scalar(std::string_view s, int line) {
  TextNode node;
  node.line = line;
  if (s.empty()) {
    node.text = "null";
    return node;
  }
  if (s[0] == '"' || s[0] == '\'') {
    if (!strip_comment(read_quoted(s, line, node)).empty())
      malformed("yaml", line, "text after the closing quote");
    return node;
  }
  const std::string_view plain = strip_comment(s);
  if (plain.empty()) {
    node.text = "null";
    return node;
  }
  if (std::string_view("&*!|>@`%?{}[],").find(plain[0]) != std::string_view::npos ||
      is_list_item(plain))
    malformed("yaml", line,
              std::string(1, '\'').append(plain).append(
                  "': anchors, aliases, tags, block scalars, flow mappings and nested "
                  "lists are not supported in a configuration"));
  if (plain.find(": ") != std::string_view::npos || plain.back() == ':')
    malformed("yaml", line, "unexpected ':' in the value '" + std::string(plain) + "'");
  node.text = plain;
  return node;
}

// [a, b, "c"]: a flow list of scalars.
TextNode yaml_flow_list(std::string_view s, int line) {
  TextNode list;
  list.kind = TextNode::Kind::kList;
  list.line = line;
  s.remove_prefix(1);  // '['
  while (true) {
    s = trim(s);
    if (s.empty()) malformed("yaml", line, "unterminated list (missing ']')");
    if (s[0] == ']' && list.items.empty()) break;
    TextNode item;
    item.line = line;
    if (s[0] == '"' || s[0] == '\'') {
      s = trim(read_quoted(s, line, item));
    } else {
      const auto end = s.find_first_of(",]");
      if (end == std::string_view::npos) malformed("yaml", line, "unterminated list (missing ']')");
      item = yaml_scalar(trim(s.substr(0, end)), line);
      if (item.text == "null" && !item.quoted) malformed("yaml", line, "empty list item");
      s = s.substr(end);
    }
    list.items.push_back(std::move(item));
    if (s.empty()) malformed("yaml", line, "unterminated list (missing ']')");
    if (s[0] == ']') break;
    if (s[0] != ',') malformed("yaml", line, "expected ',' or ']' in the list");
    s.remove_prefix(1);
  }
  if (!strip_comment(s.substr(1)).empty()) malformed("yaml", line, "text after the list's ']'");
  return list;
}

TextNode yaml_inline_value(std::string_view s, int line) {
  return !s.empty() && s[0] == '[' ? yaml_flow_list(s, line) : yaml_scalar(s, line);
}

class YamlParser {
 public:
  explicit YamlParser(std::vector<YamlLine> lines) : lines_(std::move(lines)) {}

  TextNode document() {
    TextNode root;
    root.kind = TextNode::Kind::kMap;
    if (lines_.empty()) return root;
    const int base = lines_[0].indent;
    root = block(base, 0);
    if (next_ < lines_.size()) {
      const YamlLine& l = lines_[next_];
      malformed("yaml", l.number,
                l.indent < base ? "indented less than the first key (line " +
                                      std::to_string(lines_[0].number) + ")"
                                : "indentation does not match the lines above");
    }
    return root;
  }

 private:
  // The mapping or list whose lines start at indent.
  TextNode block(int indent, int depth) {
    if (depth > kMaxDepth) malformed("yaml", lines_[next_].number, "nested too deeply");
    return is_list_item(lines_[next_].content) ? list(indent) : map(indent, depth);
  }

  TextNode list(int indent) {
    TextNode node;
    node.kind = TextNode::Kind::kList;
    node.line = lines_[next_].number;
    while (next_ < lines_.size() && lines_[next_].indent == indent &&
           is_list_item(lines_[next_].content)) {
      const YamlLine& l = lines_[next_];
      const std::string_view item = trim(l.content.substr(1));
      if (item.empty() || item[0] == '[' || item.find(": ") != std::string_view::npos ||
          item.back() == ':')
        malformed("yaml", l.number, "list items must be single scalars");
      node.items.push_back(yaml_scalar(item, l.number));
      ++next_;
    }
    return node;
  }

  TextNode map(int indent, int depth) {
    TextNode node;
    node.kind = TextNode::Kind::kMap;
    node.line = lines_[next_].number;
    while (next_ < lines_.size() && lines_[next_].indent == indent) {
      const YamlLine& l = lines_[next_++];
      if (is_list_item(l.content))
        malformed("yaml", l.number, "a list item where a key was expected");
      const auto colon = key_end(l.content);
      if (colon == std::string_view::npos)
        malformed("yaml", l.number, "expected 'key: value', got '" + std::string(l.content) + "'");
      const std::string key(l.content.substr(0, colon));
      const std::string_view value = trim(l.content.substr(colon + 1));
      TextNode child;
      if (!strip_comment(value).empty()) {
        child = yaml_inline_value(value, l.number);
      } else if (next_ < lines_.size() &&
                 (lines_[next_].indent > indent ||
                  (lines_[next_].indent == indent && is_list_item(lines_[next_].content)))) {
        child = block(lines_[next_].indent, depth + 1);  // a nested block (YAML allows a list
      } else {                                           // at its key's own indentation)
        child = yaml_scalar("", l.number);
      }
      node.entries.push_back({key, std::move(child)});
    }
    if (next_ < lines_.size() && lines_[next_].indent > indent)
      malformed("yaml", lines_[next_].number, "unexpected indentation");
    return node;
  }

  // The position of the ':' after a plain key made of [A-Za-z0-9_.-], or npos.
  static std::size_t key_end(std::string_view content) {
    std::size_t i = 0;
    while (i < content.size() && (std::isalnum(static_cast<unsigned char>(content[i])) ||
                                  content[i] == '_' || content[i] == '.' || content[i] == '-'))
      ++i;
    const bool ends = i > 0 && i < content.size() && content[i] == ':' &&
                      (i + 1 == content.size() || is_space(content[i + 1]));
    return ends ? i : std::string_view::npos;
  }

  std::vector<YamlLine> lines_;
  std::size_t next_ = 0;
};

// ---------------------------------------------------------------------------------------------
// JSON (RFC 8259), recursive descent with a depth bound.

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}

  TextNode document() {
    skip_space();
    if (peek() != '{') fail("expected a JSON object ('{') at the top");
    TextNode root = value(0);
    skip_space();
    if (pos_ < s_.size()) fail("text after the closing '}'");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { malformed("json", line_, what); }

  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }

  void skip_space() {
    for (; pos_ < s_.size(); ++pos_) {
      const char c = s_[pos_];
      if (c == '\n') ++line_;
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
    }
  }

  void expect(char c) {
    skip_space();
    if (peek() != c) fail("expected '" + std::string(1, c) + "'");
    ++pos_;
  }

  // At an opening bracket: calls element() for each comma-separated element up to `close`.
  template <class Element>
  void elements(char close, const Element& element) {
    ++pos_;
    skip_space();
    if (peek() == close) {
      ++pos_;
      return;
    }
    while (true) {
      element();
      skip_space();
      if (peek() != ',') break;
      ++pos_;
    }
    expect(close);
  }

  TextNode value(int depth) {
    if (depth > kMaxDepth) fail("nested too deeply");
    skip_space();
    TextNode node;
    node.line = line_;
    const char c = peek();
    if (c == '{') {
      node.kind = TextNode::Kind::kMap;
      elements('}', [&] {
        skip_space();
        if (peek() != '"') fail("expected a quoted key");
        std::string key = string();
        expect(':');
        node.entries.push_back({std::move(key), value(depth + 1)});
      });
    } else if (c == '[') {
      node.kind = TextNode::Kind::kList;
      elements(']', [&] { node.items.push_back(value(depth + 1)); });
    } else if (c == '"') {
      node.text = string();
      node.quoted = true;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      node.text = number();
    } else {
      for (const char* word : {"true", "false", "null"}) {
        if (s_.compare(pos_, std::char_traits<char>::length(word), word) == 0) {
          node.text = word;
          pos_ += node.text.size();
          return node;
        }
      }
      fail(c == '\0' ? "unexpected end of the text" : "unexpected character");
    }
    return node;
  }

  std::string number() {
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t from = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      return pos_ - from;
    };
    if (peek() == '-') ++pos_;
    if (peek() == '0')
      ++pos_;
    else if (digits() == 0)
      fail("malformed number");
    if (peek() == '.' && (++pos_, digits() == 0)) fail("malformed number");
    if (peek() == 'e' || peek() == 'E') {
      ++pos_;
      if (peek() == '+' || peek() == '-') ++pos_;
      if (digits() == 0) fail("malformed number");
    }
    return s_.substr(start, pos_ - start);
  }

  std::string string() {
    ++pos_;  // '"'
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) fail("unterminated string");
      const char e = s_[pos_++];
      if (e == 'u') {
        append_utf8(out, code_point());
      } else if (const char plain = escaped(e)) {
        out += plain;
      } else {
        fail("unsupported escape '\\" + std::string(1, e) + "'");
      }
    }
  }

  std::uint32_t hex4() {
    if (pos_ + 4 > s_.size()) fail("malformed \\u escape");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = s_[pos_++];
      const int d = h >= '0' && h <= '9'   ? h - '0'
                    : h >= 'a' && h <= 'f' ? h - 'a' + 10
                    : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                           : -1;
      if (d < 0) fail("malformed \\u escape");
      v = v * 16 + static_cast<std::uint32_t>(d);
    }
    return v;
  }

  std::uint32_t code_point() {
    const std::uint32_t high = hex4();
    if (high >= 0xDC00 && high <= 0xDFFF) fail("unpaired surrogate in a \\u escape");
    if (high < 0xD800 || high > 0xDBFF) return high;
    if (s_.compare(pos_, 2, "\\u") != 0) fail("unpaired surrogate in a \\u escape");
    pos_ += 2;
    const std::uint32_t low = hex4();
    if (low < 0xDC00 || low > 0xDFFF) fail("unpaired surrogate in a \\u escape");
    return 0x10000 + ((high - 0xD800) << 10) + (low - 0xDC00);
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  const std::string& s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

TextNode parse_yaml_text(const std::string& text) {
  return YamlParser(content_lines(text)).document();
}

TextNode parse_json_text(const std::string& text) {
  return JsonParser(text).document();
}

}  // namespace trailswarm
