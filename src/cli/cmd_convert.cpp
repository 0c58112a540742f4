// povcodec convert: re-encode the directions of one map (IN OUT) or many (IN... -o DIR).
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <system_error>
#include <thread>

#include "batch_plan.h"
#include "commands.h"
#include "options.h"
#include "povcodec/format/convert.h"
#include "progress.h"
#include "truth_file.h"

namespace povcodec::cli {

namespace {

struct ConvertFlags {
  std::vector<std::string> files;
  std::string outDir;
  DirectionScheme to = DirectionScheme::legacy;  // required
  std::string exact;
  ReadFlags read;
  LegacyDecode legacyDecode = LegacyDecode::centre;
  RingEncoder encoder = RingEncoder::nearest;
  unsigned jobs = 0;
  bool quiet = false;
  bool noSync = false;
  bool noClobber = false;
  bool keepPaths = false;
  bool trailer = false;
};

std::string describe(const std::string& in, const std::string& out, const ConvertReport& r,
                     const std::string& exact) {
  const std::string from =
      r.fromExact ? "exact directions of " + exact : std::string(schemeName(r.from));
  std::string s = in + " -> " + out + ": " + from + " -> " + std::string(schemeName(r.to)) + ", " +
                  std::to_string(r.surface) + " surface + " + std::to_string(r.media) +
                  " media photons";
  if (r.undefinedSourceCodes)
    s += ", " + std::to_string(r.undefinedSourceCodes) +
         (r.from == DirectionScheme::oct24
              ? " oct24 codes above the last direction (decoded as +X, as documented)"
              : " legacy codes POV-Ray never writes (decoded as documented)");
  return s;
}

// Transcoding into a finer scheme keeps the source's error: say so, once per run.
std::string precisionNote(const std::set<DirectionScheme>& sources, DirectionScheme to) {
  std::string from;
  for (DirectionScheme s : sources)
    if (schemeCodeBits(s) < schemeCodeBits(to))
      from += (from.empty() ? "" : ", ") + std::string(schemeName(s));
  if (from.empty()) return "";
  return "note: " + std::string(schemeName(to)) + " cannot add precision to directions read from " +
         from + ": they keep the error they had (" + std::string(schemeName(to)) +
         " is for maps shot by a POV-Ray patched for it, or written with convert --exact)";
}

using Work = std::vector<std::pair<std::string, std::string>>;  // (input, output)

// The (input, output) pairs of IN OUT, or of IN... -o DIR; kOk, or the exit code of a refusal
// (one line on err each; a batch with a clash is refused whole, before any work).
int planWork(const ConvertFlags& f, Work* work, std::ostream& err) {
  if (f.outDir.empty()) {
    if (f.files.size() != 2) {
      err << "povcodec: convert takes IN OUT, or IN... -o DIR (see povcodec convert --help)\n";
      return kUsage;
    }
    if (f.files[1].empty()) {
      err << "povcodec: OUT is an empty name (see povcodec convert --help)\n";
      return kUsage;
    }
    work->emplace_back(f.files[0], f.files[1]);
  } else if (!f.exact.empty()) {
    err << "povcodec: --exact belongs to one map: convert IN OUT --exact FILE\n";
    return kUsage;
  } else {
    for (const auto& in : f.files) {
      if (in == "-") {
        err << "povcodec: -: standard input cannot be converted into a folder\n";
        return kUsage;
      }
    }
    BatchPlan plan = planBatch(f.files, f.outDir, f.keepPaths);
    for (const std::string& line : plan.clashes) err << "povcodec: " << line << "\n";
    if (!plan.clashes.empty()) return kUsage;
    // DIR is made as mkdir -p makes it (its parents too; an existing folder is fine), once the
    // batch is known to be runnable.
    std::error_code ec;
    std::filesystem::create_directories(f.outDir, ec);
    if (ec || !std::filesystem::is_directory(f.outDir, ec)) {
      err << "povcodec: " << f.outDir << ": cannot create the output folder: "
          << (ec ? ec.message() : std::string("a file of that name is in the way")) << "\n";
      return kBadInput;
    }
    for (auto& job : plan.jobs) work->emplace_back(std::move(job.in), std::move(job.out));
  }
  if (f.keepPaths && f.outDir.empty()) {
    err << "povcodec: --keep-paths needs -o DIR\n";
    return kUsage;
  }
  return kOk;
}

// One file's conversion; an exception (out of memory) fails this file, not the batch.
Result<ConvertReport> convertOne(const std::string& in, const std::string& out,
                                 const ConvertOptions& options, bool keepPaths) {
  try {
    std::error_code ec;
    const auto parent = std::filesystem::path(out).parent_path();
    if (keepPaths && !parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) return fail(parent.string(), "cannot create the folder: " + ec.message());
    return convertMap(in, out, options);
  } catch (const std::exception& e) {
    return fail(out, std::string("internal error: ") + e.what());
  }
}

// What a batch leaves: the schemes the converted maps were read from, and whether one failed.
struct BatchResult {
  std::set<DirectionScheme> sources;
  bool anyFailed = false;
};

// Converts every pair on up to f.jobs threads (default one per core); each file succeeds or
// fails on its own. Each file's line goes to err in the order given, as soon as every file
// before it is done, so a batch that is killed has logged what it finished. A progress bar on
// err when it is a terminal and there is more than one.
BatchResult convertAll(const Work& work, const ConvertOptions& options, const ConvertFlags& f,
                       std::ostream& err) {
  const unsigned threads = std::max(
      1u, std::min<unsigned>(f.jobs ? f.jobs : std::thread::hardware_concurrency(), work.size()));
  ProgressBar bar(err, work.size() > 1 && !f.quiet);
  // One map: a bar over its photons instead (a 100M-photon map takes seconds).
  ProgressBar single(err, work.size() == 1 && !f.quiet);
  ConvertOptions withProgress = options;
  if (single.on())
    withProgress.progress = [&single](uint64_t done, uint64_t total) {
      single.show(done, total, "photons");
    };
  std::atomic<size_t> nextJob{0};
  size_t done = 0;
  BatchResult result;
  std::vector<std::optional<std::string>> lines(work.size());  // unset: not finished
  size_t printed = 0;
  std::mutex io;
  auto worker = [&] {
    for (size_t j; (j = nextJob++) < work.size();) {
      const auto& [in, out] = work[j];
      const Result<ConvertReport> r = convertOne(in, out, withProgress, f.keepPaths);
      std::lock_guard lock(io);
      single.clear();
      if (r) {
        lines[j] = f.quiet ? std::string() : "povcodec: " + describe(in, out, *r, f.exact) + "\n";
        if (!r->fromExact) result.sources.insert(r->from);  // exact directions: no note
      } else {
        result.anyFailed = true;
        lines[j] = "povcodec: " + r.error().describe() + "\n";  // printed even with -q
      }
      ++done;
      if (printed < work.size() && lines[printed]) bar.clear();
      for (; printed < work.size() && lines[printed]; ++printed) err << *lines[printed];
      err << std::flush;
      bar.show(done, work.size());
    }
  };
  std::vector<std::thread> pool;
  // A thread that cannot be started (`ulimit -u`, a cgroup's pids.max) leaves its share to
  // the others: fewer threads, the same work.
  try {
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {
  }
  worker();
  for (auto& t : pool) t.join();
  bar.clear();
  return result;
}

int run(const ConvertFlags& f, std::ostream& /*out: the maps' bytes go to their files*/,
        std::ostream& err) {
  ConvertOptions options;
  options.to = f.to;
  options.read = f.read.options();
  options.legacyDecode = f.legacyDecode;
  options.encoder = f.encoder;
  options.durability = f.noSync ? Durability::none : Durability::sync;
  options.noClobber = f.noClobber;
  options.legacyTrailer = f.trailer;

  Work work;
  if (const int refused = planWork(f, &work, err); refused != kOk) return refused;
  std::optional<ExactDirections> exact;
  if (!f.exact.empty()) {
    if (!readExactOption(f.exact, &exact, err)) return kBadInput;
    options.exact = &*exact;
  }
  const BatchResult result = convertAll(work, options, f, err);
  if (const std::string note = precisionNote(result.sources, options.to); !note.empty())
    err << "povcodec: " << note << "\n";
  return result.anyFailed ? kBadInput : kOk;
}

}  // namespace

Command setupConvert(CLI::App& root) {
  auto f = std::make_shared<ConvertFlags>();
  CLI::App* app = root.add_subcommand(
      "convert",
      "Re-encode photon directions (legacy, FS264, tuned16, oct24), keeping record order, "
      "locations, "
      "colours "
      "and info bytes bit for bit. IN OUT, or IN... -o DIR. '-' is standard input or output. "
      "OUT appears whole or not at all: a regular OUT is written to a temporary file beside it "
      "and renamed over it, so it keeps its mode but becomes a new file (other hard links to "
      "the old OUT keep the old map); a symbolic link is written through to its target; a "
      "FIFO or device is written directly. An OUT that is the input is refused.");
  app->add_option("files", f->files, "IN OUT, or the inputs when -o DIR is given")->required();
  app->add_option("-o,--output-dir", f->outDir,
                  "Write each IN to DIR/basename(IN), creating DIR and its parents as mkdir -p "
                  "does; a batch in which two inputs would be written to one file, or an output "
                  "is an input, is refused before any work (exit 2). Each map's line is printed "
                  "in the order of the inputs, as soon as every map before it is done")
      ->type_name("DIR");
  app->add_flag("--keep-paths", f->keepPaths,
                "With -o DIR: write each IN to DIR/IN, creating IN's folders under DIR "
                "(d1/x.ph and d2/x.ph to DIR/d1/x.ph and DIR/d2/x.ph)");
  app->add_flag("-n,--no-clobber", f->noClobber, "Refuse an existing OUT (exit 3, OUT untouched)");
  addChoice(app, "--to", f->to, kSchemeWords, "Direction scheme to write")->required();
  app->add_option("--exact", f->exact,
                  "Exact-direction file of IN (POV-Ray's save_exact; format in docs/format.md): "
                  "write the map a POV-Ray with --to would have stored, every direction a fresh "
                  "encode of the exact one, every other byte of IN as it is; a file of another "
                  "map is refused (exit 3) and OUT not written. IN OUT only")
      ->type_name("FILE");
  f->read.add(app);
  addLegacyDecode(app, f->legacyDecode);
  addEncoder(app, f->encoder);
  app->add_option("-j,--jobs", f->jobs, "Parallel conversions (default: one per core)")
      ->check(CLI::Range(1u, 1024u));
  app->add_flag("--no-sync", f->noSync,
                "Do not wait for OUT to reach the disk (no fsync). Faster; OUT still appears "
                "whole or not at all to other programs, but an operating system crash soon "
                "after can leave it empty or damaged. For batches followed by one `sync`.");
  app->add_flag("--trailer", f->trailer,
                "With --to legacy: end OUT with povcodec's trailer (its body CRC lets povcodec "
                "check the map). Without it a legacy OUT is POV-Ray's own bytes; every other "
                "scheme always has the trailer");
  app->add_flag("-q,--quiet", f->quiet, "No per-file report on stderr (errors are still printed)");
  return {app, [f](std::ostream& out, std::ostream& err) { return run(*f, out, err); }};
}

}  // namespace povcodec::cli
