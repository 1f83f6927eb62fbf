// Copyright (c) 2026 Manifold_splines contributors.
// SPDX-License-Identifier: LGPL-3.0-or-later OR LicenseRef-Commercial
#ifndef CGAL_MANIFOLD_SPLINES_INTERNAL_LINE_READER_H
#define CGAL_MANIFOLD_SPLINES_INTERNAL_LINE_READER_H

// The record reader of the package's text formats (`.msp`, `.psp`): one record per line, whole
// tokens, finite numbers, counts checked against the file size before anything is allocated; and
// the opening of such a file with its header.

#include <CGAL/Manifold_splines/Exceptions.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>

namespace CGAL {
namespace Manifold_splines {
namespace IO {
namespace internal {
inline void write_number(std::ostream& os, double v) { os << std::setprecision(17) << v; }

// Reads one record (line) at a time, naming the file and line in errors. Every value must be a whole
// token (`1.5` is not an index, `1x` not a number), every record must end after its values, and every
// announced count must be explained by the file size before anything is allocated for it.
class Line_reader
{
public:
  Line_reader(std::istream& is, const std::string& name, std::size_t file_size, const std::string& reader)
    : is_(is), name_(name), reader_(reader), file_size_(file_size) {}
  std::istringstream next(const char* what)
  {
    std::string line;
    do {
      if(!std::getline(is_, line)) fail(std::string("unexpected end of file, expected ") + what);
      ++line_;
    } while(line.find_first_not_of(" \t\r") == std::string::npos);
    return std::istringstream(line);
  }
  [[noreturn]] void fail(const std::string& why) const
  {
    throw Invalid_input(reader_ + ": '" + name_ + "' line " + std::to_string(line_) + ": " + why);
  }
  template <class T>
  T number(std::istringstream& s, const char* what)
  {
    std::string t;
    if(!(s >> t)) fail(std::string("missing ") + what);
    const char* b = t.c_str();
    char* e = nullptr;
    errno = 0;
    if constexpr(std::is_floating_point<T>::value) {
      const double v = std::strtod(b, &e);
      if(e == b || *e != '\0') fail(std::string(what) + " '" + t + "' is not a number");
      // an overflow is infinite; an underflow (a tiny number) is read as such
      if(!std::isfinite(v)) fail(std::string(what) + " '" + t + "' is not finite");
      return T(v);
    } else {
      const long long v = std::strtoll(b, &e, 10);
      if(e == b || *e != '\0') fail(std::string(what) + " '" + t + "' is not an integer");
      if(errno == ERANGE || v < static_cast<long long>(std::numeric_limits<T>::min()) ||
         v > static_cast<long long>(std::numeric_limits<T>::max()))
        fail(std::string(what) + " '" + t + "' is out of range");
      return T(v);
    }
  }
  // The record must hold nothing after its values.
  void end_of_record(std::istringstream& s, const char* what)
  {
    std::string t;
    if(s >> t) fail(std::string("unexpected value '") + t + "' after " + what);
  }
  // `keyword <count>`; a record of the section takes at least `min_bytes` bytes of the file.
  std::size_t keyword_count(const std::string& keyword, std::size_t min_bytes)
  {
    std::istringstream s = next(keyword.c_str());
    std::string k;
    s >> k;
    if(k != keyword) fail("expected '" + keyword + "', found '" + k + "'");
    const long long n = number<long long>(s, "count");
    end_of_record(s, "the count");
    if(n < 0) fail("negative count " + std::to_string(n));
    if(std::size_t(n) > file_size_ / min_bytes)
      fail("'" + keyword + "' announces " + std::to_string(n) + " records (at least " + std::to_string(min_bytes) +
           " bytes each) but the file has only " + std::to_string(file_size_) + " bytes");
    return std::size_t(n);
  }
  // `keyword <value>` for a small integer in [lo, hi].
  int keyword_value(const std::string& keyword, int lo, int hi)
  {
    std::istringstream s = next(keyword.c_str());
    std::string k;
    s >> k;
    if(k != keyword) fail("expected '" + keyword + "', found '" + k + "'");
    const int v = number<int>(s, keyword.c_str());
    end_of_record(s, keyword.c_str());
    if(v < lo || v > hi)
      fail(keyword + " " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

private:
  std::istream& is_;
  std::string name_, reader_;
  std::size_t file_size_;
  std::size_t line_ = 0;
};
// A versioned record file opened for reading: the stream, its Line_reader, and the header
// `<magic> <version>` checked (`what` names the format in the errors: "not a <what> file").
class Record_file
{
public:
  Record_file(const std::string& filename, const std::string& reader, const std::string& magic, const std::string& what,
              int version)
    : is_(filename, std::ios::binary), in_(is_, filename, size_of(is_, filename, reader), reader)
  {
    std::istringstream s = in_.next("header");
    std::string m;
    s >> m;
    if(m != magic) in_.fail("not a " + what + " file (header '" + m + "')");
    const int v = in_.number<int>(s, "version");
    in_.end_of_record(s, "the version");
    if(v != version)
      in_.fail("unsupported version " + std::to_string(v) + " (this reader reads version " + std::to_string(version) + ")");
  }
  Line_reader& reader() { return in_; }
  std::istream& stream() { return is_; }

private:
  static std::size_t size_of(std::ifstream& is, const std::string& filename, const std::string& reader)
  {
    if(!is) throw Invalid_input(reader + ": cannot open '" + filename + "'");
    is.seekg(0, std::ios::end);
    const std::streamoff size = is.tellg();
    is.seekg(0, std::ios::beg);
    if(size < 0) throw Invalid_input(reader + ": cannot read '" + filename + "'");
    return std::size_t(size);
  }

  std::ifstream is_;
  Line_reader in_;
};
} // namespace internal
} // namespace IO
} // namespace Manifold_splines
} // namespace CGAL

#endif // CGAL_MANIFOLD_SPLINES_INTERNAL_LINE_READER_H
