// SPDX-License-Identifier: Apache-2.0
// output_file.hpp — an output file that replaces the one at its path only when the run
// that writes it succeeds.
//
// Written under PATH.partial, in the same directory (so the rename stays on one file
// system), and renamed over PATH by commit(). A run that fails or is stopped never touches
// an existing PATH: what it wrote stays in PATH.partial and the program says so.
// What PATH is decides where the bytes go: a symbolic link is followed (TARGET.partial
// beside the file it names, renamed onto that file; the link stays); a character device or
// a FIFO is written as it is, directly (no .partial, no rename: /dev/null discards the
// output and stays a device; a FIFO is opened as a shell would, waiting for its reader);
// any other file that is not a regular one (a socket, a block device) is refused.
// The file buffers what write() is given and hands it to the kernel in one write per
// flush(), so the file on disk always ends where a write() call ended: callers write
// whole records (lines, rows), and even a process killed without warning leaves whole
// records. A write that fails (a full disk, the file size limit) is cut back off the file,
// so it ends at the last whole flush; nothing more is written to it after that (a device or
// a FIFO keeps what went out). flush() happens by itself once auto_flush_bytes are buffered
// (0: only when called, e.g. to keep two files at the same simulated time). Everything that
// can be checked before the first byte is checked by the constructor: PATH is not a
// directory, its directory exists (nothing is created), PATH.partial can be written.
#ifndef CABSUSP_PLANT_OUTPUT_FILE_HPP
#define CABSUSP_PLANT_OUTPUT_FILE_HPP

#include <cstdio>
#include <memory>
#include <string>

namespace cabsusp::plant {

class OutputFile {
 public:
  static constexpr const char* kPartialSuffix = ".partial";

  // Opens PATH.partial for writing (truncating an older partial file). InputError
  // "PATH: what" if PATH cannot be written there.
  explicit OutputFile(std::string path, std::size_t auto_flush_bytes = std::size_t{1} << 16);
  ~OutputFile();  // not committed: flushes and closes, PATH.partial stays
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Append n bytes (a whole record). RunError "PATH.partial: write error: why" on failure.
  void write(const char* data, std::size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  // Hand the buffered bytes to the kernel. RunError on failure, said once: the file is cut
  // back to where it was before this flush and later flushes write nothing.
  void flush();
  // Replace n bytes already handed to the kernel at offset (a header that records what
  // follows it, e.g. a row count); the file's end stays where it was. RunError on failure.
  void overwrite(std::size_t offset, const char* data, std::size_t n);
  std::size_t buffered() const { return buffer_.size(); }
  std::size_t written() const { return written_; }  // bytes handed to the kernel
  // Cut the file back to size bytes (a whole record's end, size <= written()) and write
  // nothing more: a file kept at the same point as another that could not be written.
  void stop_at(std::size_t size);
  bool failed() const { return failed_; }     // a write failed or stop_at(): no more output
  bool seekable() const;                      // overwrite() can work (a FIFO cannot)
  // Flush, close and rename PATH.partial to PATH (a device or FIFO: flush and close).
  // RunError on failure (the partial file then stays). Idempotent.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& partial_path() const { return partial_; }  // a device, FIFO: PATH
  bool committed() const { return committed_; }

 private:
  [[noreturn]] void fail(const std::string& what) const;
  std::string path_;
  std::string target_;   // the file renamed over: path_, or the file a link at path_ names
  std::string partial_;
  bool direct_ = false;
  bool failed_ = false;
  std::size_t written_ = 0;
  std::size_t auto_flush_bytes_;
  std::string buffer_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> fp_;
  bool committed_ = false;
};

// Create directory dir if it is missing, only its last level (the parent must exist);
// an existing directory is fine. InputError "dir: what" otherwise.
void make_output_dir(const std::string& dir);
// The same checks, creating nothing: true if dir exists, false if it would be created.
bool check_output_dir(const std::string& dir);

}  // namespace cabsusp::plant

#endif
