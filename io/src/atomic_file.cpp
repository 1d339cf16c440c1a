#include "gyronoise/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "gyronoise/core/error.hpp"

namespace gyronoise::io {

AtomicFile::AtomicFile(std::filesystem::path path, bool /*binary*/) : target_(resolve_output_target(path)) {
  if (target_.kind == OutputKind::replace)
    open_temporary();
  else
    open_stream();
  buffer_ = std::make_unique<FdStreamBuf>(fd_);
  out_ = std::make_unique<std::ostream>(buffer_.get());
}

void AtomicFile::open_temporary() {
  remove_stale_temporaries(target_.path);
  tmp_ = temporary_path_for(target_.path);
  registration_ = TemporaryRegistration(tmp_);
  ::unlink(tmp_.c_str());  // our own pid's leftover, if any (a pid is reused only after death)
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0)
    throw InputError(std::string("cannot create the output file: ") + std::strerror(errno) +
                         " (does the directory exist and is it writable?)",
                     {.source = target_.requested.string()});
  owns_fd_ = true;
  struct stat old {};
  if (::stat(target_.path.c_str(), &old) == 0) ::fchmod(fd_, old.st_mode & 07777);  // keep its permissions
}

void AtomicFile::open_stream() {
  if (target_.is_standard_output()) {
    std::cout.flush();  // what the tool already printed comes first
    fd_ = STDOUT_FILENO;
    return;
  }
  // No O_CREAT, no O_TRUNC: the FIFO or device exists and is written, never replaced.
  fd_ = ::open(target_.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd_ < 0)
    throw InputError(std::string("cannot open the output for writing: ") + std::strerror(errno),
                     {.source = target_.requested.string()});
  owns_fd_ = true;
}

AtomicFile::~AtomicFile() {
  if (owns_fd_) ::close(fd_);
  if (!committed_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFile::fail(int errno_value) const {
  throw OutputError(target_.is_standard_output() ? "standard output" : target_.requested.string(), errno_value);
}

void AtomicFile::finish() {
  if (finished_) return;
  out_->flush();
  if (!buffer_->flush_all()) fail(buffer_->error());
  if (!*out_) fail(EIO);
  if (owns_fd_) {
    // fsync before the rename: after a power loss the name must not point at an empty file.
    if (target_.kind == OutputKind::replace && ::fsync(fd_) != 0) fail(errno);
    const int rc = ::close(fd_);
    owns_fd_ = false;
    if (rc != 0 && errno != EINTR) fail(errno);
  }
  finished_ = true;
}

void AtomicFile::commit() {
  finish();
  if (target_.kind == OutputKind::replace) {
    if (::rename(tmp_.c_str(), target_.path.c_str()) != 0)
      throw InputError(std::string("cannot rename into place: ") + std::strerror(errno),
                       {.source = target_.requested.string()});
    registration_.release();
  }
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  AtomicFile file(path);
  file.stream() << content;
  file.commit();
}

}  // namespace gyronoise::io
