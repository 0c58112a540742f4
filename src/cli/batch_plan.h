// convert IN... -o DIR: where each input goes, and the refusal of a batch in which two inputs
// would be written to one file, or an output would replace an input (issue 18: a render farm
// names maps per frame in every shot's folder, and d1/x.ph d2/x.ph used to leave one of them).
#pragma once

#include <string>
#include <vector>

namespace povcodec::cli {

struct BatchJob {
  std::string in, out;
};

struct BatchPlan {
  std::vector<BatchJob> jobs;
  // One line per fault, naming both inputs and the output; empty when the batch can run.
  std::vector<std::string> clashes;
};

// Outputs are DIR/basename(IN), or with keepPaths DIR/IN (IN's relative path, lexically
// normalised; an absolute IN without its leading '/'). Nothing is created or written.
BatchPlan planBatch(const std::vector<std::string>& inputs, const std::string& dir, bool keepPaths);

}  // namespace povcodec::cli
