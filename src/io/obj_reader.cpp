// Wavefront OBJ reader. The format is Wavefront's "Object Files (.obj)" (Advanced Visualizer
// manual, appendix B), polygonal subset; the `t` tag syntax is OpenSubdiv's
// (regression/common/shape_utils.cpp, Shape::tag::parseTag) and its meaning that of
// regression/common/far_utils.h.
//
// Invariants of the result: every face has >= 3 distinct corners, every index is in range,
// every position and texture coordinate is finite, and corner_uv is empty or has one entry per
// corner. Positive indices may point forward (to elements defined later in the file); they are
// checked once the whole file is read.
#include "io/obj_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/mtl_reader.h"
#include "io/obj_text.h"
#include "util/error.h"
#include "util/repeated_value.h"

namespace fdtess {
namespace {

// Input is read in chunks of this size; a line may span chunks.
constexpr std::size_t kChunkBytes = std::size_t{1} << 16;
// A longer line is taken for binary data, not OBJ. The longest real lines are n-gon faces,
// and a face of a million corners still fits.
constexpr std::size_t kMaxLineBytes = std::size_t{1} << 26;
// Indices and counts are stored as uint32.
constexpr std::int64_t kMaxElements = std::numeric_limits<std::uint32_t>::max();
// The name used for the input in messages: InputError prints "<stdin>" for an empty name.
std::string message_name(const std::string& source) { return source == "-" ? "" : source; }

// Splits a stream into physical lines ending at "\n", "\r\n" or a lone "\r", holding at most
// one line and one chunk in memory. A line can also be read in place (peek, then
// consume_line), without being split off first.
class LineReader {
 public:
  LineReader(std::istream& in, const std::string& file) : in_(in), file_(file) {}

  // The next line without its end, valid until the next call; false at the end of input.
  bool next(std::string_view& line);
  std::size_t number() const { return number_; }

  // The bytes not read yet, up to a '\0' after the last (which is not one of them); they may
  // end inside a line. Valid until the next call of next() or consume_line().
  const char* peek();
  // Takes the line starting at peek() as read, up to its end `stop` (its '\n' or '\r').
  void consume_line(const char* stop);

 private:
  bool fill();
  // Skips the '\n' of a "\r\n" whose '\r' ended the buffer, once the buffer holds more.
  void skip_pending_lf();
  // Moves past the line end at buf_[end_at] ("\n", "\r\n" or "\r") and counts the line.
  void end_line(std::size_t end_at);

  std::istream& in_;
  const std::string& file_;
  std::vector<char> buf_;
  std::size_t begin_ = 0, end_ = 0;  // the unread bytes are buf_[begin_, end_)
  std::size_t number_ = 0;
  bool eof_ = false;
  bool skip_lf_ = false;  // the last line ended in '\r' at the end of the buffer
};

// The first '\n' or '\r' in [first, last), or last. Two memchr scans, which take many bytes
// per step, instead of one test per byte: a lone '\r' ends a line but is rare, so the scan for
// it stops at the next '\n'.
const char* line_end(const char* first, const char* last) {
  if (first == last) return last;  // before the first read both are null, which memchr rejects
  const auto* lf = static_cast<const char*>(std::memchr(first, '\n', static_cast<std::size_t>(last - first)));
  const char* stop = lf ? lf : last;
  const auto* cr = static_cast<const char*>(std::memchr(first, '\r', static_cast<std::size_t>(stop - first)));
  return cr ? cr : stop;
}

bool LineReader::next(std::string_view& line) {
  std::size_t scanned = 0;  // bytes after begin_ known to hold no line end
  for (;;) {
    skip_pending_lf();
    const char* first = buf_.data() + begin_;
    const char* last = buf_.data() + end_;
    const char* stop = line_end(first + scanned, last);
    if (stop != last) {
      line = std::string_view(first, static_cast<std::size_t>(stop - first));
      end_line(static_cast<std::size_t>(stop - buf_.data()));
      return true;
    }
    scanned = static_cast<std::size_t>(last - first);
    if (!fill()) {
      if (scanned == 0) return false;
      line = std::string_view(buf_.data() + begin_, scanned);  // a last line without an end
      begin_ = end_;
      ++number_;
      return true;
    }
  }
}

void LineReader::end_line(std::size_t end_at) {
  begin_ = end_at + 1;
  if (buf_[end_at] == '\r') {
    if (begin_ == end_) skip_lf_ = true;
    else if (buf_[begin_] == '\n') ++begin_;
  }
  ++number_;
}

void LineReader::skip_pending_lf() {
  if (skip_lf_ && begin_ < end_) {
    if (buf_[begin_] == '\n') ++begin_;
    skip_lf_ = false;
  }
}

const char* LineReader::peek() {
  if (buf_.empty()) return "";
  skip_pending_lf();
  // While a '\n' may still follow a '\r' that ended the buffer, nothing is ready to be read.
  return skip_lf_ ? buf_.data() + end_ : buf_.data() + begin_;
}

void LineReader::consume_line(const char* stop) {
  end_line(static_cast<std::size_t>(stop - buf_.data()));
}

// Appends a chunk after the unread bytes (moved to the front); false at the end of input.
bool LineReader::fill() {
  if (eof_) return false;
  const std::size_t unread = end_ - begin_;
  if (unread >= kMaxLineBytes) {
    throw InputError(file_, line_label(number_ + 1),
                     "line longer than 64 MiB: not an OBJ text file");
  }
  if (unread > 0) std::memmove(buf_.data(), buf_.data() + begin_, unread);
  begin_ = 0;
  end_ = unread;
  buf_.resize(unread + kChunkBytes + 1);  // and a byte for the '\0' after the unread bytes
  in_.read(buf_.data() + end_, static_cast<std::streamsize>(kChunkBytes));
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (in_.bad()) throw InputError(file_, line_label(number_ + 1), "read error");
  end_ += got;
  buf_[end_] = '\0';
  if (!in_) eof_ = true;
  return got > 0;
}

// A whole field as a decimal integer with an optional sign, as std::from_chars reads it (plus
// a leading '+'); nothing when it is not one or is outside int64's range. This runs for every
// corner of every face: up to 18 digits, which cannot overflow, a plain digit loop.
std::optional<std::int64_t> parse_integer(std::string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const std::string_view digits = s.starts_with('-') ? s.substr(1) : s;
  if (digits.empty() || digits.size() > 18) {
    std::int64_t value = 0;
    auto [stop, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || stop != s.data() + s.size()) return std::nullopt;
    return value;
  }
  std::int64_t value = 0;
  for (const char c : digits) {
    const auto digit = static_cast<unsigned>(c - '0');
    if (digit > 9) return std::nullopt;
    value = value * 10 + digit;
  }
  return digits.size() < s.size() ? -value : value;
}

// The kinds of element a face or tag refers to, for checking indices and naming them.
enum class Ref { kVertex, kTexcoord, kNormal, kTagVertex, kTagFace };

// An index past the elements read so far, checked when the whole file is read.
struct PendingRef {
  std::size_t line;
  std::uint32_t index;  // 0-based
  Ref kind;
};

// A parsed `t` line: name nint/nfloat/nstring, then the arguments.
struct Tag {
  std::string_view name;
  std::vector<std::int64_t> ints;
  std::vector<double> floats;
  std::vector<std::string_view> strings;
};

class ObjParser {
 public:
  ObjParser(const std::string& source, const ObjOptions& options)
      : file_(message_name(source)), options_(options) {
    soup_.source = source;
  }
  void parse_line(std::string_view line, std::size_t number);
  // The fast path (see there): a plain line read in place, or null.
  const char* read_plain_line(const char* line, std::size_t number);
  PolygonSoup finish(std::size_t lines);
  void reserve_for(std::uintmax_t bytes);

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(file_, line_label(line_), message);
  }
  void warn(const std::string& message) {
    soup_.warnings.push_back((file_.empty() ? "<stdin>" : file_) + ":line " +
                             std::to_string(line_) + ": " + message);
  }
  void check_text(std::string_view line) const;
  void parse_statement(std::string_view keyword, Fields& fields);
  std::size_t read_numbers(Fields& fields, std::span<double> keep, std::size_t required,
                           std::string_view statement) const;
  void parse_face(Fields& fields);
  void add_face();
  bool read_plain_corners(const char*& p);
  bool read_plain_corner(const char*& p);
  void parse_corner(std::string_view field, std::size_t column);
  std::uint32_t resolve(std::string_view text, Ref kind, std::size_t column);
  void check_repeated_vertex() const;
  void check_face_texcoords(std::size_t corners_with_uv);
  Tag read_tag(Fields& fields) const;
  void parse_tag(Fields& fields);
  void apply_crease(const Tag& tag);
  void apply_corner(const Tag& tag);
  void apply_hole(const Tag& tag);
  void apply_interpolate_boundary(const Tag& tag);
  std::uint32_t tag_index(std::int64_t value, Ref kind);
  std::size_t count_of(Ref kind) const;
  std::string describe_pending(const PendingRef& ref) const;
  void parse_mtllib(Fields& fields);
  void load_mtl(const std::filesystem::path& path);
  void parse_usemtl(Fields& fields);
  void resolve_materials();

  std::string file_;
  ObjOptions options_;
  PolygonSoup soup_;
  std::size_t line_ = 0;
  std::size_t normals_ = 0;
  std::vector<PendingRef> pending_;
  std::vector<std::uint32_t> corners_, corner_uvs_;  // the face being read
  std::optional<std::pair<bool, std::size_t>> uv_faces_;  // (faces have vt, line of the first)
  std::set<std::string, std::less<>> warned_tags_;
  // Materials: mtllib files are read when named; usemtl names are collected as they come
  // (a name may be defined by a later mtllib), face_material holds indices into
  // usemtl_names_ until finish() maps them to materials.
  std::set<std::string, std::less<>> mtl_files_;
  std::map<std::string, std::uint32_t, std::less<>> material_index_;
  std::vector<std::pair<std::string, std::size_t>> usemtl_names_;  // (name, line of first use)
  std::map<std::string, std::uint32_t, std::less<>> usemtl_index_;
  std::uint32_t usemtl_ = kNoMaterial;  // the usemtl_names_ entry of the faces being read
};

// True when a byte of `line` is below 0x20 (a control character, or a blank other than the
// space) or is 0x7f, tested eight bytes at a time; check_text looks closer only then.
bool may_hold_control_byte(std::string_view line) {
  constexpr std::uint64_t kOnes = 0x0101010101010101u, kHighBits = 0x8080808080808080u;
  std::uint64_t found = 0;
  std::size_t i = 0;
  for (; i + 8 <= line.size(); i += 8) {
    std::uint64_t x;
    std::memcpy(&x, line.data() + i, 8);
    const std::uint64_t del = x ^ (0x7f * kOnes);  // a zero byte where x holds 0x7f
    // A byte below n sets its high bit in (x - n * kOnes) & ~x (exact for "any", n <= 128).
    found |= ((x - 0x20 * kOnes) & ~x & kHighBits) | ((del - kOnes) & ~del & kHighBits);
  }
  for (; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    found |= c < 0x20 || c == 0x7f;
  }
  return found != 0;
}

// Rejects text no OBJ writer makes: control characters (binary data or UTF-16 text).
void ObjParser::check_text(std::string_view line) const {
  if (!may_hold_control_byte(line)) return;  // most lines: eight bytes per test
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if ((c >= 0x20 && c != 0x7f) || is_blank(line[i])) continue;
    if (c == 0) {
      fail("NUL byte at column " + std::to_string(i + 1) +
           ": not a text file (binary data, or UTF-16 text, which is not supported)");
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", c);
    fail("control character " + std::string(hex) + " at column " + std::to_string(i + 1) +
         ": not an OBJ text file");
  }
}

void ObjParser::parse_line(std::string_view line, std::size_t number) {
  line_ = number;
  if (number == 1) {
    if (line.starts_with("\xFE\xFF") || line.starts_with("\xFF\xFE")) {
      fail("the file is UTF-16 text, which is not supported: convert it to UTF-8");
    }
    if (line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 byte order mark
  }
  check_text(line);
  Fields fields(line);
  if (auto keyword = fields.next()) parse_statement(*keyword, fields);
}

bool is_ignored_statement(std::string_view k) {
  static constexpr std::string_view kIgnored[] = {
      "o",      "g",    "s",        "l",       "p",          "vp",         "mg",
      "lod",    "bevel", "c_interp", "d_interp", "maplib",   "usemap",     "shadow_obj",
      "trace_obj"};
  return std::find(std::begin(kIgnored), std::end(kIgnored), k) != std::end(kIgnored);
}

bool is_free_form_statement(std::string_view k) {
  static constexpr std::string_view kFreeForm[] = {
      "cstype", "deg", "bmat",  "step", "curv", "curv2", "surf",  "parm", "trim",
      "hole",   "scrv", "sp",   "end",  "con",  "ctech", "stech", "call", "csh"};
  return std::find(std::begin(kFreeForm), std::end(kFreeForm), k) != std::end(kFreeForm);
}

void ObjParser::parse_statement(std::string_view keyword, Fields& fields) {
  if (keyword == "v") {
    if (soup_.positions.size() >= kMaxElements) fail("more vertices than fdtess can index");
    Vec3d p{};
    read_numbers(fields, p, 3, keyword);
    soup_.positions.push_back(p);
  } else if (keyword == "vt") {
    if (soup_.uvs.size() >= kMaxElements) fail("more vt lines than fdtess can index");
    Vec2d uv{};
    read_numbers(fields, uv, 1, keyword);  // v defaults to 0
    soup_.uvs.push_back(uv);
  } else if (keyword == "vn") {
    read_numbers(fields, {}, 3, keyword);
    ++normals_;
  } else if (keyword == "f" || keyword == "fo") {
    parse_face(fields);
  } else if (keyword == "t") {
    parse_tag(fields);
  } else if (keyword == "mtllib") {
    parse_mtllib(fields);
  } else if (keyword == "usemtl") {
    parse_usemtl(fields);
  } else if (is_free_form_statement(keyword)) {
    fail("free-form geometry ('" + std::string(keyword) + "') is not supported");
  } else if (!is_ignored_statement(keyword)) {
    fail("unknown statement '" + std::string(keyword.substr(0, 40)) + "'");
  }
}

// --- The fast path: plain lines read in place ----------------------------------------------
// Nearly every line of a large file is `v x y z` or `f a b c ...` of plain numbers. Those are
// read where they lie in LineReader's buffer, in one pass over their bytes that also finds their
// end, instead of a scan for the end and then views, searches and conversions field by field.
// A line of any other shape, or with anything to report, is left to the general code, which
// reads it afresh and says what is wrong: so the fast path changes nothing that the general
// code would not change in the same way, and accepts only what the general code reads to the
// same result. A line it accepts holds no comment, no continuation and no byte that check_text
// refuses.
//
// Its scans stop at the first byte that cannot be part of a plain line, and LineReader's
// unread bytes (peek) are followed by a '\0', which is such a byte: so they need no test for
// the end of the buffer at every byte.

// A blank within a line: is_blank but for '\r', which ends a line.
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
bool ends_line(char c) { return c == '\n' || c == '\r'; }

const char* skip_spaces(const char* p) {
  while (is_space(*p)) ++p;
  return p;
}

// True when a field starts at `p` (after skip_spaces): not the line's end, nor a comment.
bool at_field(const char* p) { return !ends_line(*p) && *p != '#'; }

// The digits at `p` appended to `number`, which wraps (unsigned, so defined) past 19 digits:
// callers count them. Returns where they end.
const char* read_digits(const char* p, std::uint64_t& number) {
  std::uint64_t n = number;
  for (;; ++p) {
    const unsigned digit = static_cast<unsigned char>(*p) - unsigned{'0'};
    if (digit > 9) break;
    n = n * 10 + digit;
  }
  number = n;
  return p;
}

// The exponent of a plain decimal, at `p` just past its 'e' or 'E': a sign and one to three
// digits (a longer one is far out of read_plain_decimal's range).
bool read_plain_exponent(const char*& p, std::ptrdiff_t& exponent) {
  constexpr std::ptrdiff_t kMostDigits = 3;
  const bool negative = *p == '-';
  if (*p == '-' || *p == '+') ++p;
  std::uint64_t magnitude = 0;
  const char* const digits = p;
  p = read_digits(p, magnitude);
  if (p == digits || p - digits > kMostDigits) return false;  // "1e" is not a number
  exponent = static_cast<std::ptrdiff_t>(magnitude);
  if (negative) exponent = -exponent;
  return true;
}

// A plain decimal at `p`: [+-]digits[.digits][(e|E)[+-]digits] with at most 19 digits before the
// exponent, a mantissa of at most 2^53 and a power of ten of at most 22 either way. Then its
// value is `value`, `p` is past it, and true; false for any other number (which parse_number
// may still read). Nearly every number in real files has this form, and for it Clinger's fast
// path is exact: the mantissa and the power of ten are both exact doubles, so one
// multiplication or division, which IEEE arithmetic rounds correctly, gives the correctly
// rounded value, the one std::from_chars (parse_number) gives. What follows the number is the
// caller's to check.
bool read_plain_decimal(const char*& p, double& value) {
  static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                            1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                            1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr std::ptrdiff_t kMostDigits = 19, kMostPower = 22;
  constexpr std::uint64_t kMostMantissa = std::uint64_t{1} << 53;  // all integers to it are exact
  const char* s = p;
  const bool negative = *s == '-';
  if (*s == '-' || *s == '+') ++s;
  std::uint64_t mantissa = 0;
  const char* const whole = s;
  s = read_digits(s, mantissa);
  std::ptrdiff_t digits = s - whole, fraction_digits = 0;
  if (*s == '.') {
    const char* const fraction = s + 1;
    s = read_digits(fraction, mantissa);
    fraction_digits = s - fraction;
    digits += fraction_digits;
  }
  std::ptrdiff_t exponent = 0;
  if ((*s == 'e' || *s == 'E') && !read_plain_exponent(++s, exponent)) return false;
  const std::ptrdiff_t power = exponent - fraction_digits;
  if (digits == 0 || digits > kMostDigits || mantissa > kMostMantissa ||
      power < -kMostPower || power > kMostPower) {
    return false;
  }
  // So a plain decimal is finite and within float32's range: read_numbers' checks of a kept
  // coordinate always pass.
  constexpr double kLargest = kMostMantissa * kPowersOfTen[kMostPower];
  static_assert(kLargest < std::numeric_limits<float>::max());
  const auto exact = static_cast<double>(mantissa);
  const double magnitude = power < 0 ? exact / kPowersOfTen[-power] : exact * kPowersOfTen[power];
  value = negative ? -magnitude : magnitude;
  p = s;
  return true;
}

// The rest of a v, vt or vn line from `p`, every field a plain decimal: true when there are at
// least `required`, with the first keep.size() stored and `p` moved to the line's end.
bool read_plain_numbers(const char*& p, std::span<double> keep, std::size_t required) {
  const char* s = skip_spaces(p);
  std::size_t count = 0;
  while (at_field(s)) {
    double value = 0;
    if (!read_plain_decimal(s, value)) return false;
    if (count < keep.size()) keep[count] = value;
    ++count;
    if (!is_space(*s)) break;  // the line's end, or a field that goes on: tested below
    s = skip_spaces(s + 1);
  }
  if (!ends_line(*s) || count < required) return false;
  p = s;
  return true;
}

// A plain OBJ index at `p`: 1 to 10 digits, after a '-' when it counts back from the last
// element, naming one of the `count` elements read so far; then `index` is it 0-based and `p`
// is past it. False for any other index (0, past the elements read so far, malformed), which
// resolve reads and reports.
bool read_plain_index(const char*& p, std::size_t count, std::uint32_t& index) {
  constexpr std::ptrdiff_t kMostDigits = 10;  // enough for any uint32
  const bool relative = *p == '-';
  const char* const digits = relative ? p + 1 : p;
  std::uint64_t value = 0;
  const char* const end = read_digits(digits, value);
  // A value of 0 is no digits, or index 0.
  if (end - digits > kMostDigits || value == 0 || value > count) return false;
  index = static_cast<std::uint32_t>(relative ? count - value : value - 1);
  p = end;
  return true;
}

// The rest of an f line from `p`, every field a plain corner (read_plain_corner), into corners_
// and corner_uvs_: true with `p` moved to the line's end. False at the first field of any
// other shape (parse_face then reads the face afresh).
bool ObjParser::read_plain_corners(const char*& p) {
  const char* s = skip_spaces(p);
  while (at_field(s)) {
    if (!read_plain_corner(s)) return false;
    if (!is_space(*s)) break;  // the line's end, or a field that goes on: tested below
    s = skip_spaces(s + 1);
  }
  if (!ends_line(*s)) return false;
  p = s;
  return true;
}

// A corner v, v/vt, v//vn or v/vt/vn of plain indices (read_plain_index), as parse_corner reads it.
bool ObjParser::read_plain_corner(const char*& p) {
  std::uint32_t index = 0;
  if (!read_plain_index(p, soup_.positions.size(), index)) return false;
  corners_.push_back(index);
  if (*p != '/') return true;
  if (*++p != '/') {  // v/vt or v/vt/vn
    if (!read_plain_index(p, soup_.uvs.size(), index)) return false;
    corner_uvs_.push_back(index);
    if (*p != '/') return true;
  }
  ++p;
  return read_plain_index(p, normals_, index);  // checked, not kept
}

// The fast path's entry: the line at `line` (the `number`th) when it is a `v`, `vt`, `vn` or `f`
// line of plain fields, read and stored as parse_line would; returns its end (its '\n' or
// '\r'). Null for any other line, and for one not wholly in the buffer, with nothing stored.
const char* ObjParser::read_plain_line(const char* line, std::size_t number) {
  // The keyword and a blank (each byte read only when the one before matched, so never past the
  // '\0' after the unread bytes).
  const auto keyword_is = [line](std::string_view keyword) {
    return line[0] == keyword[0] && (keyword.size() == 1 || line[1] == keyword[1]) &&
           is_space(line[keyword.size()]);
  };
  // An element (v, vt) of `required` numbers or more, the first ones kept, after `keyword`.
  const auto element = [line](auto& elements, std::size_t keyword, std::size_t required) -> const char* {
    const char* p = line + keyword;
    typename std::remove_reference_t<decltype(elements)>::value_type value{};  // vt's v defaults to 0
    if (elements.size() >= kMaxElements || !read_plain_numbers(p, value, required)) return nullptr;
    elements.push_back(value);
    return p;
  };
  line_ = number;
  if (keyword_is("v")) return element(soup_.positions, 1, 3);
  if (keyword_is("f")) {
    const char* p = line + 1;
    corners_.clear();
    corner_uvs_.clear();
    if (!read_plain_corners(p)) return nullptr;
    add_face();
    return p;
  }
  if (keyword_is("vt")) return element(soup_.uvs, 2, 1);
  if (keyword_is("vn")) {
    const char* p = line + 2;
    if (!read_plain_numbers(p, {}, 3)) return nullptr;
    ++normals_;
    return p;
  }
  return nullptr;
}

// Reads the remaining fields, all of which must be numbers. The first keep.size() are stored
// and must be finite; at least `required` must be present.
std::size_t ObjParser::read_numbers(Fields& fields, std::span<double> keep, std::size_t required,
                                    std::string_view statement) const {
  std::size_t count = 0;
  while (auto field = fields.next()) {
    auto where = [&] {
      return "column " + std::to_string(fields.column(*field)) + ": '" +
             std::string(field->substr(0, 40)) + "'";
    };
    const std::optional<double> value = parse_number(*field);
    if (!value) fail(where() + " is not a number");
    if (count < keep.size()) {
      if (!std::isfinite(*value)) fail(where() + " is not a finite number");
      // The outputs store float32; the limit surface stays within the control points' hull,
      // so a control point that fits keeps every output coordinate finite.
      if (std::abs(*value) > std::numeric_limits<float>::max())
        fail(where() + " is beyond float32's range (3.4e38), which the output stores");
      keep[count] = *value;
    }
    ++count;
  }
  if (count < required) {
    fail("'" + std::string(statement) + "' needs at least " + std::to_string(required) +
         " numbers, found " + std::to_string(count));
  }
  return count;
}

void ObjParser::parse_face(Fields& fields) {
  corners_.clear();
  corner_uvs_.clear();
  while (auto field = fields.next()) parse_corner(*field, fields.column(*field));
  add_face();
}

// Checks the face in corners_ and corner_uvs_ and appends it to the soup.
void ObjParser::add_face() {
  if (corners_.size() < 3) {
    fail("a face needs at least 3 corners, this one has " + std::to_string(corners_.size()));
  }
  check_repeated_vertex();
  check_face_texcoords(corner_uvs_.size());
  if (soup_.faces() >= kMaxElements ||
      soup_.face_vertices.size() + corners_.size() > static_cast<std::size_t>(kMaxElements)) {
    fail("more faces or face corners than fdtess can index");
  }
  soup_.face_vertices.insert(soup_.face_vertices.end(), corners_.begin(), corners_.end());
  soup_.face_offsets.push_back(static_cast<std::uint32_t>(soup_.face_vertices.size()));
  soup_.corner_uv.insert(soup_.corner_uv.end(), corner_uvs_.begin(), corner_uvs_.end());
  soup_.face_origin.add_line(line_);
  if (!usemtl_names_.empty()) soup_.face_material.push_back(usemtl_);
}

// One corner: v, v/vt, v//vn or v/vt/vn.
void ObjParser::parse_corner(std::string_view field, std::size_t column) {
  const std::size_t slash1 = field.find('/');
  const std::size_t slash2 = slash1 == field.npos ? field.npos : field.find('/', slash1 + 1);
  if (slash2 != field.npos && field.find('/', slash2 + 1) != field.npos) {
    fail("column " + std::to_string(column) + ": '" + std::string(field.substr(0, 40)) +
         "' is not a face corner (v, v/vt, v//vn or v/vt/vn)");
  }
  corners_.push_back(resolve(field.substr(0, slash1), Ref::kVertex, column));
  if (slash1 == field.npos) return;
  const std::string_view vt = field.substr(slash1 + 1, slash2 - slash1 - 1);
  if (!vt.empty()) corner_uvs_.push_back(resolve(vt, Ref::kTexcoord, column));
  if (slash2 != field.npos && slash2 + 1 < field.size()) {
    resolve(field.substr(slash2 + 1), Ref::kNormal, column);
  }
}

const char* ref_name(Ref kind) {
  switch (kind) {
    case Ref::kVertex: return "vertex";
    case Ref::kTexcoord: return "texture coordinate";
    case Ref::kNormal: return "normal";
    default: return "element";
  }
}

// An OBJ index (1-based, or negative: relative to the elements read so far) as 0-based.
std::uint32_t ObjParser::resolve(std::string_view text, Ref kind, std::size_t column) {
  auto where = [column] { return "column " + std::to_string(column) + ": "; };
  const std::optional<std::int64_t> value = parse_integer(text);
  if (!value) {
    fail(where() + "'" + std::string(text.substr(0, 40)) + "' is not a " + ref_name(kind) +
         " index");
  }
  const auto read_so_far = static_cast<std::int64_t>(count_of(kind));
  if (*value == 0) fail(where() + ref_name(kind) + " index 0 is invalid (OBJ indices start at 1)");
  if (*value < 0) {
    if (*value < -read_so_far) {  // not -*value, which overflows for INT64_MIN
      fail(where() + "relative " + ref_name(kind) + " index " + std::to_string(*value) +
           " reaches before the first one (" + std::to_string(read_so_far) + " read so far)");
    }
    return static_cast<std::uint32_t>(read_so_far + *value);
  }
  if (*value > kMaxElements) {
    fail(where() + ref_name(kind) + " index " + std::to_string(*value) + " is too large");
  }
  const auto index = static_cast<std::uint32_t>(*value - 1);
  if (*value > read_so_far) pending_.push_back({line_, index, kind});
  return index;
}

void ObjParser::check_repeated_vertex() const {
  if (const std::optional<std::uint32_t> repeated = repeated_value(corners_)) {
    fail("the face uses vertex " + std::to_string(*repeated + 1) +
         " more than once; a degenerate face cannot be subdivided");
  }
}

// Texture coordinates must be on every corner of every face, or on none.
void ObjParser::check_face_texcoords(std::size_t corners_with_uv) {
  if (corners_with_uv != 0 && corners_with_uv != corners_.size()) {
    fail("only some corners of the face have a texture coordinate");
  }
  const bool has_uv = corners_with_uv != 0;
  if (!uv_faces_) {
    uv_faces_ = {has_uv, line_};
  } else if (uv_faces_->first != has_uv) {
    fail(std::string("the face ") + (has_uv ? "has" : "has no") +
         " texture coordinates but the face on line " + std::to_string(uv_faces_->second) +
         (has_uv ? " has none" : " has them") + "; vt must be used by all faces or none");
  }
}

std::size_t ObjParser::count_of(Ref kind) const {
  switch (kind) {
    case Ref::kVertex:
    case Ref::kTagVertex: return soup_.positions.size();
    case Ref::kTexcoord: return soup_.uvs.size();
    case Ref::kNormal: return normals_;
    case Ref::kTagFace: return soup_.faces();
  }
  return 0;
}

// Reads `name nint/nfloat/nstring` and exactly that many arguments.
Tag ObjParser::read_tag(Fields& fields) const {
  Tag tag;
  const auto name = fields.next();
  const auto counts = fields.next();
  if (!name || !counts) fail("'t' needs a tag name and its argument counts nint/nfloat/nstring");
  tag.name = *name;
  std::int64_t n[3] = {-1, -1, -1};
  std::string_view rest = *counts;
  for (int i = 0; i < 3; ++i) {
    const std::size_t slash = i < 2 ? rest.find('/') : rest.size();
    if (slash == rest.npos) break;
    n[i] = parse_integer(rest.substr(0, slash)).value_or(-1);
    rest.remove_prefix(std::min(rest.size(), slash + 1));
  }
  if (n[0] < 0 || n[1] < 0 || n[2] < 0) {
    fail("column " + std::to_string(fields.column(*counts)) + ": '" +
         std::string(counts->substr(0, 40)) + "' is not a tag's argument counts nint/nfloat/nstring");
  }
  // A line cannot hold more arguments than bytes; the bound also keeps the sum of the counts
  // from overflowing.
  constexpr auto kMostArguments = static_cast<std::int64_t>(kMaxLineBytes);
  if (n[0] > kMostArguments || n[1] > kMostArguments || n[2] > kMostArguments) {
    fail("column " + std::to_string(fields.column(*counts)) + ": '" +
         std::string(counts->substr(0, 40)) + "' declares more arguments than a line can hold");
  }
  const std::string prefix = "t " + std::string(tag.name) + ": ";
  for (std::int64_t k = 0; k < n[0] + n[1] + n[2]; ++k) {
    const auto field = fields.next();
    if (!field) {
      fail(prefix + "the line ends after " + std::to_string(k) + " of the " +
           std::to_string(n[0] + n[1] + n[2]) + " arguments its counts declare");
    }
    auto where = [&] {
      return "column " + std::to_string(fields.column(*field)) + ": '" +
             std::string(field->substr(0, 40)) + "'";
    };
    if (k < n[0]) {
      const auto value = parse_integer(*field);
      if (!value) fail(prefix + where() + " is not an integer");
      tag.ints.push_back(*value);
    } else if (k < n[0] + n[1]) {
      const auto value = parse_number(*field);
      if (!value || !std::isfinite(*value)) fail(prefix + where() + " is not a finite number");
      tag.floats.push_back(*value);
    } else {
      tag.strings.push_back(*field);
    }
  }
  if (const auto extra = fields.next()) {
    fail(prefix + "column " + std::to_string(fields.column(*extra)) +
         ": more arguments than its counts declare");
  }
  return tag;
}

void ObjParser::parse_tag(Fields& fields) {
  Fields peek = fields;
  const auto name = peek.next();
  static constexpr std::string_view kKnown[] = {"crease", "corner", "hole",
                                                "interpolateboundary", "creasemethod"};
  if (name && std::find(std::begin(kKnown), std::end(kKnown), *name) == std::end(kKnown)) {
    if (warned_tags_.insert(std::string(*name)).second) {
      warn("tag '" + std::string(name->substr(0, 40)) + "' is not supported and was ignored");
    }
    return;
  }
  const Tag tag = read_tag(fields);
  if (tag.name == "crease") {
    apply_crease(tag);
  } else if (tag.name == "corner") {
    apply_corner(tag);
  } else if (tag.name == "hole") {
    apply_hole(tag);
  } else if (tag.name == "interpolateboundary") {
    apply_interpolate_boundary(tag);
  } else {
    if (tag.strings.size() != 1 || !tag.ints.empty() || !tag.floats.empty()) {
      fail("t creasemethod takes one string (0/0/1)");
    }
    if (tag.strings[0] != "normal" && tag.strings[0] != "chaikin") {
      fail("t creasemethod must be 'normal' or 'chaikin', not '" +
           std::string(tag.strings[0].substr(0, 40)) + "'");
    }
    soup_.crease_method = std::string(tag.strings[0]);
  }
}

// A sharpness as OpenSubdiv takes it: negative values mean smooth (far_utils.h clamps at 0).
float sharpness(double value) {
  return static_cast<float>(std::clamp(value, 0.0, double{std::numeric_limits<float>::max()}));
}

// `t crease 2k/1/0 v0 v1 ... s` (one sharpness for all pairs) or `2k/k/0` (one per pair).
void ObjParser::apply_crease(const Tag& tag) {
  const std::size_t pairs = tag.ints.size() / 2;
  if (tag.ints.empty() || tag.ints.size() % 2 != 0 || !tag.strings.empty()) {
    fail("t crease needs vertex pairs: an even number of integers and no strings");
  }
  if (tag.floats.size() != 1 && tag.floats.size() != pairs) {
    fail("t crease needs one sharpness for all its pairs or one per pair, not " +
         std::to_string(tag.floats.size()) + " for " + std::to_string(pairs));
  }
  for (std::size_t i = 0; i < pairs; ++i) {
    CreaseTag crease;
    crease.v0 = tag_index(tag.ints[2 * i], Ref::kTagVertex);
    crease.v1 = tag_index(tag.ints[2 * i + 1], Ref::kTagVertex);
    if (crease.v0 == crease.v1) {
      fail("t crease: pair " + std::to_string(i + 1) + " joins vertex " +
           std::to_string(crease.v0) + " to itself");
    }
    crease.sharpness = sharpness(tag.floats[tag.floats.size() == 1 ? 0 : i]);
    soup_.creases.push_back(crease);
  }
}

// `t corner k/1/0 v...` (one sharpness for all) or `k/k/0` (one per vertex).
void ObjParser::apply_corner(const Tag& tag) {
  if (tag.ints.empty() || !tag.strings.empty() ||
      (tag.floats.size() != 1 && tag.floats.size() != tag.ints.size())) {
    fail("t corner needs vertices and one sharpness for all of them or one per vertex");
  }
  for (std::size_t i = 0; i < tag.ints.size(); ++i) {
    CornerTag corner;
    corner.vertex = tag_index(tag.ints[i], Ref::kTagVertex);
    corner.sharpness = sharpness(tag.floats[tag.floats.size() == 1 ? 0 : i]);
    soup_.corners.push_back(corner);
  }
}

void ObjParser::apply_hole(const Tag& tag) {
  if (tag.ints.empty() || !tag.floats.empty() || !tag.strings.empty()) {
    fail("t hole takes face indices only (k/0/0)");
  }
  for (std::int64_t face : tag.ints) soup_.holes.push_back(tag_index(face, Ref::kTagFace));
}

void ObjParser::apply_interpolate_boundary(const Tag& tag) {
  if (tag.ints.size() != 1 || !tag.floats.empty() || !tag.strings.empty()) {
    fail("t interpolateboundary takes one integer (1/0/0)");
  }
  switch (tag.ints[0]) {
    case 0:
      warn("t interpolateboundary 0 (no boundary interpolation) is not supported; ignored");
      break;
    case 1: soup_.boundary_tag = BoundaryMode::kEdgeAndCorner; break;
    case 2: soup_.boundary_tag = BoundaryMode::kEdgeOnly; break;
    default:
      fail("t interpolateboundary must be 0, 1 or 2, not " + std::to_string(tag.ints[0]));
  }
}

// A tag's 0-based vertex or face index; one past the elements read so far is checked later.
std::uint32_t ObjParser::tag_index(std::int64_t value, Ref kind) {
  const char* what = kind == Ref::kTagFace ? "face" : "vertex";
  if (value < 0) fail(std::string("tag ") + what + " index " + std::to_string(value) + " is negative");
  if (value >= kMaxElements) fail(std::string("tag ") + what + " index is too large");
  const auto index = static_cast<std::uint32_t>(value);
  if (index >= count_of(kind)) pending_.push_back({line_, index, kind});
  return index;
}

std::string ObjParser::describe_pending(const PendingRef& ref) const {
  const std::string count = std::to_string(count_of(ref.kind));
  switch (ref.kind) {
    case Ref::kTagVertex:
      return "tag vertex " + std::to_string(ref.index) + " is past the " + count +
             " vertices of the file (tag indices start at 0)";
    case Ref::kTagFace:
      return "tag face " + std::to_string(ref.index) + " is past the " + count +
             " faces of the file (tag indices start at 0)";
    case Ref::kTexcoord:
      if (soup_.uvs.empty()) return "the face uses texture coordinates but the file has no vt lines";
      return "texture coordinate index " + std::to_string(ref.index + 1) + " is past the " +
             count + " vt lines of the file";
    case Ref::kNormal:
      if (normals_ == 0) return "the face uses normals but the file has no vn lines";
      return "normal index " + std::to_string(ref.index + 1) + " is past the " + count +
             " vn lines of the file";
    case Ref::kVertex: break;
  }
  return "vertex index " + std::to_string(ref.index + 1) + " is past the " + count +
         " vertices of the file";
}

PolygonSoup ObjParser::finish(std::size_t lines) {
  for (const PendingRef& ref : pending_) {
    if (ref.index >= count_of(ref.kind)) {
      throw InputError(file_, line_label(ref.line), describe_pending(ref));
    }
  }
  if (soup_.faces() == 0) {
    throw InputError(file_, "",
                     lines == 0 ? "no faces: the file is empty"
                                : "no faces (" + std::to_string(lines) + " lines, " +
                                      std::to_string(soup_.positions.size()) + " vertices)");
  }
  if (soup_.corner_uv.empty()) soup_.uvs.clear();  // vt lines no face uses
  resolve_materials();
  return std::move(soup_);
}

// True when `path` is absolute or resolves (through "..", symbolic links) outside `folder`.
bool outside(const std::filesystem::path& folder, const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const fs::path base = folder.empty() ? fs::path(".") : folder;
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(base, ec);
  const fs::path target = fs::weakly_canonical(path, ec);
  if (ec) return false;  // cannot be resolved: opening it fails with its own message
  const fs::path relative = target.lexically_relative(root);
  return relative.empty() || *relative.begin() == "..";
}

// `mtllib file...`: several names, or one name with spaces when the whole rest names a file.
// Relative names are relative to the OBJ's folder (the current folder for standard input).
void ObjParser::parse_mtllib(Fields& fields) {
  namespace fs = std::filesystem;
  const fs::path folder = soup_.source == "-" ? fs::path() : fs::path(soup_.source).parent_path();
  Fields names = fields;
  const std::string whole(fields.rest());
  if (whole.empty()) fail("mtllib needs a file name");
  std::vector<std::string> files;
  std::error_code ec;
  if (whole.find_first_of(" \t") != whole.npos && fs::is_regular_file(folder / whole, ec)) {
    files.push_back(whole);
  } else {
    while (const auto name = names.next()) files.emplace_back(*name);
  }
  for (const std::string& file : files) {
    const fs::path path = fs::path(file).is_absolute() ? fs::path(file) : folder / file;
    if (!mtl_files_.insert(path.lexically_normal().string()).second) continue;
    if (!options_.allow_external_paths && outside(folder, path)) {
      warn("mtllib " + path.string() +
           " is outside the OBJ's folder; not read (--allow-external-paths allows it)");
      continue;
    }
    load_mtl(path);
  }
}

// Reads one material library; a missing one is a warning (the surface does not need it),
// a malformed one an InputError naming the .mtl file.
void ObjParser::load_mtl(const std::filesystem::path& path) {
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type != std::filesystem::file_type::regular && type != std::filesystem::file_type::not_found) {
    // A device or FIFO could block or never end.
    warn("mtllib " + path.string() + " is not a regular file; not read");
    return;
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    warn("mtllib " + path.string() + ": cannot open (" + std::strerror(errno ? errno : ENOENT) +
         "); its materials are missing");
    return;
  }
  MtlLibrary library = read_mtl(in, path.string());
  for (SoupMaterial& material : library.materials) {
    const auto index = static_cast<std::uint32_t>(soup_.materials.size());
    if (material_index_.emplace(material.name, index).second) {
      soup_.materials.push_back(std::move(material));
    } else {
      warn("material '" + material.name + "' of " + path.string() +
           " is defined by an earlier mtllib too; the first definition is kept");
    }
  }
  for (std::string& w : library.warnings) soup_.warnings.push_back(std::move(w));
}

// `usemtl name`: the faces that follow use it. An empty name means no material.
void ObjParser::parse_usemtl(Fields& fields) {
  const std::string name(fields.rest());
  if (usemtl_names_.empty()) soup_.face_material.assign(soup_.faces(), kNoMaterial);
  if (name.empty()) {
    usemtl_ = kNoMaterial;
    if (usemtl_names_.empty()) usemtl_names_.emplace_back("", line_);  // marks "usemtl seen"
    return;
  }
  const auto [it, added] =
      usemtl_index_.emplace(name, static_cast<std::uint32_t>(usemtl_names_.size()));
  if (added) usemtl_names_.emplace_back(name, line_);
  usemtl_ = it->second;
}

// Maps face_material from usemtl names to materials, once every mtllib is read.
void ObjParser::resolve_materials() {
  std::vector<std::uint32_t> to_material(usemtl_names_.size(), kNoMaterial);
  for (std::size_t i = 0; i < usemtl_names_.size(); ++i) {
    const auto& [name, line] = usemtl_names_[i];
    if (name.empty()) continue;
    if (const auto it = material_index_.find(name); it != material_index_.end()) {
      to_material[i] = it->second;
    } else {
      soup_.warnings.push_back((file_.empty() ? "<stdin>" : file_) + ":line " +
                               std::to_string(line) + ": usemtl '" + name.substr(0, 80) +
                               "': no mtllib file defines this material; its faces have none");
    }
  }
  for (std::uint32_t& m : soup_.face_material) {
    if (m != kNoMaterial) m = to_material[m];
  }
}

// True when a line's last non-blank character is a continuation backslash.
bool continues(std::string_view line) {
  while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
  return !line.empty() && line.back() == '\\';
}

void drop_continuation(std::string& line) {
  while (!line.empty() && is_blank(line.back())) line.pop_back();
  line.back() = ' ';  // the backslash separates fields like a space
}

// Reserves the arrays for a file of `bytes` as if it held a vertex and a quad per kBytesPerPair
// bytes (a plain quad mesh has about 60): each array is then allocated once instead of
// growing by copies, whose fresh pages were two thirds of the page faults of reading and
// building a 200k-face mesh (perf record -e page-faults). Memory that is reserved and never
// used costs address space only. Capped, so that a huge file asks for no more than a few GiB
// up front; beyond that the arrays grow as usual.
void ObjParser::reserve_for(std::uintmax_t bytes) {
  constexpr std::uintmax_t kBytesPerPair = 48, kMostReserved = std::uintmax_t{1} << 26;
  const auto count = static_cast<std::size_t>(std::min(bytes / kBytesPerPair, kMostReserved));
  soup_.positions.reserve(count);
  soup_.face_vertices.reserve(4 * count);
  soup_.face_offsets.reserve(count + 1);
  soup_.face_origin.reserve(count);
}

// read_obj, with the size of the input when it is known (0: not known).
PolygonSoup read_obj_of_size(std::istream& in, const std::string& source_name, const ObjOptions& options,
                             std::uintmax_t bytes) {
  const std::string file = message_name(source_name);
  LineReader reader(in, file);
  ObjParser parser(source_name, options);
  parser.reserve_for(bytes);
  std::string joined;
  std::string_view line;
  for (;;) {
    // Plain lines are read in place (the fast path); the first may start with a byte order
    // mark, which parse_line looks at.
    if (reader.number() > 0) {
      if (const char* end = parser.read_plain_line(reader.peek(), reader.number() + 1)) {
        reader.consume_line(end);
        continue;
      }
    }
    if (!reader.next(line)) break;
    const std::size_t number = reader.number();
    if (continues(line) && Fields(line).next().has_value()) {
      joined.assign(line);
      drop_continuation(joined);
      while (reader.next(line)) {
        joined.append(line);
        if (!continues(line)) break;
        drop_continuation(joined);
      }
      line = joined;
    }
    parser.parse_line(line, number);
  }
  return parser.finish(reader.number());
}

}  // namespace

PolygonSoup read_obj(std::istream& in, const std::string& source_name, const ObjOptions& options) {
  return read_obj_of_size(in, source_name, options, 0);
}

PolygonSoup read_obj_file(const std::string& path, const ObjOptions& options) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) {
    throw InputError(path, "", std::string("cannot open: ") + std::strerror(EISDIR));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  // The size only sizes the reservation: a pipe or a device reads with none.
  const std::uintmax_t size = std::filesystem::is_regular_file(status) ? std::filesystem::file_size(path, ec) : 0;
  return read_obj_of_size(in, path, options, ec ? 0 : size);
}

}  // namespace fdtess
