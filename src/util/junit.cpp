#include "util/junit.h"

#include <cstdio>

namespace tt::util {

namespace {

// Escaped for element text and double-quoted attributes; C0 controls other than tab, CR and
// LF are not allowed in XML 1.0 at all, so they go.
std::string xml(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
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
      case '\n':
        o += c;
        break;
      case '\t':
        o += c;
        break;
      case '\r':
        o += "&#13;";
        break;
      default:
        if ((unsigned char)c >= 0x20) o += c;
    }
  }
  return o;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", s);
  return b;
}

struct Totals {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  double seconds = 0.0;
};

Totals totals(const std::vector<JUnitCase>& cases) {
  Totals t;
  for (const JUnitCase& c : cases) {
    ++t.tests;
    t.failures += c.kind == JUnitCase::Kind::Failure;
    t.errors += c.kind == JUnitCase::Kind::Error;
    t.skipped += c.kind == JUnitCase::Kind::Skipped;
    t.seconds += c.seconds;
  }
  return t;
}

std::string counts(const Totals& t) {
  return "tests=\"" + std::to_string(t.tests) + "\" failures=\"" + std::to_string(t.failures) +
         "\" errors=\"" + std::to_string(t.errors) + "\" time=\"" + seconds(t.seconds) + "\"";
}

std::string testcase(const JUnitCase& c) {
  std::string s = "    <testcase name=\"" + xml(c.name) + "\" classname=\"" + xml(c.classname) +
                  "\" time=\"" + seconds(c.seconds) + "\"";
  if (c.kind == JUnitCase::Kind::Pass) return s + "/>\n";
  if (c.kind == JUnitCase::Kind::Skipped)
    return s + ">\n      <skipped message=\"" + xml(c.message) + "\"/>\n    </testcase>\n";
  const char* tag = c.kind == JUnitCase::Kind::Failure ? "failure" : "error";
  return s + ">\n      <" + tag + " message=\"" + xml(c.message) + "\" type=\"" + tag + "\">" +
         xml(c.text) + "</" + tag + ">\n    </testcase>\n";
}

}  // namespace

std::string junitXml(const std::string& name, const std::vector<JUnitSuite>& suites) {
  std::vector<JUnitCase> all;
  std::string body;
  for (const JUnitSuite& suite : suites) {
    all.insert(all.end(), suite.cases.begin(), suite.cases.end());
    body += "  <testsuite name=\"" + xml(suite.name) + "\" " + counts(totals(suite.cases)) +
            " skipped=\"" + std::to_string(totals(suite.cases).skipped) + "\"" +
            (suite.hostname.empty() ? "" : " hostname=\"" + xml(suite.hostname) + "\"") + ">\n";
    for (const JUnitCase& c : suite.cases) body += testcase(c);
    body += "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" + xml(name) + "\" " +
         counts(totals(all)) + ">\n" + body + "</testsuites>\n";
}

}  // namespace tt::util
