// povcodec convert: re-encode the directions of one map (IN OUT) or many (IN... -o DIR).
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <system_error>
#include <thread>

#include "batch_plan.h"
#include "commands.h"
#include "options.h"
#include "povcodec/format/convert.h"
#include "truth_file.h"

namespace povcodec::cli {

namespace {

struct ConvertFlags {
  std::vector<std::string> files;
  std::string outDir;
  std::string to;
  std::string exact;
  ReadFlags read;
  LegacyDecode legacyDecode = LegacyDecode::centre;
  Fs264Encoder encoder = Fs264Encoder::nearest;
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

int run(const ConvertFlags& f) {
  ConvertOptions options;
  options.to = kSchemeNames.at(f.to);
  options.read = f.read.options();
  options.legacyDecode = f.legacyDecode;
  options.encoder = f.encoder;
  options.durability = f.noSync ? Durability::none : Durability::sync;
  options.noClobber = f.noClobber;
  options.legacyTrailer = f.trailer;

  // Pairs of (input, output).
  std::vector<std::pair<std::string, std::string>> work;
  if (f.outDir.empty()) {
    if (f.files.size() != 2) {
      std::cerr
          << "povcodec: convert takes IN OUT, or IN... -o DIR (see povcodec convert --help)\n";
      return kUsage;
    }
    if (f.files[1].empty()) {
      std::cerr << "povcodec: OUT is an empty name (see povcodec convert --help)\n";
      return kUsage;
    }
    work.emplace_back(f.files[0], f.files[1]);
  } else if (!f.exact.empty()) {
    std::cerr << "povcodec: --exact belongs to one map: convert IN OUT --exact FILE\n";
    return kUsage;
  } else {
    std::error_code ec;
    if (!std::filesystem::is_directory(f.outDir, ec)) {
      std::cerr << "povcodec: " << f.outDir << ": output folder does not exist\n";
      return kBadInput;
    }
    for (const auto& in : f.files) {
      if (in == "-") {
        std::cerr << "povcodec: -: standard input cannot be converted into a folder\n";
        return kUsage;
      }
    }
    // Before any work: a batch with two inputs for one output, or an output over an input,
    // is refused whole (nothing written).
    BatchPlan plan = planBatch(f.files, f.outDir, f.keepPaths);
    for (const std::string& line : plan.clashes) std::cerr << "povcodec: " << line << "\n";
    if (!plan.clashes.empty()) return kUsage;
    for (auto& job : plan.jobs) work.emplace_back(std::move(job.in), std::move(job.out));
  }
  if (f.keepPaths && f.outDir.empty()) {
    std::cerr << "povcodec: --keep-paths needs -o DIR\n";
    return kUsage;
  }

  std::optional<ExactDirections> exact;
  if (!f.exact.empty()) {
    if (!readExactOption(f.exact, &exact)) return kBadInput;
    options.exact = &*exact;
  }

  // Batch conversions run on every core; each file succeeds or fails on its own.
  const unsigned threads = std::max(
      1u, std::min<unsigned>(f.jobs ? f.jobs : std::thread::hardware_concurrency(), work.size()));
  const bool progress = work.size() > 1 && !f.quiet && ::isatty(STDERR_FILENO);
  std::atomic<size_t> nextJob{0};
  std::atomic<size_t> done{0};
  std::atomic<bool> anyFailed{false};
  std::vector<std::string> lines(work.size());
  std::set<DirectionScheme> sources;  // of the maps converted
  std::mutex io;
  auto worker = [&] {
    for (size_t j; (j = nextJob++) < work.size();) {
      const auto& [in, out] = work[j];
      Result<ConvertReport> r = fail(out, "not converted");
      try {
        std::error_code ec;
        const auto parent = std::filesystem::path(out).parent_path();
        if (f.keepPaths && !parent.empty()) std::filesystem::create_directories(parent, ec);
        r = ec ? fail(parent.string(), "cannot create the folder: " + ec.message())
               : convertMap(in, out, options);
      } catch (const std::exception& e) {  // out of memory: this file fails, not the batch
        r = fail(out, std::string("internal error: ") + e.what());
      }
      std::lock_guard lock(io);
      if (r) {
        lines[j] = describe(in, out, *r, f.exact);
        if (!r->fromExact) sources.insert(r->from);  // exact directions: no note
      } else {
        anyFailed = true;
        lines[j] = "error: " + r.error().describe();
      }
      ++done;
      if (progress) {
        const int width = 40;
        const int filled = static_cast<int>(width * done / work.size());
        std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
                  << done << "/" << work.size() << std::flush;
      }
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
  if (progress) std::cerr << "\r\033[K";
  // Reports in the order the files were given, whatever order the threads finished in.
  for (const auto& line : lines) {
    if (line.rfind("error: ", 0) == 0)
      std::cerr << "povcodec: " << line.substr(7) << "\n";
    else if (!f.quiet)
      std::cerr << "povcodec: " << line << "\n";
  }
  if (const std::string note = precisionNote(sources, options.to); !note.empty())
    std::cerr << "povcodec: " << note << "\n";
  return anyFailed ? kBadInput : kOk;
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
                  "Write each IN to DIR/basename(IN); a batch in which two inputs would be "
                  "written to one file, or an output is an input, is refused before any work "
                  "(exit 2)");
  app->add_flag("--keep-paths", f->keepPaths,
                "With -o DIR: write each IN to DIR/IN, creating IN's folders under DIR "
                "(d1/x.ph and d2/x.ph to DIR/d1/x.ph and DIR/d2/x.ph)");
  app->add_flag("-n,--no-clobber", f->noClobber, "Refuse an existing OUT (exit 3, OUT untouched)");
  app->add_option("--to", f->to, "Direction scheme to write")
      ->required()
      ->check(CLI::IsMember(schemeNames()));
  app->add_option("--exact", f->exact,
                  "Exact-direction file of IN (POV-Ray's save_exact; format in the README): "
                  "write the map a POV-Ray with --to would have stored, every direction a fresh "
                  "encode of the exact one, every other byte of IN as it is; a file of another "
                  "map is refused (exit 3) and OUT not written. IN OUT only");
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
  return {app, [f] { return run(*f); }};
}

}  // namespace povcodec::cli
