#include "pats/common/pcd_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

namespace pats::common {

namespace {

struct PcdField {
  std::string name;
  int size = 0;     // bytes per element: 1, 2, 4 or 8
  char type = 'F';  // 'F' float, 'U' unsigned, 'I' signed
  int count = 1;    // elements
  int offset = 0;   // byte offset inside a point
};

/// The header's description of the data.
struct PcdLayout {
  int width = 0;
  int height = 0;
  std::vector<PcdField> fields;
  std::size_t pointStep = 0;
  PcdEncoding encoding = PcdEncoding::kBinary;
  std::size_t bodyOffset = 0;  // first byte after the DATA line

  std::size_t pointCount() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  std::size_t valuesPerPoint() const {
    std::size_t n = 0;
    for (const PcdField& f : fields) n += static_cast<std::size_t>(f.count);
    return n;
  }
  const PcdField* field(const std::string& name) const {
    for (const PcdField& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  }
};

/// No real header is this long; a file without a DATA line within it is not a PCD file.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
constexpr std::size_t kCompressedPreamble = 2 * sizeof(std::uint32_t);
// LZF format limits.
constexpr unsigned kLzfMaxLiteral = 32;
constexpr unsigned kLzfShortLengthLimit = 7;
constexpr unsigned kLzfMinMatch = 3;
constexpr std::size_t kLzfMaxMatch = kLzfShortLengthLimit + 255 + 2;
constexpr std::size_t kLzfMaxOffset = 1 << 13;
constexpr int kLzfHashBits = 14;
constexpr int kAsciiFloatDigits = 9;

[[noreturn]] void fail(const std::string& name, const std::string& why) {
  throw PcdError(name + ": " + why);
}

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> out;
  for (std::string t; is >> t;) out.push_back(t);
  return out;
}

long long parseInteger(const std::string& name, const std::string& key, const std::string& t) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(name, key + ": '" + t + "' is not an integer");
  return v;
}

bool allZero(std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes)
    if (b != 0) return false;
  return true;
}

std::uint32_t readU32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

void appendU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

/// A token for an error message: at most a few characters, non-printable bytes as '?'.
std::string shown(std::string_view token) {
  constexpr std::size_t kShownChars = 24;
  std::string out;
  for (char c : token.substr(0, kShownChars))
    out += (c >= ' ' && c <= '~') ? c : '?';
  if (token.size() > kShownChars) out += "...";
  return "'" + out + "'";
}

/// Writes one ASCII token as element bytes of the field's type.
void storeAscii(const std::string& name, const PcdField& f, const char* begin, const char* end,
                std::uint8_t* dst) {
  const std::string token(begin, end);
  if (f.type == 'F') {
    char* stop = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &stop);
    if (stop != token.c_str() + token.size())
      fail(name, "field " + f.name + ": " + shown(token) + " is not a number");
    if (f.size == 4) {
      const float x = static_cast<float>(v);
      std::memcpy(dst, &x, sizeof x);
    } else {
      std::memcpy(dst, &v, sizeof v);
    }
    return;
  }
  const int bits = f.size * 8;
  if (f.type == 'U') {
    unsigned long long v = 0;
    const auto [p, ec] = std::from_chars(begin, end, v);
    if (ec != std::errc() || p != end || (bits < 64 && v >> bits))
      fail(name, "field " + f.name + ": " + shown(token) + " is not a " + std::to_string(bits) +
                     "-bit unsigned integer");
    std::memcpy(dst, &v, static_cast<std::size_t>(f.size));  // little-endian low bytes
    return;
  }
  long long v = 0;
  const auto [p, ec] = std::from_chars(begin, end, v);
  const long long lo = bits < 64 ? -(1LL << (bits - 1)) : std::numeric_limits<long long>::min();
  const long long hi = bits < 64 ? (1LL << (bits - 1)) - 1 : std::numeric_limits<long long>::max();
  if (ec != std::errc() || p != end || v < lo || v > hi)
    fail(name, "field " + f.name + ": " + shown(token) + " is not a " + std::to_string(bits) +
                   "-bit signed integer");
  std::memcpy(dst, &v, static_cast<std::size_t>(f.size));
}

/// A float element (size 4 or 8) as double.
double floatValue(const PcdField& f, const std::uint8_t* src) {
  if (f.size == 4) {
    float x;
    std::memcpy(&x, src, sizeof x);
    return x;
  }
  double v;
  std::memcpy(&v, src, sizeof v);
  return v;
}

void formatAscii(const PcdField& f, const std::uint8_t* src, std::string& out) {
  char buf[64];
  if (f.type == 'F') {
    const double v = floatValue(f, src);
    if (std::isnan(v))
      out += "nan";
    else {
      std::snprintf(buf, sizeof buf, "%.*g", kAsciiFloatDigits, v);
      out += buf;
    }
    return;
  }
  if (f.type == 'U') {
    unsigned long long v = 0;
    std::memcpy(&v, src, static_cast<std::size_t>(f.size));
    out += std::to_string(v);
    return;
  }
  long long v = 0;
  std::memcpy(&v, src, static_cast<std::size_t>(f.size));
  const int unused = 64 - 8 * f.size;  // sign-extend
  if (unused > 0) v = static_cast<long long>(static_cast<unsigned long long>(v) << unused) >> unused;
  out += std::to_string(v);
}

}  // namespace

std::vector<std::uint8_t> lzfDecompress(std::span<const std::uint8_t> in,
                                        std::size_t expectedSize) {
  std::vector<std::uint8_t> out;
  out.reserve(std::min(expectedSize, lzfMaxDecompressedSize(in.size())));
  std::size_t ip = 0;
  while (ip < in.size()) {
    const unsigned ctrl = in[ip++];
    if (ctrl < kLzfMaxLiteral) {
      const std::size_t len = ctrl + 1;
      if (ip + len > in.size()) throw PcdError("LZF: a literal run reaches past the input");
      if (out.size() + len > expectedSize) throw PcdError("LZF: output larger than announced");
      out.insert(out.end(), in.begin() + static_cast<std::ptrdiff_t>(ip),
                 in.begin() + static_cast<std::ptrdiff_t>(ip + len));
      ip += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == kLzfShortLengthLimit) {
      if (ip >= in.size()) throw PcdError("LZF: truncated match length");
      len += in[ip++];
    }
    if (ip >= in.size()) throw PcdError("LZF: truncated match offset");
    const std::size_t back = ((static_cast<std::size_t>(ctrl) & 0x1f) << 8) + in[ip++] + 1;
    if (back > out.size()) throw PcdError("LZF: a back reference points before the output");
    len += 2;
    if (out.size() + len > expectedSize) throw PcdError("LZF: output larger than announced");
    std::size_t ref = out.size() - back;
    for (std::size_t k = 0; k < len; ++k) out.push_back(out[ref + k]);  // may overlap
  }
  if (out.size() != expectedSize)
    throw PcdError("LZF: decompressed " + std::to_string(out.size()) + " bytes, expected " +
                   std::to_string(expectedSize));
  return out;
}

std::vector<std::uint8_t> lzfCompress(std::span<const std::uint8_t> in) {
  std::vector<std::uint8_t> out;
  std::vector<std::int64_t> table(std::size_t{1} << kLzfHashBits, -1);
  std::vector<std::uint8_t> literal;
  const auto flush = [&] {
    if (literal.empty()) return;
    out.push_back(static_cast<std::uint8_t>(literal.size() - 1));
    out.insert(out.end(), literal.begin(), literal.end());
    literal.clear();
  };
  std::size_t ip = 0;
  const std::size_t n = in.size();
  while (ip < n) {
    bool matched = false;
    if (ip + kLzfMinMatch <= n) {
      const std::uint32_t key = (static_cast<std::uint32_t>(in[ip]) << 16) |
                                (static_cast<std::uint32_t>(in[ip + 1]) << 8) | in[ip + 2];
      const std::size_t h = ((key * 2654435761u) >> (32 - kLzfHashBits));
      const std::int64_t ref = table[h];
      table[h] = static_cast<std::int64_t>(ip);
      if (ref >= 0 && ip - static_cast<std::size_t>(ref) <= kLzfMaxOffset &&
          in[static_cast<std::size_t>(ref)] == in[ip] &&
          in[static_cast<std::size_t>(ref) + 1] == in[ip + 1] &&
          in[static_cast<std::size_t>(ref) + 2] == in[ip + 2]) {
        const std::size_t r = static_cast<std::size_t>(ref);
        std::size_t len = kLzfMinMatch;
        const std::size_t maxLen = std::min(kLzfMaxMatch, n - ip);
        while (len < maxLen && in[r + len] == in[ip + len]) ++len;
        flush();
        const std::size_t back = ip - r - 1;
        const std::size_t l = len - 2;
        if (l < kLzfShortLengthLimit) {
          out.push_back(static_cast<std::uint8_t>((l << 5) | (back >> 8)));
        } else {
          out.push_back(static_cast<std::uint8_t>((kLzfShortLengthLimit << 5) | (back >> 8)));
          out.push_back(static_cast<std::uint8_t>(l - kLzfShortLengthLimit));
        }
        out.push_back(static_cast<std::uint8_t>(back & 0xff));
        ip += len;
        matched = true;
      }
    }
    if (!matched) {
      literal.push_back(in[ip++]);
      if (literal.size() == kLzfMaxLiteral) flush();
    }
  }
  flush();
  return out;
}


std::size_t lzfMaxDecompressedSize(std::size_t compressedSize) {
  constexpr std::size_t kLongMatchBytes = 3;  // control, length and offset bytes
  return (compressedSize + kLongMatchBytes - 1) / kLongMatchBytes * kLzfMaxMatch;
}

namespace {

/// Reads the header up to and including the DATA line.
PcdLayout parseHeader(std::span<const std::uint8_t> bytes, const std::string& name) {
  PcdLayout layout;
  std::vector<std::string> fieldNames;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long points = -1;
  bool haveWidth = false, haveHeight = false, haveVersion = false, haveData = false;
  std::size_t pos = 0;
  int lineNo = 0;
  while (!haveData) {
    if (pos >= bytes.size() || pos > kMaxHeaderBytes)
      fail(name, "no DATA line: not a PCD file or a truncated header");
    std::size_t eol = pos;
    while (eol < bytes.size() && bytes[eol] != '\n') ++eol;
    std::string line(reinterpret_cast<const char*>(bytes.data()) + pos, eol - pos);
    pos = eol < bytes.size() ? eol + 1 : eol;
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> t = tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    const std::string& key = t[0];
    const std::string where = "header line " + std::to_string(lineNo) + " (" + shown(key) + ")";
    const std::vector<std::string> args(t.begin() + 1, t.end());
    if (key == "VERSION") {
      if (args.size() != 1 || (args[0] != "0.7" && args[0] != ".7"))
        fail(name, where + ": only PCD version 0.7 is supported");
      haveVersion = true;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (args.empty()) fail(name, where + ": no field names");
      fieldNames = args;
    } else if (key == "SIZE") {
      sizes.clear();
      for (const std::string& a : args) {
        const long long s = parseInteger(name, where, a);
        if (s != 1 && s != 2 && s != 4 && s != 8)
          fail(name, where + ": field size " + a + " is not 1, 2, 4 or 8");
        sizes.push_back(static_cast<int>(s));
      }
    } else if (key == "TYPE") {
      types.clear();
      for (const std::string& a : args) {
        if (a.size() != 1 || (a[0] != 'F' && a[0] != 'U' && a[0] != 'I'))
          fail(name, where + ": type " + shown(a) + " is not F, U or I");
        types.push_back(a[0]);
      }
    } else if (key == "COUNT") {
      counts.clear();
      for (const std::string& a : args) {
        const long long c = parseInteger(name, where, a);
        if (c < 1 || c > std::numeric_limits<int>::max()) fail(name, where + ": bad count " + a);
        counts.push_back(static_cast<int>(c));
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (args.size() != 1) fail(name, where + ": expects one number");
      const long long v = parseInteger(name, where, args[0]);
      if (v < (key == "POINTS" ? 0 : 1) || v > std::numeric_limits<int>::max())
        fail(name, where + ": out of range");
      if (key == "WIDTH") layout.width = static_cast<int>(v), haveWidth = true;
      if (key == "HEIGHT") layout.height = static_cast<int>(v), haveHeight = true;
      if (key == "POINTS") points = v;
    } else if (key == "VIEWPOINT") {
      if (args.size() != 7) fail(name, where + ": expects 7 numbers");
    } else if (key == "DATA") {
      if (args.size() != 1) fail(name, where + ": expects one encoding");
      if (args[0] == "ascii")
        layout.encoding = PcdEncoding::kAscii;
      else if (args[0] == "binary")
        layout.encoding = PcdEncoding::kBinary;
      else if (args[0] == "binary_compressed")
        layout.encoding = PcdEncoding::kBinaryCompressed;
      else
        fail(name, where + ": unknown encoding " + shown(args[0]));
      haveData = true;
    } else {
      fail(name, where + ": unknown header keyword");
    }
  }
  layout.bodyOffset = pos;
  if (!haveVersion) fail(name, "the header has no VERSION line");
  if (fieldNames.empty()) fail(name, "the header has no FIELDS line");
  if (counts.empty()) counts.assign(fieldNames.size(), 1);
  if (sizes.size() != fieldNames.size() || types.size() != fieldNames.size() ||
      counts.size() != fieldNames.size())
    fail(name, "FIELDS, SIZE, TYPE and COUNT list different numbers of fields (" +
                   std::to_string(fieldNames.size()) + ", " + std::to_string(sizes.size()) + ", " +
                   std::to_string(types.size()) + ", " + std::to_string(counts.size()) + ")");
  if (!haveWidth || !haveHeight) fail(name, "the header lacks WIDTH or HEIGHT");
  const long long expectedPoints = static_cast<long long>(layout.width) * layout.height;
  if (points >= 0 && points != expectedPoints)
    fail(name, "POINTS " + std::to_string(points) + " differs from WIDTH x HEIGHT = " +
                   std::to_string(expectedPoints));
  std::size_t step = 0;
  for (std::size_t i = 0; i < fieldNames.size(); ++i) {
    if (types[i] == 'F' && sizes[i] != 4 && sizes[i] != 8)
      fail(name, "field " + fieldNames[i] + ": a float must have size 4 or 8");
    layout.fields.push_back(
        {fieldNames[i], sizes[i], types[i], counts[i], static_cast<int>(step)});
    step += static_cast<std::size_t>(sizes[i]) * static_cast<std::size_t>(counts[i]);
    if (step > kMaxPcdBytes)
      fail(name, "field " + fieldNames[i] + ": COUNT " + std::to_string(counts[i]) +
                     " makes a point larger than pats reads (" + std::to_string(kMaxPcdBytes) +
                     " bytes)");
  }
  layout.pointStep = step;
  const std::size_t n = layout.pointCount();
  if (n > kMaxPcdBytes / step)
    fail(name, std::to_string(n) + " points of " + std::to_string(step) +
                   " bytes are more than pats reads (" + std::to_string(kMaxPcdBytes) + " bytes)");
  return layout;
}

/// Where one field's elements lie: point i's first element at base + i · stride.
struct FieldData {
  const std::uint8_t* base = nullptr;
  std::size_t stride = 0;
};

/// One coordinate as float; NaN unless finite (a point without a return).
float coordinate(const PcdField& f, const std::uint8_t* p) {
  const auto x = static_cast<float>(floatValue(f, p));
  return std::isfinite(x) ? x : std::numeric_limits<float>::quiet_NaN();
}

/// The recognised fields of the data, located by `locate`, into an OrganizedCloud.
template <class Locate>
OrganizedCloud toCloud(const PcdLayout& layout, const std::string& name, Locate locate) {
  const PcdField* xyz[3] = {layout.field("x"), layout.field("y"), layout.field("z")};
  for (const PcdField* f : xyz) {
    if (f == nullptr) fail(name, "no x, y and z fields (FIELDS names no point coordinates)");
    if (f->type != 'F' || f->count != 1)
      fail(name, "field " + f->name + " must be one float (TYPE F, COUNT 1)");
  }
  const PcdField* colour = layout.field("rgba");
  if (colour == nullptr) colour = layout.field("rgb");
  if (colour != nullptr && (colour->size != 4 || colour->count != 1))
    fail(name, "field " + colour->name + " must be one 4-byte value (SIZE 4, COUNT 1)");
  const PcdField* label = layout.field("label");
  if (label != nullptr && (label->size != 4 || label->type == 'F' || label->count != 1))
    fail(name, "field label must be one 4-byte integer (SIZE 4, TYPE U or I, COUNT 1)");

  OrganizedCloud cloud;
  cloud.width = layout.width;
  cloud.height = layout.height;
  const std::size_t n = layout.pointCount();
  cloud.points.resize(n);
  const FieldData x = locate(*xyz[0]), y = locate(*xyz[1]), z = locate(*xyz[2]);
  for (std::size_t i = 0; i < n; ++i) {
    CloudPoint& p = cloud.points[i];
    p.x = coordinate(*xyz[0], x.base + i * x.stride);
    p.y = coordinate(*xyz[1], y.base + i * y.stride);
    p.z = coordinate(*xyz[2], z.base + i * z.stride);
    if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z))
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  }
  constexpr std::uint32_t kRgbMask = 0x00FFFFFFu;
  const auto read32 = [n](const FieldData& d, std::vector<std::uint32_t>& out, std::uint32_t mask) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t v;
      std::memcpy(&v, d.base + i * d.stride, sizeof v);
      out[i] = v & mask;
    }
  };
  if (colour != nullptr) read32(locate(*colour), cloud.rgb, kRgbMask);
  if (label != nullptr) read32(locate(*label), cloud.labels, ~std::uint32_t{0});
  return cloud;
}

}  // namespace

OrganizedCloud parsePcd(std::span<const std::uint8_t> bytes, const std::string& name) {
  const PcdLayout layout = parseHeader(bytes, name);
  const std::size_t n = layout.pointCount();
  const std::size_t step = layout.pointStep;
  const std::size_t total = n * step;
  const std::span<const std::uint8_t> body = bytes.subspan(layout.bodyOffset);
  if (!body.empty() && allZero(body))
    fail(name, "the " + std::to_string(body.size()) +
                   " bytes after the header are all zero (an interrupted copy?)");
  const auto pointMajor = [&layout](const std::uint8_t* data) {
    return [data, &layout](const PcdField& f) {
      return FieldData{data + f.offset, layout.pointStep};
    };
  };

  if (layout.encoding == PcdEncoding::kBinary) {
    if (body.size() < total)
      fail(name, "binary data truncated: " + std::to_string(body.size()) + " of " +
                     std::to_string(total) + " bytes (" + std::to_string(n) + " points of " +
                     std::to_string(step) + ")");
    if (!allZero(body.subspan(total))) fail(name, "unexpected non-zero bytes after the data");
    return toCloud(layout, name, pointMajor(body.data()));
  }

  if (layout.encoding == PcdEncoding::kBinaryCompressed) {
    if (body.size() < kCompressedPreamble) fail(name, "compressed data truncated (no sizes)");
    const std::size_t packed = readU32(body.data());
    const std::size_t unpacked = readU32(body.data() + sizeof(std::uint32_t));
    const std::size_t available = body.size() - kCompressedPreamble;
    if (unpacked != total)
      fail(name, "compressed data unpacks to " + std::to_string(unpacked) + " bytes, but " +
                     std::to_string(n) + " points of " + std::to_string(step) + " bytes need " +
                     std::to_string(total));
    if (available < packed)
      fail(name, "compressed data truncated: " + std::to_string(available) + " of " +
                     std::to_string(packed) + " bytes");
    if (lzfMaxDecompressedSize(packed) < total)
      fail(name, std::to_string(packed) + " bytes of LZF cannot unpack to " +
                     std::to_string(total) + " bytes");
    // PCL's writer may leave zero padding after the stream (the mOSD files carry 3889 bytes).
    if (!allZero(body.subspan(kCompressedPreamble + packed)))
      fail(name, "unexpected non-zero bytes after the compressed data");
    std::vector<std::uint8_t> fieldMajor;
    try {
      fieldMajor = lzfDecompress(body.subspan(kCompressedPreamble, packed), total);
    } catch (const PcdError& e) {
      fail(name, e.what());
    }
    // Field-major: all elements of the first field, then the second's, ...
    std::vector<std::size_t> start;
    std::size_t at = 0;
    for (const PcdField& f : layout.fields) {
      start.push_back(at);
      at += n * static_cast<std::size_t>(f.size) * static_cast<std::size_t>(f.count);
    }
    return toCloud(layout, name, [&](const PcdField& f) {
      const auto k = static_cast<std::size_t>(&f - layout.fields.data());
      return FieldData{fieldMajor.data() + start[k],
                       static_cast<std::size_t>(f.size) * static_cast<std::size_t>(f.count)};
    });
  }

  // ASCII: whitespace-separated values in field order; each takes a character and a separator,
  // so the body bounds the point count before the buffer is allocated.
  const std::size_t values = n * layout.valuesPerPoint();
  if (values > body.size() / 2 + 1)
    fail(name, "ascii data truncated: " + std::to_string(body.size()) + " bytes cannot hold " +
                   std::to_string(n) + " points of " + std::to_string(layout.valuesPerPoint()) +
                   " values");
  std::vector<std::uint8_t> data(total, 0);
  const char* p = reinterpret_cast<const char*>(body.data());
  const char* end = p + body.size();
  const auto isSpace = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  for (std::size_t i = 0; i < n; ++i) {
    for (const PcdField& f : layout.fields) {
      for (int e = 0; e < f.count; ++e) {
        while (p < end && isSpace(*p)) ++p;
        if (p == end)
          fail(name, "ascii data ends at point " + std::to_string(i) + " of " + std::to_string(n));
        const char* b = p;
        while (p < end && !isSpace(*p)) ++p;
        storeAscii(name, f, b, p,
                   data.data() + i * step + static_cast<std::size_t>(f.offset) +
                       static_cast<std::size_t>(e) * static_cast<std::size_t>(f.size));
      }
    }
  }
  while (p < end && isSpace(*p)) ++p;
  if (p != end) fail(name, "unexpected values after the last point");
  return toCloud(layout, name, pointMajor(data.data()));
}

OrganizedCloud readPcd(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail(path, std::filesystem::exists(path, ec) ? "not a regular file"
                                                 : "cannot open the file: no such file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot read the file size: " + ec.message());
  if (size > kMaxPcdBytes)
    fail(path, "the file is " + std::to_string(size) + " bytes, more than pats reads (" +
                   std::to_string(kMaxPcdBytes) + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open the file: ") + std::strerror(errno));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) fail(path, "read error (file shrank?)");
  return parsePcd(bytes, path);
}

std::vector<std::uint8_t> writePcd(const OrganizedCloud& cloud, PcdEncoding encoding) {
  const std::size_t n = cloud.size();
  if (cloud.points.size() != n || (!cloud.rgb.empty() && cloud.rgb.size() != n) ||
      (!cloud.labels.empty() && cloud.labels.size() != n))
    throw PcdError("writePcd: the cloud's channels do not hold width x height = " +
                   std::to_string(n) + " points");
  std::vector<PcdField> fields = {{"x", 4, 'F', 1, 0}, {"y", 4, 'F', 1, 4}, {"z", 4, 'F', 1, 8}};
  if (!cloud.rgb.empty()) fields.push_back({"rgb", 4, 'U', 1, 4 * static_cast<int>(fields.size())});
  if (!cloud.labels.empty())
    fields.push_back({"label", 4, 'U', 1, 4 * static_cast<int>(fields.size())});
  const std::size_t step = 4 * fields.size();
  std::vector<std::uint8_t> data(n * step);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* dst = data.data() + i * step;
    std::memcpy(dst, &cloud.points[i], 3 * sizeof(float));
    std::size_t next = 3 * sizeof(float);
    if (!cloud.rgb.empty()) std::memcpy(dst + next, &cloud.rgb[i], 4), next += 4;
    if (!cloud.labels.empty()) std::memcpy(dst + next, &cloud.labels[i], 4);
  }

  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const PcdField& f : fields) h << ' ' << f.name;
  h << "\nSIZE";
  for (const PcdField& f : fields) h << ' ' << f.size;
  h << "\nTYPE";
  for (const PcdField& f : fields) h << ' ' << f.type;
  h << "\nCOUNT";
  for (const PcdField& f : fields) h << ' ' << f.count;
  h << "\nWIDTH " << cloud.width << "\nHEIGHT " << cloud.height
    << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA "
    << (encoding == PcdEncoding::kAscii
            ? "ascii"
            : encoding == PcdEncoding::kBinary ? "binary" : "binary_compressed")
    << "\n";
  const std::string header = h.str();
  std::vector<std::uint8_t> out(header.begin(), header.end());
  if (encoding == PcdEncoding::kBinary) {
    out.insert(out.end(), data.begin(), data.end());
  } else if (encoding == PcdEncoding::kBinaryCompressed) {
    std::vector<std::uint8_t> fieldMajor;
    fieldMajor.reserve(data.size());
    for (const PcdField& f : fields)
      for (std::size_t i = 0; i < n; ++i) {
        const auto* src = data.data() + i * step + static_cast<std::size_t>(f.offset);
        fieldMajor.insert(fieldMajor.end(), src, src + f.size);
      }
    const std::vector<std::uint8_t> packed = lzfCompress(fieldMajor);
    appendU32(out, static_cast<std::uint32_t>(packed.size()));
    appendU32(out, static_cast<std::uint32_t>(fieldMajor.size()));
    out.insert(out.end(), packed.begin(), packed.end());
  } else {
    std::string text;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (k > 0) text += ' ';
        formatAscii(fields[k], data.data() + i * step + static_cast<std::size_t>(fields[k].offset),
                    text);
      }
      text += '\n';
    }
    out.insert(out.end(), text.begin(), text.end());
  }
  return out;
}

}  // namespace pats::common
