#pragma once
/// A file written under a temporary name in its directory and renamed into place: an interrupted
/// write never leaves a truncated file under the final name. The project's one temp-then-rename
/// writer: outputs derived from other files are atomic; what a crash must not lose (a sweep's
/// journal and sweep.json, an updated baseline) is durable too.

#include <cstddef>
#include <string>

namespace mambosim {

/// How far Commit() goes beyond the atomic rename.
enum class Durability {
  kAtomic,                // rename only: a crash may lose the file, never truncate it
  kSyncFile,              // fsync the data before the rename
  kSyncFileAndDirectory,  // and fsync the directory after it, which makes the new name durable
};

/// What marks a file as an AtomicFile's temporary: `path` + kTemporaryMarker + pid. Distinctive, so
/// that removing stale temporaries (RemoveStaleTemporaries) never takes a user's `notes.tmp.2024`.
inline constexpr const char* kTemporaryMarker = ".mambosim-tmp.";

/// Writes go to `path`.mambosim-tmp.<pid>; Commit() closes it and renames it to `path`. Destroyed without
/// Commit() (an exception part way), it removes the temporary. Errors throw IoError (io/io_error.h)
/// naming the file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path, Durability durability = Durability::kAtomic);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const char* data, std::size_t size);
  void Write(const std::string& text) { Write(text.data(), text.size()); }
  /// Gives the file the permission bits `mode` (chmod), which it keeps when it is moved into place.
  void SetMode(unsigned mode);
  /// Overwrites bytes already written, at `offset` from the start (a header completed at the end).
  void WriteAt(std::size_t offset, const std::string& bytes);
  /// Closes the temporary (synced first, if durable) and moves it into place.
  void Commit();

 private:
  std::string path_, tmp_;
  Durability durability_;
  int fd_ = -1;
};

/// Write `content` to `path` atomically (an AtomicFile), as durably as asked.
void WriteFileAtomic(const std::string& path, const std::string& content,
                     Durability durability = Durability::kAtomic);

/// Replace the contents of the existing file `path` atomically, as it is a file the user keeps (a
/// baseline): a symbolic link stays a link and its target is replaced, and the file keeps its
/// permission bits (a 0600 or 0444 file does not become 0644).
void ReplaceFileAtomic(const std::string& path, const std::string& content,
                       Durability durability = Durability::kAtomic);

}  // namespace mambosim
