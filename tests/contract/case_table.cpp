#include "case_table.hpp"

#include <random>
#include <sstream>
#include <stdexcept>

#include "harness.hpp"

namespace contract {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Shell-like words: whitespace separates; "..." holds spaces and C escapes (\n \t \r \0 \\ \" \xHH; any other
// backslash is kept, for regular expressions: "o\.svg", "\bt\s*="); a word
// may join quoted and bare parts (with="\xff.json"); "" is an empty word.
std::vector<std::string> words(const std::string& line, int number) {
  std::vector<std::string> w;
  std::string cur;
  bool have = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t') {
      if (have) w.push_back(cur), cur.clear(), have = false;
      continue;
    }
    have = true;
    if (c != '"') {
      cur += c;
      continue;
    }
    for (++i;; ++i) {
      if (i >= line.size()) throw std::runtime_error("cases.txt:" + std::to_string(number) + ": unterminated string");
      if (line[i] == '"') break;
      if (line[i] != '\\') {
        cur += line[i];
        continue;
      }
      if (++i >= line.size()) throw std::runtime_error("cases.txt:" + std::to_string(number) + ": dangling backslash");
      switch (line[i]) {
        case 'n': cur += '\n'; break;
        case 't': cur += '\t'; break;
        case 'r': cur += '\r'; break;
        case '0': cur += '\0'; break;
        case '"': cur += '"'; break;
        case '\\': cur += '\\'; break;
        case 'x': {
          const int a = i + 1 < line.size() ? hex_digit(line[i + 1]) : -1;
          const int b = i + 2 < line.size() ? hex_digit(line[i + 2]) : -1;
          if (a < 0 || b < 0) throw std::runtime_error("cases.txt:" + std::to_string(number) + ": bad \\x escape");
          cur += char(a * 16 + b);
          i += 2;
          break;
        }
        default: cur += '\\', cur += line[i];  // kept: regex escapes such as \. \b \s
      }
    }
  }
  if (have) w.push_back(cur);
  return w;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> v;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep))
    if (!cur.empty()) v.push_back(cur);
  return v;
}

}  // namespace

bool Case::json() const {
  for (const auto& a : args)
    if (a == "--json") return true;
  return false;
}

Table parse_table(const std::string& text, const std::string& source_dir) {
  Table t;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto fail = [&](const std::string& m) {
      throw std::runtime_error("cases.txt:" + std::to_string(number) + ": " + m);
    };
    const auto first = raw.find_first_not_of(" \t");
    if (first == std::string::npos || raw[first] == '#') continue;
    std::vector<std::string> w = words(raw, number);
    if (w.empty()) continue;
    if (w[0] == "file") {
      if (w.size() < 3) fail("file NAME CONTENT...");
      std::string content;
      for (size_t k = 2; k < w.size(); ++k) {
        if (w[k] == "repeat" && k + 2 < w.size()) {
          const long n = std::stol(w[k + 1]);
          for (long r = 0; r < n; ++r) content += w[k + 2];
          k += 2;
        } else if (w[k] == "source" && k + 1 < w.size()) {
          const std::string path = source_dir + "/" + w[k + 1];
          const std::string c = read_file(path);
          if (c.empty()) fail("cannot read " + w[k + 1]);
          content += c;
          k += 1;
        } else if (w[k] == "random" && k + 2 < w.size()) {
          std::mt19937 g(std::stoul(w[k + 2]));
          for (long r = std::stol(w[k + 1]); r > 0; --r) content += char(g() & 0xff);
          k += 2;
        } else if (w[k] == "file" && k + 1 < w.size()) {
          if (!t.files.count(w[k + 1])) fail("file '" + w[k + 1] + "' not defined above");
          content += t.files.at(w[k + 1]);
          k += 1;
        } else {
          content += w[k];
        }
      }
      t.files[w[1]] = content;
      continue;
    }
    if (w[0] != "case") fail("expected 'file' or 'case', got '" + w[0] + "'");
    Case c;
    c.line = number;
    if (w.size() < 4) fail("case EXIT REGEX [key=value...] -- ARGS...");
    for (const auto& e : split(w[1], '|')) c.exits.push_back(std::stoi(e));
    c.regex = w[2];
    size_t k = 3;
    for (; k < w.size() && w[k] != "--"; ++k) {
      const auto eq = w[k].find('=');
      const std::string key = w[k].substr(0, eq), value = eq == std::string::npos ? "" : w[k].substr(eq + 1);
      if (key == "with") {
        for (const auto& f : split(value, ',')) {
          if (!t.files.count(f)) fail("file '" + printable(f) + "' not defined above");
          c.with.push_back(f);
        }
      } else if (key == "expect") c.expect = split(value, ',');
      else if (key == "not") c.not_regex = value;
      else if (key == "chardev" || key == "fifo" || key == "dir") c.special[value] = key;
      else if (key == "timeout") c.timeout_s = std::stod(value);
      else if (key == "memlimit") c.memlimit_mb = std::stol(value);
      else if (key == "name") c.name = value;
      else if (key == "plain") c.plain = true;
      else fail("unknown case key '" + key + "'");
    }
    if (k == w.size()) fail("missing '--' before the arguments");
    c.args.assign(w.begin() + long(k) + 1, w.end());
    if (c.name.empty()) {
      std::string joined;
      for (const auto& a : c.args)
        if (a != "--json") joined += a + " ";
      c.name = joined;
    }
    t.cases.push_back(c);
  }
  return t;
}

}  // namespace contract
