// Reads a JUnit XML file with a real XML parser (tinyxml2) and checks it against what the JUnit
// schema requires (Jenkins' junit-10.xsd, as GitLab and the GitHub test reporters read it):
// testsuites and testsuite with name, tests, failures, errors and time, counts that add up;
// testcase with name, classname and time; failure and error with a message and text; skipped
// counted when the suite says how many.
#pragma once

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <string>
#include <vector>

namespace tt::testing {

inline const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* e, const char* name) {
  return e ? e->FirstChildElement(name) : nullptr;
}

// Checks the file and returns each testcase as "classname name: failure-message" (or
// "...: skipped MESSAGE").
inline std::vector<std::string> junitCases(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path << ": " << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  EXPECT_TRUE(root && std::string(root->Name()) == "testsuites") << path;
  std::vector<std::string> cases;
  if (!root) return cases;
  int tests = 0, failures = 0, errors = 0;
  double time = 0;
  for (const char* attr : {"name", "tests", "failures", "errors", "time"})
    EXPECT_NE(root->Attribute(attr), nullptr) << "testsuites " << attr;
  for (auto* suite = child(root, "testsuite"); suite;
       suite = suite->NextSiblingElement("testsuite")) {
    for (const char* attr : {"name", "tests", "failures", "errors", "time"})
      EXPECT_NE(suite->Attribute(attr), nullptr) << "testsuite " << attr;
    const int skipped = suite->IntAttribute("skipped");  // optional in the schema
    int n = 0, f = 0, e = 0, k = 0;
    double t = 0;
    for (auto* tc = child(suite, "testcase"); tc; tc = tc->NextSiblingElement("testcase")) {
      for (const char* attr : {"name", "classname", "time"})
        EXPECT_NE(tc->Attribute(attr), nullptr) << "testcase " << attr;
      ++n;
      t += tc->DoubleAttribute("time");
      std::string line = std::string(tc->Attribute("classname")) + " " + tc->Attribute("name");
      for (const char* kind : {"failure", "error"})
        if (const tinyxml2::XMLElement* bad = child(tc, kind)) {
          EXPECT_NE(bad->Attribute("message"), nullptr) << line;
          EXPECT_NE(bad->GetText(), nullptr) << line << ": " << kind << " has no text";
          line += std::string(": ") + kind + " " +
                  (bad->Attribute("message") ? bad->Attribute("message") : "");
          ++(kind[0] == 'f' ? f : e);
        }
      if (const tinyxml2::XMLElement* skip = child(tc, "skipped")) {
        line += std::string(": skipped ") +
                (skip->Attribute("message") ? skip->Attribute("message") : "");
        ++k;
      }
      cases.push_back(line);
    }
    EXPECT_EQ(suite->IntAttribute("tests"), n);
    EXPECT_EQ(suite->IntAttribute("failures"), f);
    EXPECT_EQ(suite->IntAttribute("errors"), e);
    if (suite->Attribute("skipped")) {
      EXPECT_EQ(skipped, k);
    }
    EXPECT_NEAR(suite->DoubleAttribute("time"), t, 0.002 * (n + 1));
    tests += n, failures += f, errors += e, time += t;
  }
  EXPECT_EQ(root->IntAttribute("tests"), tests);
  EXPECT_EQ(root->IntAttribute("failures"), failures);
  EXPECT_EQ(root->IntAttribute("errors"), errors);
  EXPECT_NEAR(root->DoubleAttribute("time"), time, 0.002 * (tests + 1));
  return cases;
}

}  // namespace tt::testing
