// SPDX-License-Identifier: Apache-2.0
// output_file.cpp — see output_file.hpp.
#include "cabsusp/plant/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "cabsusp/plant/errors.hpp"

namespace cabsusp::plant {

namespace fs = std::filesystem;

namespace {
// The directory a path is in ("." for a bare name; trailing slashes do not count).
fs::path parent_of(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? fs::path(".") : p;
}

// What a file that exists and is not a regular file is, for the message refusing it.
const char* kind_of(mode_t m) {
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISBLK(m)) return "a block device";
  return "not a regular file";
}
}  // namespace

OutputFile::OutputFile(std::string path, std::size_t auto_flush_bytes)
    : path_(std::move(path)), target_(path_), auto_flush_bytes_(auto_flush_bytes),
      fp_(nullptr, &std::fclose) {
  if (path_.empty()) throw InputError("empty output file name");
  std::error_code ec;
  // A link is kept and the file it names (which may not exist yet) replaced, as a shell's >
  // would write it.
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target_, ec)); ++hops) {
    const fs::path to = fs::read_symlink(target_, ec);
    if (ec || hops == 40) {
      throw InputError(path_ + ": cannot follow the symbolic link: " + (ec ? ec.message() : "a loop"));
    }
    target_ = to.is_absolute() ? to.string() : (parent_of(target_) / to).string();
  }
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw InputError(path_ + ": is a directory, not a file");
    // A device or FIFO cannot be replaced by a rename without destroying it: written as it is.
    direct_ = S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode);
    if (!direct_ && !S_ISREG(st.st_mode)) {
      throw InputError(path_ + ": is " + kind_of(st.st_mode) +
                       " (an output is a regular file, a character device or a FIFO)");
    }
  }
  const fs::path dir = parent_of(target_);
  if (!fs::is_directory(dir, ec)) {
    throw InputError(path_ + ": directory " + dir.string() +
                     (fs::exists(dir, ec) ? " is not a directory" : " does not exist (it is not created)"));
  }
  partial_ = direct_ ? target_ : target_ + kPartialSuffix;
  fp_.reset(std::fopen(partial_.c_str(), "w"));
  if (!fp_) throw InputError(path_ + ": cannot write " + partial_ + ": " + std::strerror(errno));
  std::setvbuf(fp_.get(), nullptr, _IONBF, 0);  // buffer_ is the buffer: one write per flush
}

OutputFile::~OutputFile() {
  try {
    flush();  // errors were reported by flush() if the user called it; here only what is left
  } catch (const RunError&) {
  }
}

void OutputFile::fail(const std::string& what) const { throw RunError(partial_ + ": " + what); }

void OutputFile::write(const char* data, std::size_t n) {
  if (!fp_) fail("write after commit");
  if (failed_) fail("write after a write error");
  buffer_.append(data, n);
  if (auto_flush_bytes_ != 0 && buffer_.size() >= auto_flush_bytes_) flush();
}

void OutputFile::flush() {
  if (!fp_ || failed_ || buffer_.empty()) return;
  const std::size_t n = std::fwrite(buffer_.data(), 1, buffer_.size(), fp_.get());
  if (n != buffer_.size() || std::ferror(fp_.get())) {
    std::string why = std::string("write error: ") + std::strerror(errno);
    // The part of the buffer that went out may end mid-record: cut it off again.
    failed_ = true;
    buffer_.clear();
    if (!direct_ && ::ftruncate(::fileno(fp_.get()), static_cast<off_t>(written_)) != 0) {
      why += std::string(" (and cannot cut it back to its last whole record: ") + std::strerror(errno) + ")";
    }
    fail(why);
  }
  written_ += n;
  buffer_.clear();
}

void OutputFile::stop_at(std::size_t size) {
  if (!fp_) return;
  failed_ = true;
  buffer_.clear();
  if (direct_ || size >= written_) return;
  if (::ftruncate(::fileno(fp_.get()), static_cast<off_t>(size)) != 0) {
    fail(std::string("cannot cut back to ") + std::to_string(size) + " bytes: " + std::strerror(errno));
  }
  written_ = size;
}

bool OutputFile::seekable() const { return fp_ && ::lseek(::fileno(fp_.get()), 0, SEEK_CUR) >= 0; }

void OutputFile::overwrite(std::size_t offset, const char* data, std::size_t n) {
  if (!fp_) fail("write after commit");
  const ssize_t w = ::pwrite(::fileno(fp_.get()), data, n, static_cast<off_t>(offset));
  if (w < 0 || static_cast<std::size_t>(w) != n) {
    fail(std::string("write error: ") + (w < 0 ? std::strerror(errno) : "short write"));
  }
}

void OutputFile::commit() {
  if (committed_) return;
  if (failed_) fail("not renamed: its output was cut short");
  flush();
  std::FILE* f = fp_.release();
  if (std::fclose(f) != 0) fail(std::string("close: ") + std::strerror(errno));
  if (!direct_ && std::rename(partial_.c_str(), target_.c_str()) != 0) {
    fail("cannot rename to " + target_ + ": " + std::strerror(errno));
  }
  committed_ = true;
}

bool check_output_dir(const std::string& dir) {
  if (dir.empty()) throw InputError("empty output directory name");
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return true;
  if (fs::exists(dir, ec)) throw InputError(dir + ": exists and is not a directory");
  const fs::path parent = parent_of(dir);
  if (!fs::is_directory(parent, ec)) {
    throw InputError(dir + ": parent directory " + parent.string() +
                     (fs::exists(parent, ec) ? " is not a directory"
                                             : " does not exist (only the last level is created)"));
  }
  return false;
}

void make_output_dir(const std::string& dir) {
  if (check_output_dir(dir)) return;
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST) {
    throw InputError(dir + ": cannot create: " + std::strerror(errno));
  }
}

}  // namespace cabsusp::plant
