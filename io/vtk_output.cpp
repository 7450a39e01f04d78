#include "io/vtk_output.hpp"

#include <array>
#include <cerrno>
#include <ostream>
#include <streambuf>

#include <fcntl.h>
#include <unistd.h>

#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/file_output.hpp"

namespace porepack::io {
namespace {

// A stream buffer onto a file that checks every write as common::write_file does. VTK must never see a failed
// write (its XML writer crashes when the disk fills under it, issue 15), so after the first failure the rest is
// discarded as if written, and finish() throws with the file and the system's reason.
class CheckedFileBuffer : public std::streambuf {
 public:
  explicit CheckedFileBuffer(const std::filesystem::path& file) : file_(file) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw common::InternalError(common::write_failure(file, errno));
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  CheckedFileBuffer(const CheckedFileBuffer&) = delete;
  CheckedFileBuffer& operator=(const CheckedFileBuffer&) = delete;
  ~CheckedFileBuffer() override {
    if (fd_ >= 0) ::close(fd_);
  }

  /// Writes what is buffered and closes the file; InternalError naming it if any write or the close failed.
  void finish() {
    drain();
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && error_ == 0) error_ = errno;
    if (error_ != 0) throw common::InternalError(common::write_failure(file_, error_));
  }

 protected:
  int_type overflow(int_type c) override {
    drain();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    drain();
    return 0;
  }
  // VTK rewinds the stream before it starts and goes back to fill in what it learns while writing: seeks go to the
  // file (lseek) once the buffer is written. After a failed write they only move the position, like the writes.
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    drain();
    off_type target = off;
    if (dir == std::ios_base::cur) target = position_ + off;
    if (dir == std::ios_base::end) {
      const off_t end = error_ == 0 ? ::lseek(fd_, 0, SEEK_END) : -1;
      if (end < 0 && error_ == 0) error_ = errno;
      target = (end < 0 ? position_ : end) + off;
    }
    if (target < 0) return pos_type(off_type(-1));
    if (error_ == 0 && ::lseek(fd_, target, SEEK_SET) < 0) error_ = errno;
    position_ = target;
    return target;
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override { return seekoff(off_type(pos), std::ios_base::beg, which); }

 private:
  void drain() {
    const auto left = static_cast<std::size_t>(pptr() - pbase());
    position_ += static_cast<off_type>(left);
    if (error_ == 0) error_ = common::write_all(fd_, {pbase(), left});
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }

  std::filesystem::path file_;
  int fd_ = -1, error_ = 0;
  off_type position_ = 0;  // of the file, where pbase() will go
  std::array<char, 1 << 16> buffer_{};
};

// vtkXMLPolyDataWriter onto a stream of the caller's: VTK keeps the stream it writes to protected.
class StreamPolyDataWriter : public vtkXMLPolyDataWriter {
 public:
  static StreamPolyDataWriter* New();
  vtkTypeMacro(StreamPolyDataWriter, vtkXMLPolyDataWriter)
  void write_to(std::ostream* stream) { this->Stream = stream; }
};
vtkStandardNewMacro(StreamPolyDataWriter);

}  // namespace

void write_vtp(const std::filesystem::path& file, vtkPolyData* poly) {
  CheckedFileBuffer buffer(file);
  std::ostream out(&buffer);
  vtkNew<StreamPolyDataWriter> writer;
  writer->SetInputData(poly);
  writer->SetDataModeToBinary();
  writer->write_to(&out);
  const bool written = writer->Write() == 1 && writer->GetErrorCode() == 0 && out.good();
  buffer.finish();  // a failed write is named with the system's reason first
  if (!written) throw common::InternalError(fmt::format("cannot write '{}': VTK's XML writer failed", file.string()));
}

}  // namespace porepack::io
