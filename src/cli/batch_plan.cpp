#include "batch_plan.h"

#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <utility>

namespace povcodec::cli {

namespace fs = std::filesystem;

namespace {

using FileId = std::pair<dev_t, ino_t>;

bool fileId(const std::string& path, FileId* id) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return false;
  *id = {st.st_dev, st.st_ino};
  return true;
}

}  // namespace

BatchPlan planBatch(const std::vector<std::string>& inputs, const std::string& dir,
                    bool keepPaths) {
  BatchPlan plan;
  const char* hint = keepPaths ? "" : " (--keep-paths keeps each input's folders under DIR)";
  for (const std::string& in : inputs) {
    fs::path rel = fs::path(in).lexically_normal();
    if (keepPaths) {
      if (rel.is_absolute()) rel = rel.relative_path();
      if (!rel.empty() && *rel.begin() == "..") {
        plan.clashes.push_back(in +
                               ": --keep-paths cannot mirror a path that leaves the "
                               "current folder; run povcodec from a folder above it");
        continue;
      }
    } else {
      rel = rel.filename();
    }
    plan.jobs.push_back({in, (fs::path(dir) / rel).string()});
  }
  if (!plan.clashes.empty()) return plan;

  // Two jobs clash when their outputs are one path (compared absolute and normalised, or as
  // files when the output exists already: a symbolic link in DIR), or when a job's output is
  // an existing input file (by device and inode, whatever its name).
  std::map<std::string, size_t> byPath;
  std::map<FileId, size_t> byOutputFile, byInputFile;
  for (size_t i = 0; i < plan.jobs.size(); ++i) {
    FileId id;
    if (fileId(plan.jobs[i].in, &id)) byInputFile.emplace(id, i);
  }
  for (size_t i = 0; i < plan.jobs.size(); ++i) {
    const BatchJob& job = plan.jobs[i];
    const std::string key = fs::absolute(job.out).lexically_normal().string();
    auto [at, fresh] = byPath.emplace(key, i);
    size_t first = at->second;
    FileId id;
    const bool exists = fileId(job.out, &id);
    if (fresh && exists) {
      auto [file, freshFile] = byOutputFile.emplace(id, i);
      if (!freshFile) first = file->second, fresh = false;
    }
    if (!fresh) {
      plan.clashes.push_back(plan.jobs[first].in + " and " + job.in + " would both be written to " +
                             job.out + hint);
      continue;
    }
    if (exists) {
      if (auto in = byInputFile.find(id); in != byInputFile.end()) {
        const std::string& other = plan.jobs[in->second].in;
        plan.clashes.push_back(
            job.out + ", the output of " + job.in + ", is " +
            (other == job.in ? std::string("that input itself") : "the input " + other) +
            "; povcodec never writes over an input" + hint);
      }
    }
  }
  return plan;
}

}  // namespace povcodec::cli
