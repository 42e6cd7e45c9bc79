// JUnit XML, the test-result format GitLab, Jenkins, Azure Pipelines and GitHub's test reporters
// read: <testsuites> of <testsuite name tests failures errors skipped time> of <testcase name
// classname time>, a failing one with <failure message type>TEXT</failure> (an <error> for one
// that could not run, a <skipped> for one not judged). Standard library only.
#pragma once

#include <string>
#include <vector>

namespace tt::util {

struct JUnitCase {
  std::string name, classname;
  double seconds = 0.0;
  enum class Kind { Pass, Failure, Error, Skipped } kind = Kind::Pass;
  std::string message;  // the one-line reason (attribute)
  std::string text;     // the detail (element text): numbers, files
};

struct JUnitSuite {
  std::string name;
  std::string hostname;  // "" leaves the attribute out
  std::vector<JUnitCase> cases;
};

// The document; a suite's time is the sum of its cases' (so a merged run's equals the whole
// run's layout). Text is escaped and characters XML 1.0 forbids are dropped.
std::string junitXml(const std::string& name, const std::vector<JUnitSuite>& suites);

}  // namespace tt::util
