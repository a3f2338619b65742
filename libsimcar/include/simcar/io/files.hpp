#pragma once
/// \file files.hpp
/// Output files written whole or not at all: under a temporary name (path + ".tmp"), renamed
/// into place when complete. A failure (or a kill) leaves no file under the final name.

#include <fstream>
#include <string>

namespace simcar::io {

/// Writes `content` to `path` whole. Throws InputError naming the path when it cannot.
void write_file_whole(const std::string& path, const std::string& content);

/// A streamed output file: written to path + ".tmp", renamed by commit(); removed if
/// destroyed uncommitted.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ofstream& stream() { return out_; }
  /// Closes and renames into place; throws InputError if writing failed.
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace simcar::io
