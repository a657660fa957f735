#include "tandem/app/report_html.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

namespace tandem::app {
namespace {

/// Returns "" if every non-void element is closed in order and no raw '<' or '&' appears in
/// text, else what is wrong. Enough HTML checking for generated output.
std::string check_html(std::string_view s) {
  static const std::set<std::string> kVoid = {"meta", "img", "br", "hr", "link", "input"};
  std::vector<std::string> stack;
  std::size_t i = 0;
  auto fail = [&](std::string_view what) {
    return std::string(what) + " at " + std::to_string(i) + ": '" + std::string(s.substr(i, 40)) +
           "'";
  };
  while (i < s.size()) {
    if (s[i] == '&') {
      const std::size_t semi = s.find(';', i);
      const std::string_view ent = s.substr(i, semi == std::string_view::npos ? 1 : semi - i + 1);
      if (ent != "&amp;" && ent != "&lt;" && ent != "&gt;" && ent != "&quot;" && ent != "&#39;") {
        return fail("bad entity");
      }
      ++i;
      continue;
    }
    if (s[i] != '<') {
      ++i;
      continue;
    }
    if (s.substr(i, 9) == "<!DOCTYPE") {
      i = s.find('>', i) + 1;
      continue;
    }
    const bool closing = s.substr(i, 2) == "</";
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < s.size() && std::isalnum(static_cast<unsigned char>(s[j])) != 0) {
      ++j;
    }
    std::string name(s.substr(name_start, j - name_start));
    if (name.empty()) {
      return fail("raw '<'");
    }
    // Skip attributes, which must be quoted and free of '<'.
    bool in_quote = false;
    while (j < s.size() && (in_quote || s[j] != '>')) {
      if (s[j] == '"') {
        in_quote = !in_quote;
      } else if (s[j] == '<') {
        return fail("'<' inside tag");
      }
      ++j;
    }
    if (j >= s.size()) {
      return fail("unterminated tag");
    }
    if (closing) {
      if (stack.empty() || stack.back() != name) {
        return fail("mismatched </" + name + ">");
      }
      stack.pop_back();
    } else if (kVoid.count(name) == 0) {
      stack.push_back(name);
    }
    i = j + 1;
    if (name == "style" && !closing) {  // CSS is raw text
      i = s.find("</style>", i);
    }
  }
  return stack.empty() ? "" : "unclosed <" + stack.back() + ">";
}

std::size_t count(std::string_view s, std::string_view what) {
  std::size_t n = 0;
  for (std::size_t pos = s.find(what); pos != std::string_view::npos; pos = s.find(what, pos + 1)) {
    ++n;
  }
  return n;
}

std::string sample() {
  return render_report_html("Run <7> & friends",
                            {{"peak force", 12.3456789, "N"},
                             {"tracking error", 0.0015, "m"},
                             {"steps", 1234567.0, ""},
                             {"settle time", std::numeric_limits<double>::quiet_NaN(), "s"},
                             {"<script>", -std::numeric_limits<double>::infinity(), "N\xC2\xB7m"}},
                            {{"Forces",
                              "First line\nsecond line\n\n  \nNext paragraph & more",
                              {"force.svg", "a b#c.svg"}},
                             {"Malicious <img src=x onerror=alert(1)>",
                              "",
                              {"javascript:alert(1)", "https://x.org/p.png"}},
                             {"Empty", "", {}}});
}

TEST(ReportHtml, IsBalancedAndSelfContained) {
  const std::string html = sample();
  EXPECT_EQ(check_html(html), "");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0U);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(html.find("<style>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  // Hostile names may appear as escaped text, but never as a live URL or tag.
  EXPECT_EQ(html.find("src=\"http:"), std::string::npos);
  EXPECT_EQ(html.find("src=\"https:"), std::string::npos);
  EXPECT_EQ(html.find("src=\"javascript:"), std::string::npos);
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);
  EXPECT_EQ(count(html, "<img "), 4U);
  EXPECT_EQ(count(html, "<section>"), 3U);
}

TEST(ReportHtml, CheckerRejectsBrokenHtml) {
  EXPECT_NE(check_html("<p><b>x</p></b>"), "");
  EXPECT_NE(check_html("<p>a < b</p>"), "");
  EXPECT_NE(check_html("<p>a & b</p>"), "");
  EXPECT_NE(check_html("<section><p>x</p>"), "");
  EXPECT_EQ(check_html("<p>a<br>b &amp; <img src=\"x\"></p>"), "");
}

TEST(ReportHtml, EscapesTitleAndText) {
  const std::string html = sample();
  EXPECT_NE(html.find("<title>Run &lt;7&gt; &amp; friends</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>Run &lt;7&gt; &amp; friends</h1>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Malicious &lt;img src=x onerror=alert(1)&gt;</h2>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<td>&lt;script&gt;</td>"), std::string::npos);
}

TEST(ReportHtml, MetricsTableHasNameValueUnitRows) {
  const std::string html = sample();
  EXPECT_NE(html.find("<th>Metric</th><th>Value</th><th>Unit</th>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>peak force</td><td class=\"value\">12.3457</td><td>N</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<td class=\"value\">0.0015</td><td>m</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"value\">1.23457e+06</td><td></td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"value\">nan</td><td>s</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"value\">-inf</td><td>N\xC2\xB7m</td>"), std::string::npos);
  EXPECT_EQ(count(html, "<tr>"), 6U);  // header + 5 metrics

  const std::string no_metrics = render_report_html("t", {}, {});
  EXPECT_EQ(no_metrics.find("<table"), std::string::npos);
  EXPECT_EQ(check_html(no_metrics), "");
}

TEST(ReportHtml, TextBecomesParagraphsWithLineBreaks) {
  const std::string html = sample();
  EXPECT_NE(html.find("<p>First line<br>\nsecond line</p>\n<p>Next paragraph &amp; more</p>"),
            std::string::npos)
      << html;
  // Empty text gives no empty paragraph.
  EXPECT_EQ(html.find("<p></p>"), std::string::npos);
}

TEST(ReportHtml, ImagesAreRelativeAndEncoded) {
  const std::string html = sample();
  EXPECT_NE(html.find("<img src=\"force.svg\" alt=\"force.svg\">"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"a%20b%23c.svg\""), std::string::npos);
  EXPECT_NE(html.find("<img src=\"javascript%3Aalert%281%29\""), std::string::npos);
  EXPECT_NE(html.find("<img src=\"https%3A//x.org/p.png\""), std::string::npos);
  EXPECT_EQ(count(html, "<img "), 4U);
}

TEST(ReportHtml, SectionMarkupComesAfterItsImagesUnescaped) {
  ReportSection s{"3-D replay", "a <b> text", {"scene.svg"}};
  s.html = "<div id=\"tandem-replay\"></div>\n<script src=\"replay/x.js\"></script>\n";
  const std::string html = render_report_html("t", {}, {s});
  const auto text = html.find("<p>a &lt;b&gt; text</p>"), img = html.find("<img src=\"scene.svg\"");
  const auto markup = html.find(s.html);
  ASSERT_NE(markup, std::string::npos) << html;
  EXPECT_LT(text, img);
  EXPECT_LT(img, markup);
  EXPECT_LT(markup, html.find("</section>"));
  EXPECT_EQ(check_html(html), "");
}

TEST(ReportHtml, WriteRoundTripsAndNamesPathOnFailure) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("report_html_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "report.html";
  const std::string html = sample();
  write_report_html(file, html);
  std::ifstream in(file, std::ios::binary);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, html);
  std::filesystem::remove_all(dir);

  const std::filesystem::path bad = dir / "missing" / "report.html";
  try {
    write_report_html(bad, html);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tandem::app
