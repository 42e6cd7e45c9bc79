// One function per command-line verb, each in its own file.
#pragma once

namespace tt {
int runRender(int argc, char** argv);  // argv[0] is the verb
int runDiff(int argc, char** argv);
int runStress(int argc, char** argv);
int runRegress(int argc, char** argv);
int runBench(int argc, char** argv);
int runView(int argc, char** argv);
int runCheckBackend(int argc, char** argv);
int runMerge(int argc, char** argv);
}  // namespace tt
