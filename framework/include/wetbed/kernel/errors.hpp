// Error types and the process exit codes they map to.
//   2  invalid input (scene, command line, parameters, plugin that cannot be created)
//   3  the run turned non-finite (names particle, step and stage)
//   4  a plugin reported an error during a run, or an output could not be written
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace wetbed {

enum ExitCode { kExitOk = 0, kExitInvalidInput = 2, kExitNonFinite = 3, kExitRuntime = 4 };

// One problem found in a scene: where, what was there, what is allowed.
struct Issue {
  std::string path;         // JSON path, e.g. "effects.contact.normal.restitution"
  std::string value;        // offending value as JSON text ("" when missing)
  std::string message;      // what is wrong and what is allowed (incl. "did you mean")
  std::string str() const;  // "path: message (got value)"
};

// Invalid input: carries every issue found, not just the first.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Issue> issues);
  explicit InputError(const std::string &message);
  const std::vector<Issue> &issues() const { return issues_; }

 private:
  std::vector<Issue> issues_;
};

// A plugin failed to create or compute.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A non-finite value appeared: which particle, which step, which stage.
class NonFiniteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical solver failed (the gas pressure equation did not converge, say): the
// message names the solver, its iterations and residual, and the step.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Output could not be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "Did you mean": the closest candidate by edit distance (core/suggest.cpp), or "" when
// nothing is close. Every "unknown name" error (models, scene keys, parameters) uses it.
std::string did_you_mean(const std::string &word, const std::vector<std::string> &candidates);

}  // namespace wetbed
