#pragma once
/// Seeded mutations of a text file, for the loader fuzz tests (loader_fuzz_test.cpp).
///
/// Each mutate() call stacks 1 to 4 edits on the seed text, drawn from the kinds of damage a
/// real file meets and the kinds of lies a hostile one tells: bit flips and stray bytes,
/// truncation, lines deleted, duplicated (a repeated key or row), swapped or moved (reordered
/// keys), CSV columns swapped on every line (a reordered header with its data), a numeric token
/// replaced by a huge, tiny, negative, NaN or Inf value or a size that does not fit an int, any
/// token replaced by a value of another type (a list, a map, null, an unterminated string), and
/// structural YAML/XML/CSV lines inserted (non-scalar keys, aliases, a second document). The
/// same seed gives the same sequence of inputs, so a failure is reproduced by its index.

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::test {

class TextMutator {
 public:
  explicit TextMutator(std::uint64_t seed) : rng_(seed) {}

  /// A mutated copy of `seed` (1 to 4 stacked edits; at most kMaxBytes long).
  std::string mutate(const std::string& seed) {
    std::string s = seed;
    const int edits = 1 + static_cast<int>(below(4));
    for (int e = 0; e < edits; ++e) edit(s);
    if (s.size() > kMaxBytes) s.resize(kMaxBytes);
    return s;
  }

  static constexpr std::size_t kMaxBytes = 4u << 20;

 private:
  std::uint64_t below(std::uint64_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::uint64_t>(0, n - 1)(rng_);
  }
  template <std::size_t N>
  const char* pick(const std::array<const char*, N>& a) {
    return a[below(N)];
  }

  /// [begin, end) of every line (without its '\n').
  static std::vector<std::pair<std::size_t, std::size_t>> lines(const std::string& s) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    std::size_t b = 0;
    while (b <= s.size()) {
      const std::size_t e = s.find('\n', b);
      if (e == std::string::npos) {
        if (b < s.size()) out.emplace_back(b, s.size());
        break;
      }
      out.emplace_back(b, e);
      b = e + 1;
    }
    return out;
  }
  static std::vector<std::string> split_lines(const std::string& s) {
    std::vector<std::string> out;
    for (const auto& [b, e] : lines(s)) out.push_back(s.substr(b, e - b));
    return out;
  }
  static std::string join_lines(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& l : v) out += l + '\n';
    return out;
  }
  /// [begin, end) of tokens: runs of [A-Za-z0-9_.+-] (numbers, names, keys, values).
  static std::vector<std::pair<std::size_t, std::size_t>> tokens(const std::string& s,
                                                                 bool numbers_only) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    auto word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
             c == '+';
    };
    for (std::size_t i = 0; i < s.size();) {
      if (!word(s[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < s.size() && word(s[j])) ++j;
      const bool numeric = std::isdigit(static_cast<unsigned char>(s[i])) ||
                           ((s[i] == '-' || s[i] == '.') && i + 1 < j &&
                            std::isdigit(static_cast<unsigned char>(s[i + 1])));
      if (!numbers_only || numeric) out.emplace_back(i, j);
      i = j;
    }
    return out;
  }

  void edit(std::string& s) {
    static constexpr std::array<const char*, 40> kNumbers = {
        "nan", ".nan", "NaN", "-nan", "inf", ".inf", "-.inf", "-inf", "1e308", "-1e308",
        "1e309", "1e-320", "0", "-0", "-1", "1", "2", "3", "7", "8",
        "9", "16", "255", "65536", "100000", "2147483647", "2147483648", "-2147483649",
        "4294967296", "9223372036854775807", "18446744073709551616", "1e15", "0.5", "1e6",
        "99999999999999999999", "0x10", "1e", "--1", "1.2.3", "4096"};
    static constexpr std::array<const char*, 30> kValues = {
        "", "~", "null", "true", "false", "yes", "x", "\"\"", "[]", "{}",
        "[1, 2]", "[[1]]", "{a: 1}", "? [a]", "&a", "*a", "!!binary", "'", "\"", "-",
        ":", "#", "|", ">", "---", ",", ",,", "\t", "\xff\xfe", "\xc3\xa9"};
    static constexpr std::array<const char*, 30> kLines = {
        "? [a]: 1", "? {b: 2}: 3", "unknown_key: 1", "---", "...", "- 1", "  - [1, 2]",
        "a: &x [*x]", "b: *undefined", "<<: *x", "%TAG ! tag:x,2000:", "{", "[", "\t",
        ",,,,,", "1,2,3", "nan,nan,nan", "", "# comment", "\"unterminated", "key: 'unterminated",
        "</robot>", "<robot name=\"x\">", "<joint name=\"j\" type=\"revolute\">", "]]]]",
        "dense 100000 100000", "dense 4096 4096", "layers 64", "end", "name: x"};
    static constexpr std::array<char, 24> kBytes = {'\0', '\n', ':', ',', '[', ']', '{', '}',
                                                    '-', '"', '\'', '&', '*', '!', '#', '?',
                                                    '|', '>', '%', ' ', '\t', '\r', '<', '\xff'};
    switch (below(13)) {
      case 0:  // bit flips
        if (!s.empty())
          for (int k = 0, n = 1 + static_cast<int>(below(8)); k < n; ++k)
            s[below(s.size())] ^= static_cast<char>(1u << below(8));
        break;
      case 1:  // a structural byte
        if (!s.empty()) s[below(s.size())] = kBytes[below(kBytes.size())];
        break;
      case 2:  // truncation
        s.resize(below(s.size() + 1));
        break;
      case 3: {  // delete a line
        auto v = split_lines(s);
        if (!v.empty()) v.erase(v.begin() + static_cast<long>(below(v.size())));
        s = join_lines(v);
        break;
      }
      case 4: {  // duplicate a line (a repeated key, a repeated row)
        auto v = split_lines(s);
        if (!v.empty()) {
          const std::size_t i = below(v.size());
          v.insert(v.begin() + static_cast<long>(below(v.size() + 1)), v[i]);
        }
        s = join_lines(v);
        break;
      }
      case 5: {  // swap two lines (reordered keys or rows)
        auto v = split_lines(s);
        if (v.size() >= 2) std::swap(v[below(v.size())], v[below(v.size())]);
        s = join_lines(v);
        break;
      }
      case 6: {  // a number replaced by a huge, tiny, non-finite or non-integer one
        const auto t = tokens(s, true);
        if (!t.empty()) {
          const auto [b, e] = t[below(t.size())];
          s.replace(b, e - b, pick(kNumbers));
        }
        break;
      }
      case 7: {  // any token replaced by a value of another type
        const auto t = tokens(s, false);
        if (!t.empty()) {
          const auto [b, e] = t[below(t.size())];
          s.replace(b, e - b, pick(kValues));
        }
        break;
      }
      case 8: {  // a structural line inserted, indented like a neighbour half of the time
        auto v = split_lines(s);
        const std::size_t at = below(v.size() + 1);
        std::string line = pick(kLines);
        if (at < v.size() && below(2)) {
          const std::string& n = v[at];
          line = n.substr(0, n.find_first_not_of(' ') == std::string::npos
                                 ? 0
                                 : n.find_first_not_of(' ')) +
                 line;
        }
        v.insert(v.begin() + static_cast<long>(at), line);
        s = join_lines(v);
        break;
      }
      case 9: {  // swap two CSV columns on every line (a reordered header with its data)
        auto v = split_lines(s);
        const std::size_t a = below(32), b = below(32);
        for (auto& l : v) {
          std::vector<std::string> cells;
          std::size_t start = 0;
          while (true) {
            const std::size_t c = l.find(',', start);
            cells.push_back(l.substr(start, c == std::string::npos ? std::string::npos : c - start));
            if (c == std::string::npos) break;
            start = c + 1;
          }
          if (a < cells.size() && b < cells.size()) std::swap(cells[a], cells[b]);
          l.clear();
          for (std::size_t k = 0; k < cells.size(); ++k) l += (k ? "," : "") + cells[k];
        }
        s = join_lines(v);
        break;
      }
      case 10: {  // one line repeated many times (long files, many keys)
        auto v = split_lines(s);
        if (!v.empty()) {
          const std::size_t i = below(v.size());
          const std::string l = v[i];
          v.insert(v.begin() + static_cast<long>(i), 100 + below(1900), l);
        }
        s = join_lines(v);
        break;
      }
      case 11: {  // a byte range deleted
        if (!s.empty()) {
          const std::size_t b = below(s.size());
          s.erase(b, 1 + below(std::min<std::size_t>(s.size() - b, 64)));
        }
        break;
      }
      default: {  // a chunk copied elsewhere
        if (!s.empty()) {
          const std::size_t b = below(s.size());
          const std::string chunk = s.substr(b, 1 + below(std::min<std::size_t>(s.size() - b, 200)));
          s.insert(below(s.size() + 1), chunk);
        }
        break;
      }
    }
  }

  std::mt19937_64 rng_;
};

}  // namespace tandem::test
