// A results folder (`run -o DIR`, `compare -o DIR`) owned by one process at a time, replaced
// as a whole.
//
// open():   checks DIR before any tracing (exit 2 on any problem): not "/", not a file, a
//           creatable and writable folder, empty or lightguide output; takes an exclusive
//           lock on DIR/.lightguide.lock (flock, released when the process ends however it
//           ends) and writes the holder's pid and command line into it, so a second run names
//           the holder; removes staging folders a killed run left behind.
// stage():  a fresh private folder DIR/.staging-XXXXXX (mkdtemp) where the run writes its
//           files; nobody else can plant links or files there.
// commit(): swaps the staged files in. summary.json is the commit record: the old one goes
//           first and the new one comes last, so at no moment does a summary.json sit beside
//           files of another run. Files the previous run wrote (DIR/.lightguide-files) that
//           this one did not are removed (a folder from before manifests: the files its
//           summary.json or comparison.csv names); other files (the user's own) stay. A
//           previous variant folder (compare) loses only what lightguide wrote in it (its
//           run's manifest, the variant spec, lightguide's bookkeeping) and goes when that
//           leaves it empty; with files of the user's it stays (kept()).
//           open() also refuses a folder inside one another lightguide holds (optimize's
//           run_NNN, compare's variants), unless that process is this one's parent.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lg {

class output_dir {
 public:
  // command: "run" or "compare", for the lock's holder text. keep: a file in DIR that may be
  // there without the folder looking like lightguide output (the spec a compare variant runs).
  static output_dir open(const std::string& dir, const std::string& holder,
                         const std::string& keep = "");
  output_dir(output_dir&& o) noexcept;
  output_dir& operator=(output_dir&&) = delete;
  output_dir(const output_dir&) = delete;
  ~output_dir();

  const std::string& path() const { return dir_; }
  // A new empty staging folder; replaces the previous one (removed).
  const std::string& stage();
  // Moves every entry of the staging folder into DIR as described above. in_place: entries
  // this run made in DIR itself (compare's variant folders, which their runs own); they are
  // kept and recorded. Throws std::runtime_error naming the file on failure; the
  // staged files are then removed and the previous results are left as they were, unless the
  // failure came part way through the swap (then no summary.json is left in DIR).
  void commit(const std::vector<std::string>& in_place = {});
  // Removes the staging folder (a run that fails before commit).
  void discard() noexcept;
  // True once a commit has begun replacing files (the old summary.json is gone): a failure
  // after that leaves part of the new run and no summary.json, not the previous results.
  bool swap_started() const { return swap_started_; }
  // Folders of the previous results that commit() did not remove because they hold files
  // lightguide did not write (one message each: the folder and those files).
  const std::vector<std::string>& kept() const { return kept_; }

 private:
  output_dir() = default;
  // A previous run's folder (compare's variant): removes what lightguide wrote there, then
  // the folder if nothing else is left; otherwise it stays, noted in kept_.
  void remove_lightguide_files(const std::filesystem::path& folder);
  std::vector<std::string> kept_;
  std::string dir_, staging_;
  int lock_fd_ = -1;
  bool swap_started_ = false;
};

// True when the folder's entries look like lightguide output (summary.json, comparison.csv,
// checkpoint.lgck or the lock file); empty folders count as well.
bool looks_like_output(const std::string& dir, const std::string& keep = "");

}  // namespace lg
