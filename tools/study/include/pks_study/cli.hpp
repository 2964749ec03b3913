// SPDX-License-Identifier: MIT
// Command-line helpers shared by the offline programs (pks-study, pks-tune): options with values
// and bounded integers, with one clear message and exit status 2 on a bad command line, and
// mkdir -p.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace pks_study {

class Args {
 public:
  // `usage` prints the program's usage to stderr.
  Args(const char* program, int argc, char** argv, void (*usage)())
      : program_(program), argc_(argc), argv_(argv), usage_(usage) {}

  // Walks the arguments: `next()` moves to the following one, `arg()` is the current one.
  bool next() { return ++i_ < argc_; }
  std::string arg() const { return argv_[i_]; }

  // The value of option `what` (the next argument); exits with the usage when there is none.
  std::string value(const char* what) {
    if (i_ + 1 >= argc_) {
      std::fprintf(stderr, "%s: %s needs a value\n", program_, what);
      usage_();
      std::exit(2);
    }
    return argv_[++i_];
  }

  // An integer value of option `what` in [lo, hi]; exits on anything else.
  long int_value(const char* what, long lo, long hi) {
    const std::string v = value(what);
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != 0 || x < lo || x > hi) {
      std::fprintf(stderr, "%s: bad value '%s' for %s\n", program_, v.c_str(), what);
      std::exit(2);
    }
    return x;
  }

 private:
  const char* program_;
  int argc_;
  char** argv_;
  void (*usage_)();
  int i_ = 0;
};

// mkdir -p: every folder of `path`. Returns false when one cannot be made.
inline bool make_dirs(const std::string& path) {
  std::string cur;
  for (size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!cur.empty() && mkdir(cur.c_str(), 0777) != 0 && errno != EEXIST) return false;
    }
    if (i < path.size()) cur += path[i];
  }
  return true;
}

}  // namespace pks_study
