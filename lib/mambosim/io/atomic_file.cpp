#include <mambosim/io/atomic_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include <mambosim/io/io_error.h>
#include <mambosim/io/posix_file.h>

namespace mambosim {

AtomicFile::AtomicFile(std::string path, Durability durability)
    : path_(std::move(path)), tmp_(fmt::format("{}{}{}", path_, kTemporaryMarker, ::getpid())), durability_(durability) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) ThrowIoError("cannot write", tmp_);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::Write(const char* data, std::size_t size) { WriteAll(fd_, data, size, tmp_); }

void AtomicFile::SetMode(unsigned mode) {
  if (::fchmod(fd_, static_cast<mode_t>(mode)) != 0) ThrowIoError("cannot set the permissions of", tmp_);
}

void AtomicFile::WriteAt(std::size_t offset, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pwrite(fd_, bytes.data() + done, bytes.size() - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ThrowIoError("cannot write", tmp_);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::Commit() {
  const int fd = fd_;
  fd_ = -1;
  auto fail = [this](const std::string& what, const std::string& path) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    errno = err;
    ThrowIoError(what, path);
  };
  if (durability_ != Durability::kAtomic && ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    fail("cannot sync", tmp_);
  }
  if (::close(fd) != 0) fail("cannot write", tmp_);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail(fmt::format("cannot rename {} to", tmp_), path_);
  if (durability_ == Durability::kSyncFileAndDirectory)
    SyncDirectory(std::filesystem::path(path_).parent_path().string());
}

void WriteFileAtomic(const std::string& path, const std::string& content, Durability durability) {
  AtomicFile f(path, durability);
  f.Write(content);
  f.Commit();
}

void ReplaceFileAtomic(const std::string& path, const std::string& content, Durability durability) {
  std::error_code ec;
  const std::string target = std::filesystem::canonical(path, ec).string();  // through every link
  if (ec) throw IoError(fmt::format("cannot replace {}: {}", path, ec.message()), ec.value());
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) ThrowIoError("cannot replace", path);
  AtomicFile f(target, durability);
  f.SetMode(st.st_mode & 07777);
  f.Write(content);
  f.Commit();
}

}  // namespace mambosim
