#pragma once
// `talus run`: a case file and the command line's options in, the run made, its report
// printed, and the exit status out (0 done, 4 stopped by a signal; errors are thrown).

#include <string>
#include <vector>

namespace talus::run {

struct RunRequest {
  std::string case_file;
  std::string out;     // the output folder; empty: out/<case name>
  std::string resume;  // the folder of a run to go on with; empty: a fresh run
  std::vector<std::string> sets;
  int threads = 1;
  bool quiet = false;
  bool figures = true;
  bool overwrite = false;  // a fresh run may replace an earlier run's results in `out`
};

int run_command(const RunRequest& request);

}  // namespace talus::run
