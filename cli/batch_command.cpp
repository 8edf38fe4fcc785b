// `fdtess batch`: find the inputs, run a child per input, relay, count, summarise.
#include "batch_command.h"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "batch_inputs.h"
#include "child_process.h"
#include "commands.h"
#include "interrupts.h"
#include "out/mesh_writer.h"
#include "out/output_file.h"
#include "progress_bar.h"
#include "tessellate_options.h"
#include "util/error.h"

namespace fdtess::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How often the loop wakes without a message, to redraw the bar and notice an interrupt.
constexpr int kPollMilliseconds = 100;

enum class Outcome { kConverted, kFailed, kSkipped, kInterrupted };

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kConverted: return "converted";
    case Outcome::kFailed: return "failed";
    case Outcome::kSkipped: return "skipped";
    case Outcome::kInterrupted: return "interrupted";
  }
  return "?";
}

// A child at work on one job.
struct Running {
  const BatchJob* job = nullptr;
  Child child;
  std::string pending;     // stderr bytes after the last newline
  std::string last_error;  // its last "fdtess: " line, for --stats
  nlohmann::ordered_json stats;    // its --stats line
  Clock::time_point start;
};

class Batch {
 public:
  Batch(const BatchOptions& options, std::size_t total)
      : options_(options),
        bar_("inputs", progress_enabled(options.tessellate.progress)),
        program_(own_executable()),
        total_(total) {}

  void run(const std::vector<BatchJob>& jobs);
  int finish();

 private:
  void start(const BatchJob& job);
  void launch(const BatchJob& job);
  void read_from(Running& r);
  void line_from(Running& r, const std::string& line);
  void ended(Running& r);
  void record(const BatchJob& job, Outcome outcome, const nlohmann::ordered_json& stats = {},
              int exit_code = 0, const std::string& error = "");
  void message(const std::string& line);
  void wait_for_children();
  std::vector<std::string> child_arguments(const BatchJob& job) const;

  const BatchOptions& options_;
  ProgressBar bar_;
  std::string program_;
  std::size_t total_;
  std::vector<std::unique_ptr<Running>> running_;
  std::size_t counts_[4] = {};
  std::size_t done_ = 0;  // converted, failed or skipped
  bool stopping_ = false;
};

std::string seconds_since(Clock::time_point since) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s",
                std::chrono::duration<double>(Clock::now() - since).count());
  return text;
}

// What a child killed by a signal leaves of its output: the temporaries of OutputFile
// (out/output_file.h), NAME.tmp.XXXXXX, and for .gltf those of its NAME.bin, NAME-1.bin, ...
void remove_leftovers(const std::string& output) {
  const fs::path path(output);
  const std::string name = path.filename().string(), stem = path.stem().string();
  auto is_part = [&](const std::string& base) {
    if (base == name || base == stem + ".bin") return true;
    const std::string head = stem + "-", tail = ".bin";
    if (base.size() <= head.size() + tail.size() || base.rfind(head, 0) != 0 ||
        base.compare(base.size() - tail.size(), tail.size(), tail) != 0)
      return false;
    const std::string digits = base.substr(head.size(), base.size() - head.size() - tail.size());
    return digits.find_first_not_of("0123456789") == std::string::npos;
  };
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(path.parent_path().empty() ? "." : path.parent_path(), ec)) {
    const std::string file = entry.path().filename().string();
    const std::size_t at = file.rfind(".tmp.");
    if (at != std::string::npos && file.size() == at + 5 + 6 && is_part(file.substr(0, at)))
      fs::remove(entry.path(), ec);
  }
}

// A path that could read as an option gets "./" in front.
std::string as_operand(const std::string& path) { return path.rfind('-', 0) == 0 ? "./" + path : path; }

void Batch::message(const std::string& line) {
  bar_.clear();
  std::cerr << line << "\n" << std::flush;
}

std::vector<std::string> Batch::child_arguments(const BatchJob& job) const {
  std::vector<std::string> args = {"tessellate", "--output=" + job.output, "--threads=1",
                                   "--no-progress"};
  if (options_.tessellate.format.empty()) args.push_back("--format=glb");
  args.insert(args.end(), options_.child_arguments.begin(), options_.child_arguments.end());
  args.push_back("--");
  args.push_back(as_operand(job.input));
  return args;
}

void Batch::record(const BatchJob& job, Outcome outcome, const nlohmann::ordered_json& stats,
                   int exit_code, const std::string& error) {
  ++counts_[static_cast<int>(outcome)];
  if (outcome != Outcome::kInterrupted) ++done_;  // an interrupted input is still to do
  if (!options_.tessellate.stats) return;
  nlohmann::ordered_json j = {{"input", job.input}, {"output", job.output}, {"status", outcome_name(outcome)}};
  if (outcome == Outcome::kFailed || outcome == Outcome::kInterrupted) {
    j["exit_code"] = exit_code;
    j["error"] = error;
  }
  if (stats.is_object()) j.update(stats);
  std::cout << j.dump() << "\n" << std::flush;
}

void Batch::start(const BatchJob& job) {
  if (!job.error.empty()) {
    message("fdtess: " + job.error);
    record(job, Outcome::kFailed, {}, static_cast<int>(ExitCode::kInputError), job.error);
    return;
  }
  std::error_code ec;
  if (options_.skip_existing && fs::exists(job.output, ec)) {
    if (options_.tessellate.verbose) message("fdtess: skipped " + job.input + ": " + job.output + " exists");
    record(job, Outcome::kSkipped);
    return;
  }
  fs::create_directories(fs::path(job.output).parent_path(), ec);
  if (ec) {
    const std::string error = fs::path(job.output).parent_path().string() + ": " + ec.message();
    message("fdtess: " + error);
    record(job, Outcome::kFailed, {}, static_cast<int>(ExitCode::kOutputError), error);
    return;
  }
  launch(job);
}

void Batch::launch(const BatchJob& job) {
  auto r = std::make_unique<Running>();
  r->job = &job;
  r->start = Clock::now();
  try {
    r->child = spawn_child(program_, child_arguments(job));
  } catch (const OutputError& e) {
    message(std::string("fdtess: ") + job.input + ": " + e.what());
    record(job, Outcome::kFailed, {}, static_cast<int>(ExitCode::kOutputError), e.what());
    return;
  }
  if (options_.tessellate.verbose) message("fdtess: " + job.input + " -> " + job.output);
  running_.push_back(std::move(r));
}

void Batch::line_from(Running& r, const std::string& line) {
  if (stopping_ && line == "fdtess: interrupted") return;  // the summary says it once
  if (options_.tessellate.stats && !line.empty() && line[0] == '{') {
    r.stats = nlohmann::ordered_json::parse(line, nullptr, false);
    if (!r.stats.is_discarded()) return;
  }
  if (line.rfind("fdtess: ", 0) == 0 && line.rfind("fdtess: warning: ", 0) != 0)
    r.last_error = line.substr(8);
  message(line);
}

void Batch::read_from(Running& r) {
  char buffer[4096];
  const ssize_t n = ::read(r.child.stderr_fd, buffer, sizeof buffer);
  if (n < 0 && errno == EINTR) return;
  if (n <= 0) {
    ::close(r.child.stderr_fd);
    r.child.stderr_fd = -1;
    return;
  }
  r.pending.append(buffer, static_cast<std::size_t>(n));
  for (std::size_t nl; (nl = r.pending.find('\n')) != std::string::npos;) {
    line_from(r, r.pending.substr(0, nl));
    r.pending.erase(0, nl + 1);
  }
}

// The child closed its stderr: collect its status and count the job.
void Batch::ended(Running& r) {
  if (!r.pending.empty()) line_from(r, r.pending);
  int signal = 0;
  const int code = wait_child(r.child.pid, &signal);
  const BatchJob& job = *r.job;
  if (code == 0) {
    if (options_.tessellate.verbose)
      message("fdtess: converted " + job.input + " (" + seconds_since(r.start) + ")");
    record(job, Outcome::kConverted, r.stats);
    return;
  }
  if (stopping_ && (code == static_cast<int>(ExitCode::kInterrupted) || signal == SIGTERM)) {
    record(job, Outcome::kInterrupted, {}, code, "interrupted");
    return;
  }
  std::string error = r.last_error;
  if (signal) {
    remove_leftovers(job.output);
    error = job.input + ": killed by signal " + std::to_string(signal) + " (" +
            ::strsignal(signal) + (signal == SIGKILL ? "; out of memory?" : "") + ")";
    message("fdtess: " + error);
  } else if (error.empty()) {
    error = job.input + ": failed with exit status " + std::to_string(code);
    message("fdtess: " + error);
  }
  record(job, Outcome::kFailed, {}, code, error);
}

void Batch::wait_for_children() {
  std::vector<pollfd> fds;
  for (const auto& r : running_) fds.push_back({r->child.stderr_fd, POLLIN, 0});
  const int ready = ::poll(fds.data(), fds.size(), kPollMilliseconds);
  if (interrupted() && !stopping_) {
    stopping_ = true;
    for (const auto& r : running_) ::kill(r->child.pid, SIGTERM);
  }
  if (ready <= 0) return;
  for (std::size_t k = 0; k < fds.size(); ++k)
    if (fds[k].revents) read_from(*running_[k]);
  for (auto it = running_.begin(); it != running_.end();) {
    if ((*it)->child.stderr_fd >= 0) {
      ++it;
      continue;
    }
    ended(**it);
    it = running_.erase(it);
  }
}

void Batch::run(const std::vector<BatchJob>& jobs) {
  if (options_.tessellate.verbose)
    message("fdtess: batch: " + std::to_string(jobs.size()) + " inputs, " +
            std::to_string(options_.jobs) + " at once");
  std::size_t next = 0;
  for (;;) {
    while (!stopping_ && next < jobs.size() && running_.size() < std::size_t(options_.jobs))
      start(jobs[next++]);
    bar_.update(done_, total_);
    if (running_.empty() && (stopping_ || next == jobs.size())) break;
    if (running_.empty()) continue;
    wait_for_children();
    if (interrupted()) stopping_ = true;
  }
}

int Batch::finish() {
  bar_.finish();
  const auto count = [this](Outcome o) { return counts_[static_cast<int>(o)]; };
  std::string summary = std::to_string(count(Outcome::kConverted)) + " converted, " +
                        std::to_string(count(Outcome::kFailed)) + " failed, " +
                        std::to_string(count(Outcome::kSkipped)) + " skipped";
  if (stopping_) {
    summary += ", " + std::to_string(total_ - done_) + " not done";
    std::cerr << "fdtess: batch interrupted: " << summary << "\n";
    return static_cast<int>(ExitCode::kInterrupted);
  }
  std::cerr << "fdtess: batch: " << summary << "\n";
  return static_cast<int>(count(Outcome::kFailed) ? ExitCode::kInputError : ExitCode::kOk);
}

}  // namespace

int run_batch(const BatchOptions& options) {
  const OutputFormat format =
      options.tessellate.format.empty() ? OutputFormat::kGlb : parse_output_format(options.tessellate.format);
  const std::vector<BatchJob> jobs =
      find_batch_jobs(options.inputs, options.out_dir, std::string(".") + output_format_name(format));
  if (jobs.empty()) throw InputError("batch", "", "no .obj, .gltf or .glb file in the inputs");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw OutputError(options.out_dir + ": " + ec.message());
  ignore_sigpipe();
  catch_interrupts();
  Batch batch(options, jobs.size());
  batch.run(jobs);
  return batch.finish();
}

Command add_batch_command(CLI::App& parent) {
  struct State {
    BatchOptions options;
    TessellateFlags flags;
    CLI::App* shared = nullptr;
  };
  auto state = std::make_shared<State>();
  BatchOptions& o = state->options;
  o.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* app = parent.add_subcommand(
      "batch", "Tessellate many inputs into a folder, several at once, each in its own process");
  app->add_option("INPUT", o.inputs, "Input files, and folders searched for .obj, .gltf and .glb")
      ->required();
  app->add_option("--out-dir", o.out_dir,
                  "Folder for the outputs, which keep the inputs' relative names with the new "
                  "extension")
      ->required();
  app->add_option("-j,--jobs", o.jobs, "Inputs tessellated at once (default: the number of cores)")
      ->check(CLI::Range(1, kMaxThreads));
  app->add_flag("--skip-existing", o.skip_existing,
                "Skip an input whose output exists (counted as skipped), to resume a batch");
  add_report_options(*app, state->flags.options.verbose, state->flags.options.progress);
  state->shared = &add_tessellate_options(*app, state->flags);
  return {app, [state] {
            BatchOptions options = state->options;
            options.tessellate = resolve(state->flags);
            options.child_arguments = given_arguments(*state->shared);
            return run_batch(options);
          }};
}

}  // namespace fdtess::cli
