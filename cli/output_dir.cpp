#include "cli/output_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "analysis/results.h"
#include "lightguide/design.h"

namespace lg {

namespace {

namespace fs = std::filesystem;

constexpr const char* lock_name = ".lightguide.lock";
constexpr const char* manifest_name = ".lightguide-files";
constexpr const char* staging_prefix = ".staging-";
// Written last and removed first: their presence says the folder holds one whole run.
constexpr const char* records[] = {"summary.json", "comparison.csv"};

bool is_ours(const std::string& name) {
  return name == lock_name || name == manifest_name || name.rfind(staging_prefix, 0) == 0;
}

bool is_record(const std::string& name) {
  return std::find(std::begin(records), std::end(records), name) != std::end(records);
}

// A manifest entry is a plain name in DIR; anything else (a damaged or planted manifest) is
// ignored rather than followed.
bool plain_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos &&
         n.find('\0') == std::string::npos;
}

// A folder written before manifests existed: what its summary.json (a run) or comparison.csv
// (a compare) says it wrote.
std::set<std::string> names_from_records(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(dir / "summary.json", ec))) {
    try {
      std::ifstream in(dir / "summary.json");
      const nlohmann::json s = nlohmann::json::parse(in);
      if (!s.is_object() || !s.contains("ledger") || !s.contains("solver")) return names;  // not ours
      names = {"summary.json", "report.html", "timing.json"};
      if (s.contains("detectors") && s["detectors"].is_object())
        for (const auto& [id, _] : s["detectors"].items())
          for (const char* suffix : {".csv", "_profile.csv", "_grid.csv", ".exr"}) names.insert(id + suffix);
      if (s.contains("cameras") && s["cameras"].is_object())
        for (const auto& [id, _] : s["cameras"].items())
          for (const char* suffix : {".csv", ".exr", ".png"}) names.insert(id + suffix);
    } catch (const std::exception&) {
      names.clear();
    }
  } else if (fs::is_regular_file(fs::symlink_status(dir / "comparison.csv", ec))) {
    names = {"comparison.csv", "report.html"};
    std::ifstream in(dir / "comparison.csv");
    bool header = true;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      if (header) {
        header = false;
        continue;
      }
      names.insert(line.substr(0, line.find(',')));  // the run's folder
    }
  }
  std::set<std::string> plain;
  for (const auto& n : names)
    if (plain_name(n) && !is_ours(n)) plain.insert(n);
  return plain;
}

std::set<std::string> read_manifest(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir / manifest_name, ec))) return names_from_records(dir);
  if (!fs::is_regular_file(fs::symlink_status(dir / manifest_name, ec))) return names;
  std::ifstream in(dir / manifest_name);
  for (std::string line; std::getline(in, line);)
    if (plain_name(line) && !is_ours(line)) names.insert(line);
  return names;
}

void write_manifest(const fs::path& dir, const std::set<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += n + "\n";
  write_file_atomic((dir / manifest_name).string(), text);
}

[[noreturn]] void fail(const std::string& dir, const std::string& what) {
  throw spec_error(dir + ": " + what);
}

// A summary.json of lightguide's: a JSON object with a ledger and a solver entry (someone
// else's file of that name does not make a folder ours to replace).
bool lightguide_summary(const fs::path& p);

}  // namespace

void output_dir::remove_lightguide_files(const fs::path& folder) {
  // What the run there wrote (its manifest, or for an older folder the files its summary.json
  // names), lightguide's own bookkeeping, and the variant spec compare put there.
  std::error_code ec;
  std::set<std::string> names = read_manifest(folder);
  names.insert({manifest_name, lock_name, "checkpoint.lgck", "spec.json"});
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().filename().string().rfind(staging_prefix, 0) == 0) names.insert(e.path().filename().string());
  for (const std::string& n : names) {
    const fs::path q = folder / n;
    const fs::file_status st = fs::symlink_status(q, ec);
    if (fs::is_directory(st) && n.rfind(staging_prefix, 0) == 0) fs::remove_all(q, ec);
    else if (fs::is_regular_file(st) || fs::is_symlink(st)) fs::remove(q, ec);
  }
  // Empty now: gone. Anything left is not lightguide's: the folder stays with it.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(folder, ec)) left.push_back(e.path().filename().string());
  if (left.empty()) {
    fs::remove(folder, ec);
    return;
  }
  std::sort(left.begin(), left.end());
  std::string list;
  for (size_t i = 0; i < left.size() && i < 5; ++i) list += (i ? ", " : "") + left[i];
  if (left.size() > 5) list += ", ...";
  kept_.push_back(folder.string() + ": kept, it holds files lightguide did not write (" + list + ")");
}

namespace {

bool lightguide_summary(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(p, ec)) || fs::file_size(p, ec) > (64u << 20)) return false;
  std::ifstream in(p);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("ledger") && j.contains("solver");
}

}  // namespace

bool looks_like_output(const std::string& dir, const std::string& keep) {
  std::error_code ec;
  bool any = false;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n == keep) continue;
    if (is_ours(n) || n == "comparison.csv" || n == "checkpoint.lgck") return true;
    if (n == "summary.json" && lightguide_summary(e.path())) return true;
    any = true;
  }
  return !any;
}

output_dir output_dir::open(const std::string& dir, const std::string& holder,
                            const std::string& keep) {
  if (dir.empty()) throw spec_error("-o: the results folder is empty");
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(fs::absolute(dir), ec);
  if (!ec && abs == abs.root_path())
    fail(dir, "refusing to write results into the root folder; choose a folder of its own");
  const fs::file_status st = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    fail(dir, "cannot create the results folder: " + ec.message());
  if (fs::exists(st) && !fs::is_directory(st))
    fail(dir, "is a file, not a folder; choose a folder for the results");
  if (!fs::exists(st)) {
    fs::create_directories(dir, ec);
    if (ec) fail(dir, "cannot create the results folder: " + ec.message());
  } else if (!looks_like_output(dir, keep)) {
    fail(dir, "is not empty and does not look like lightguide output (no summary.json); "
              "choose an empty or new folder, so that no file of yours is replaced");
  }

  // A folder inside one that another lightguide holds (optimize's run_NNN, compare's variant
  // folders) belongs to that process: only the runs it starts itself may write there.
  {
    const fs::path parent = fs::absolute(dir).lexically_normal().parent_path();
    const int fd = ::open((parent / lock_name).c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd >= 0) {
      std::string who;
      if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {
        char buf[512] = {};
        const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
        who = n > 0 ? std::string(buf, size_t(n)) : "another process";
        while (!who.empty() && (who.back() == '\n' || who.back() == '\r')) who.pop_back();
      }
      ::close(fd);  // releases a shared lock taken to look
      long pid = -1;
      if (!who.empty() && std::sscanf(who.c_str(), "pid %ld", &pid) == 1 && pid == long(::getppid())) who.clear();
      if (!who.empty())
        fail(dir, "lies in " + parent.string() + ", which another lightguide is using (" + who +
                      "); its folders are that process's: wait for it or choose another folder");
    }
  }

  output_dir o;
  o.dir_ = dir;
  const std::string lock = (fs::path(dir) / lock_name).string();
  o.lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (o.lock_fd_ < 0) fail(dir, std::string("cannot write in the results folder: ") + std::strerror(errno));
  if (::flock(o.lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[512] = {};
    const ssize_t n = ::pread(o.lock_fd_, buf, sizeof buf - 1, 0);
    std::string who = n > 0 ? std::string(buf, size_t(n)) : "another process";
    while (!who.empty() && (who.back() == '\n' || who.back() == '\r')) who.pop_back();
    fail(dir, "in use by another lightguide (" + who + "); wait for it or choose another folder");
  }
  const std::string text = "pid " + std::to_string(::getpid()) + ": " + holder + "\n";
  if (::ftruncate(o.lock_fd_, 0) != 0 || ::pwrite(o.lock_fd_, text.data(), text.size(), 0) < 0)
    fail(dir, std::string("cannot write in the results folder: ") + std::strerror(errno));
  // Staging folders of a run that was killed: nobody else holds the lock, so they are stale.
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(staging_prefix, 0) == 0) fs::remove_all(e.path(), ec);
  o.stage();  // proves the folder writable before any tracing
  return o;
}

output_dir::output_dir(output_dir&& o) noexcept
    : dir_(std::move(o.dir_)), staging_(std::move(o.staging_)), lock_fd_(o.lock_fd_),
      swap_started_(o.swap_started_) {
  o.lock_fd_ = -1;
  o.staging_.clear();
}

output_dir::~output_dir() {
  discard();
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock; the file stays (no unlink race)
}

const std::string& output_dir::stage() {
  discard();
  std::string tmpl = (fs::path(dir_) / (std::string(staging_prefix) + "XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr)
    fail(dir_, std::string("cannot write in the results folder: ") + std::strerror(errno));
  staging_ = tmpl;
  return staging_;
}

void output_dir::discard() noexcept {
  if (staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  staging_.clear();
}

void output_dir::commit(const std::vector<std::string>& in_place) {
  if (staging_.empty()) throw std::logic_error("output_dir::commit without a staging folder");
  const fs::path dir(dir_), staged(staging_);
  std::set<std::string> fresh;
  for (const auto& e : fs::directory_iterator(staged)) fresh.insert(e.path().filename().string());
  const std::set<std::string> old = read_manifest(dir);
  std::set<std::string> now = fresh;  // what DIR holds of this run once committed
  for (const auto& n : in_place)
    if (plain_name(n) && !is_ours(n)) now.insert(n);
  std::set<std::string> both = old;
  both.insert(now.begin(), now.end());
  try {
    write_manifest(dir, both);  // a crash from here on leaves every file named somewhere
    std::error_code ec;
    swap_started_ = true;
    for (const char* r : records) fs::remove(dir / r, ec);
    const auto move_in = [&](const std::string& n) {
      std::error_code e;
      fs::rename(staged / n, dir / n, e);
      if (e) throw std::runtime_error((dir / n).string() + ": cannot write: " + e.message());
    };
    for (const auto& n : fresh)
      if (!is_record(n)) move_in(n);
    for (const auto& n : old) {
      if (now.count(n)) continue;
      const fs::path p = dir / n;
      const fs::file_status s = fs::symlink_status(p, ec);
      if (fs::is_directory(s)) {
        if (looks_like_output(p.string(), "spec.json")) remove_lightguide_files(p);
      } else if (fs::exists(s)) {
        fs::remove(p, ec);
      }
    }
    write_manifest(dir, now);
    for (const auto& n : fresh)
      if (is_record(n)) move_in(n);
  } catch (...) {
    discard();
    throw;
  }
  discard();
}

}  // namespace lg
