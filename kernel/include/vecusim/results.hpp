// Result files of a run, written so that a failed or crashed run cannot pass for a good one:
// every file is written as ".<name>.partial" and renamed to its name by commit(). Opening
// the directory removes the summary of an earlier run first.
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vecusim {

class ResultFiles {
 public:
  /// Creates `dir` if needed; throws vecusim::Error (io_failed) when it cannot. Nothing in
  /// the folder is touched: a command writes its own files and removes only what it says.
  /// The folder is locked while this object lives (flock on `.vecusim.lock`, which names
  /// the holder's process id): a second command writing into it is refused with io_failed
  /// saying who holds it, instead of racing on the temporary names.
  explicit ResultFiles(std::filesystem::path dir);
  ~ResultFiles();
  ResultFiles(const ResultFiles&) = delete;
  ResultFiles& operator=(const ResultFiles&) = delete;

  const std::filesystem::path& dir() const noexcept { return dir_; }

  /// A new file in the directory, under its temporary name until commit().
  std::ofstream& open(std::string_view name);

  /// Writes a whole file at once (temporary name, then rename), for small files such as
  /// summary.json that are written last.
  void write_now(std::string_view name, std::string_view content);

  /// Hands what the open files buffer to the operating system (for a process that is about
  /// to end without commit()); never throws.
  void flush() noexcept;
  /// Closes every open file and gives it its final name; throws io_failed on a write error.
  void commit();

  /// Removes the file `name` of an earlier run now, if there is one (throws io_failed when
  /// it cannot): a run does so with summary.json first, so that an old summary never stands
  /// beside a run that has not ended.
  void discard(std::string_view name);

  /// Gives each of `names` whose temporary file another process left (a run that ended
  /// without commit(), see `vecusim run`'s supervision) its final name, text files cut
  /// after their last complete line; they count as written here.
  void adopt_partials(std::span<const std::string_view> names);
  /// Removes those of `names` that were neither opened nor written here: the files of an
  /// earlier run in the same folder that this run does not make, which a report or a
  /// comparison would otherwise take for this run's. Other files in the folder stay.
  void remove_unwritten(std::span<const std::string_view> names);

 private:
  struct File {
    std::string name;
    std::filesystem::path temp;
    std::unique_ptr<std::ofstream> stream;
  };
  std::filesystem::path dir_;
  int lock_fd_ = -1;
  std::vector<File> files_;
  std::vector<std::string> written_;  // by write_now()
};

}  // namespace vecusim
