#include "voxprm/sensor/point_cloud.h"

#include <lzf.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <optional>
#include <system_error>
#include <tuple>
#include <utility>

#include "voxprm/core/error.h"
#include "voxprm/core/file_io.h"
#include "voxprm/sensor/text_scan.h"

namespace voxprm {
namespace {

using sensor_detail::LineReader;
using sensor_detail::numberText;
using sensor_detail::parseCount;
using sensor_detail::parseDouble;
using sensor_detail::splitWords;
using sensor_detail::trimmed;

static_assert(std::endian::native == std::endian::little,
              "the binary readers assume a little-endian host");

std::string quoted(const std::string& name) { return "point cloud file '" + name + "'"; }
std::string at(const std::string& name, std::uint64_t line) {
  return name + ":" + std::to_string(line) + ": ";
}

// ---- scalar types ------------------------------------------------------------------------

enum class Scalar : std::uint8_t { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

int sizeOf(Scalar t) {
  switch (t) {
    case Scalar::i8:
    case Scalar::u8:
      return 1;
    case Scalar::i16:
    case Scalar::u16:
      return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32:
      return 4;
    default:
      return 8;
  }
}

bool isFloat(Scalar t) { return t == Scalar::f32 || t == Scalar::f64; }

template <class T>
T load(const char* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof v);
  } else {
    char b[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
    std::memcpy(&v, b, sizeof v);
  }
  return v;
}

double decode(const char* p, Scalar t, bool swap) {
  switch (t) {
    case Scalar::i8:
      return load<std::int8_t>(p, false);
    case Scalar::u8:
      return load<std::uint8_t>(p, false);
    case Scalar::i16:
      return load<std::int16_t>(p, swap);
    case Scalar::u16:
      return load<std::uint16_t>(p, swap);
    case Scalar::i32:
      return load<std::int32_t>(p, swap);
    case Scalar::u32:
      return load<std::uint32_t>(p, swap);
    case Scalar::i64:
      return static_cast<double>(load<std::int64_t>(p, swap));
    case Scalar::u64:
      return static_cast<double>(load<std::uint64_t>(p, swap));
    case Scalar::f32:
      return load<float>(p, swap);
    case Scalar::f64:
      return load<double>(p, swap);
  }
  return 0;
}

// An intensity as float: a float is copied as it is (a conversion through double could change a
// NaN's bits), any other type converted.
float decodeFloat(const char* p, Scalar t, bool swap) {
  return t == Scalar::f32 ? load<float>(p, swap) : static_cast<float>(decode(p, t, swap));
}

// a * b + c for byte counts, saturating at UINT64_MAX instead of wrapping.
std::uint64_t bytesFor(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0) {
  std::uint64_t v = 0;
  if (__builtin_mul_overflow(a, b, &v) || __builtin_add_overflow(v, c, &v)) return UINT64_MAX;
  return v;
}

// ---- collecting points -------------------------------------------------------------------

/// Appends points after checking them: a NaN coordinate is a no-return (counted, skipped), an
/// infinite one or one beyond float's range an error. `where` gives the message's prefix (the
/// file and line, or the file) and `value(axis)` the offending value as text.
class Collector {
 public:
  Collector(PointCloud& cloud, bool has_intensity, const char* element)
      : cloud_(cloud), has_intensity_(has_intensity), element_(element) {}

  void reserve(std::uint64_t n, const std::string& name, std::uint64_t limit) {
    const std::uint64_t per = 12 + (has_intensity_ ? 4 : 0);
    requireMemory(bytesFor(n, per), limit, "point cloud '" + name + "'",
                  std::to_string(n) + " points at " + std::to_string(per) + " B per point");
    cloud_.points.reserve(n);
    if (has_intensity_) cloud_.intensity.reserve(n);
  }

  template <class Where, class Value>
  void add(const double (&c)[3], float intensity, std::uint64_t index, Where&& where,
           Value&& value) {
    if (std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2])) {
      ++cloud_.skipped_no_return;
      return;
    }
    const Vec3f p(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
    if (!p.allFinite()) [[unlikely]] {
      for (int a = 0; a < 3; ++a) {
        if (std::isfinite(p[a])) continue;
        static constexpr const char* kAxis[] = {"x", "y", "z"};
        throw InputError(where() + element_ + " " + std::to_string(index) +
                         (std::isinf(c[a]) ? " has an infinite coordinate ("
                                           : " has a coordinate beyond float's range (") +
                         kAxis[a] + " = " + value(a) + ")");
      }
    }
    cloud_.points.push_back(p);
    if (has_intensity_) cloud_.intensity.push_back(intensity);
  }

 private:
  PointCloud& cloud_;
  bool has_intensity_;
  const char* element_;
};

// ---- PLY ---------------------------------------------------------------------------------

struct PlyProperty {
  std::string name;
  bool list{false};
  Scalar type{Scalar::f32};       // the scalar's, or the list items'
  Scalar count_type{Scalar::u8};  // a list's count
  std::uint64_t line{0};
};

struct PlyElement {
  std::string name;
  std::uint64_t count{0};
  std::vector<PlyProperty> props;
};

std::optional<Scalar> plyType(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::i8;
  if (t == "uchar" || t == "uint8") return Scalar::u8;
  if (t == "short" || t == "int16") return Scalar::i16;
  if (t == "ushort" || t == "uint16") return Scalar::u16;
  if (t == "int" || t == "int32") return Scalar::i32;
  if (t == "uint" || t == "uint32") return Scalar::u32;
  if (t == "float" || t == "float32") return Scalar::f32;
  if (t == "double" || t == "float64") return Scalar::f64;
  return std::nullopt;
}

enum class PlyFormat { ascii, little, big };

struct PlyHeader {
  PlyFormat format{PlyFormat::ascii};
  std::vector<PlyElement> elements;
  std::size_t body{0};         // the first byte after "end_header\n"
  std::uint64_t body_line{0};  // the number of the header's last line
};

PlyHeader parsePlyHeader(std::string_view bytes, const std::string& name) {
  if (bytes.substr(0, 3) != "ply")
    throw InputError(quoted(name) + " is not a PLY file (it does not start with 'ply')");
  LineReader lines(bytes);
  std::string_view line;
  lines.next(line);
  if (trimmed(line) != "ply")
    throw InputError(at(name, 1) + "expected 'ply', got '" + std::string(trimmed(line)) + "'");
  PlyHeader h;
  bool have_format = false;
  std::vector<std::string_view> w;
  while (true) {
    if (!lines.next(line))
      throw InputError(quoted(name) + " is a PLY file whose header has no 'end_header'");
    const std::uint64_t n = lines.lineNo();
    const std::string_view t = trimmed(line);
    splitWords(t, w);
    if (w.empty()) continue;
    const std::string_view kw = w[0];
    if (kw == "end_header") {
      if (!have_format)
        throw InputError(quoted(name) + " has a PLY header without a 'format' line");
      h.body = lines.position();
      h.body_line = n;
      return h;
    }
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "format") {
      if (w.size() != 3)
        throw InputError(at(name, n) +
                         "expected 'format <ascii|binary_little_endian|"
                         "binary_big_endian> 1.0', got '" +
                         std::string(t) + "'");
      if (w[1] == "ascii") {
        h.format = PlyFormat::ascii;
      } else if (w[1] == "binary_little_endian") {
        h.format = PlyFormat::little;
      } else if (w[1] == "binary_big_endian") {
        h.format = PlyFormat::big;
      } else {
        throw InputError(at(name, n) + "unknown PLY format '" + std::string(w[1]) +
                         "' (valid: ascii, binary_little_endian, binary_big_endian)");
      }
      have_format = true;
    } else if (kw == "element") {
      PlyElement e;
      if (w.size() != 3)
        throw InputError(at(name, n) + "expected 'element <name> <count>', got '" + std::string(t) +
                         "'");
      e.name = w[1];
      if (!parseCount(w[2], e.count))
        throw InputError(at(name, n) + "element '" + e.name + "' has a count '" +
                         std::string(w[2]) + "' that is not a whole number");
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty())
        throw InputError(at(name, n) + "a property before any element: '" + std::string(t) + "'");
      PlyProperty p;
      p.line = n;
      const auto type = [&](std::string_view s) {
        const auto st = plyType(s);
        if (!st)
          throw InputError(at(name, n) + "unknown PLY property type '" + std::string(s) +
                           "' (valid: char, uchar, short, ushort, int, uint, float, double, "
                           "int8 ... float64)");
        return *st;
      };
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        p.count_type = type(w[2]);
        p.type = type(w[3]);
        if (isFloat(p.count_type))
          throw InputError(at(name, n) + "list property '" + std::string(w[4]) +
                           "' has a floating-point count type '" + std::string(w[2]) + "'");
        p.name = w[4];
      } else if (w.size() == 3 && w[1] != "list") {
        p.type = type(w[1]);
        p.name = w[2];
      } else {
        throw InputError(at(name, n) +
                         "expected 'property <type> <name>' or 'property list "
                         "<count type> <item type> <name>', got '" +
                         std::string(t) + "'");
      }
      h.elements.back().props.push_back(std::move(p));
    } else {
      throw InputError(at(name, n) + "unknown PLY header line '" + std::string(t) + "'");
    }
  }
}

// Which properties of the vertex element are x, y, z and intensity (-1 when absent).
struct VertexFields {
  int x{-1}, y{-1}, z{-1}, intensity{-1};
  [[nodiscard]] int of(int axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
};

VertexFields vertexFields(const PlyElement& v, const std::string& name) {
  VertexFields f;
  for (int i = 0; i < static_cast<int>(v.props.size()); ++i) {
    const PlyProperty& p = v.props[i];
    int* slot = p.name == "x"           ? &f.x
                : p.name == "y"         ? &f.y
                : p.name == "z"         ? &f.z
                : p.name == "intensity" ? &f.intensity
                                        : nullptr;
    if (slot == nullptr || *slot >= 0) continue;  // another property, or a repeated name
    if (p.list) throw InputError(at(name, p.line) + "vertex property '" + p.name + "' is a list");
    if (slot != &f.intensity && !isFloat(p.type))
      throw InputError(at(name, p.line) + "vertex property '" + p.name +
                       "' must be float or double");
    *slot = i;
  }
  const std::pair<int, const char*> axes[] = {{f.x, "x"}, {f.y, "y"}, {f.z, "z"}};
  for (const auto& [idx, axis] : axes)
    if (idx < 0) throw InputError(quoted(name) + " has no vertex property '" + axis + "'");
  return f;
}

[[noreturn]] void plyTruncated(const std::string& name, const PlyElement& e, std::uint64_t need,
                               std::size_t have) {
  throw InputError(quoted(name) + " is truncated: the " + std::to_string(e.count) + " " +
                   (e.name == "vertex" ? std::string("vertices") : "'" + e.name + "' elements") +
                   " its binary PLY header declares need at least " + std::to_string(need) +
                   " bytes, the file has " + std::to_string(have));
}

// Skips or walks one binary element from `pos`; for the vertex element `row(ptr, offsets)` is
// called per row with each property's byte offset from the row's start.
template <class Row>
void walkBinaryElement(std::string_view bytes, std::size_t& pos, const PlyElement& e, bool swap,
                       const std::string& name, Row&& row) {
  const bool fixed = std::none_of(e.props.begin(), e.props.end(), [](auto& p) { return p.list; });
  std::vector<std::size_t> offsets(e.props.size());
  if (fixed) {
    std::size_t stride = 0;
    for (std::size_t i = 0; i < e.props.size(); ++i) {
      offsets[i] = stride;
      stride += sizeOf(e.props[i].type);
    }
    const std::uint64_t need = bytesFor(e.count, stride, pos);
    if (need > bytes.size()) plyTruncated(name, e, need, bytes.size());
    for (std::uint64_t r = 0; r < e.count; ++r, pos += stride) row(bytes.data() + pos, offsets);
    return;
  }
  for (std::uint64_t r = 0; r < e.count; ++r) {
    const std::size_t start = pos;
    for (std::size_t i = 0; i < e.props.size(); ++i) {
      const PlyProperty& p = e.props[i];
      offsets[i] = pos - start;
      if (!p.list) {
        if (bytesFor(1, sizeOf(p.type), pos) > bytes.size())
          plyTruncated(name, e, bytesFor(1, sizeOf(p.type), pos), bytes.size());
        pos += sizeOf(p.type);
        continue;
      }
      if (bytesFor(1, sizeOf(p.count_type), pos) > bytes.size())
        plyTruncated(name, e, bytesFor(1, sizeOf(p.count_type), pos), bytes.size());
      const double n = decode(bytes.data() + pos, p.count_type, swap);
      if (n < 0)
        throw InputError(quoted(name) + ": " + e.name + " " + std::to_string(r) +
                         " has a negative count " + numberText(n) + " for list '" + p.name + "'");
      pos += sizeOf(p.count_type);
      const std::uint64_t need = bytesFor(static_cast<std::uint64_t>(n), sizeOf(p.type), pos);
      if (need > bytes.size()) plyTruncated(name, e, need, bytes.size());
      pos = need;
    }
    row(bytes.data() + start, offsets);
  }
}

void readPlyBinary(std::string_view bytes, const PlyHeader& h, std::size_t v_index,
                   const VertexFields& f, const std::string& name, std::uint64_t limit,
                   PointCloud& cloud) {
  const bool swap = h.format == PlyFormat::big;
  std::size_t pos = h.body;
  const auto skip = [](const char*, const std::vector<std::size_t>&) {};
  for (std::size_t e = 0; e < v_index; ++e)
    walkBinaryElement(bytes, pos, h.elements[e], swap, name, skip);
  const PlyElement& v = h.elements[v_index];
  const bool has_lists =
      std::any_of(v.props.begin(), v.props.end(), [](auto& p) { return p.list; });
  if (!has_lists) {  // the size is known: report a short file before allocating anything
    std::uint64_t stride = 0;
    for (const auto& p : v.props) stride += sizeOf(p.type);
    const std::uint64_t need = bytesFor(v.count, stride, pos);
    if (need > bytes.size()) plyTruncated(name, v, need, bytes.size());
  }
  Collector out(cloud, f.intensity >= 0, "vertex");
  out.reserve(has_lists ? std::min<std::uint64_t>(v.count, (bytes.size() - pos) / 13) : v.count,
              name, limit);
  std::uint64_t index = 0;
  walkBinaryElement(
      bytes, pos, v, swap, name, [&](const char* row, const std::vector<std::size_t>& off) {
        double c[3];
        for (int a = 0; a < 3; ++a) c[a] = decode(row + off[f.of(a)], v.props[f.of(a)].type, swap);
        const float in = f.intensity < 0
                             ? 0.0f
                             : decodeFloat(row + off[f.intensity], v.props[f.intensity].type, swap);
        out.add(
            c, in, index, [&] { return quoted(name) + ": "; },
            [&](int a) { return numberText(c[a]); });
        ++index;
      });
}

void readPlyAscii(std::string_view bytes, const PlyHeader& h, std::size_t v_index,
                  const VertexFields& f, const std::string& name, std::uint64_t limit,
                  PointCloud& cloud) {
  LineReader lines(bytes, h.body);
  // Continue the header's line numbers.
  std::string_view line;
  std::uint64_t line_no = h.body_line;
  const auto nextRow = [&](std::string_view& row) {
    while (lines.next(line)) {
      ++line_no;
      row = trimmed(line);
      if (!row.empty()) return true;
    }
    return false;
  };
  const auto truncated = [&](const PlyElement& e, std::uint64_t have) {
    throw InputError(quoted(name) + " is truncated: its PLY header declares " +
                     std::to_string(e.count) + " " +
                     (e.name == "vertex" ? std::string("vertices") : "'" + e.name + "' elements") +
                     ", the file has " + std::to_string(have));
  };
  std::string_view row;
  for (std::size_t e = 0; e < v_index; ++e)
    for (std::uint64_t r = 0; r < h.elements[e].count; ++r)
      if (!nextRow(row)) truncated(h.elements[e], r);
  const PlyElement& v = h.elements[v_index];
  Collector out(cloud, f.intensity >= 0, "vertex");
  // A vertex line holds at least "0 0 0\n".
  out.reserve(std::min<std::uint64_t>(v.count, (bytes.size() - lines.position()) / 6 + 1), name,
              limit);
  std::vector<std::string_view> w;
  std::vector<std::size_t> token_of(v.props.size());
  for (std::uint64_t r = 0; r < v.count; ++r) {
    if (!nextRow(row)) truncated(v, r);
    splitWords(row, w);
    const auto where = [&] { return at(name, line_no); };
    // Walk the properties over the tokens (a list is its count, then that many items).
    std::size_t t = 0;
    for (std::size_t i = 0; i < v.props.size(); ++i) {
      token_of[i] = t;
      if (!v.props[i].list) {
        ++t;
        continue;
      }
      std::uint64_t n = 0;
      if (t >= w.size() || !parseCount(w[t], n))
        throw InputError(where() + "vertex " + std::to_string(r) + " has a list count '" +
                         (t < w.size() ? std::string(w[t]) : std::string()) +
                         "' that is not a whole number");
      t = static_cast<std::size_t>(std::min<std::uint64_t>(bytesFor(1, n, t + 1), w.size() + 1));
    }
    if (t != w.size())
      throw InputError(where() + "vertex " + std::to_string(r) + " has " +
                       std::to_string(w.size()) + " values, its PLY header's properties need " +
                       std::to_string(t));
    double c[3];
    double in = 0;
    for (int a = 0; a <= 3; ++a) {
      const int p = a < 3 ? f.of(a) : f.intensity;
      if (p < 0) continue;
      const std::string_view tok = w[token_of[p]];
      if (!parseDouble(tok, a < 3 ? c[a] : in))
        throw InputError(where() + "vertex " + std::to_string(r) + " has a non-numeric " +
                         v.props[p].name + " '" + std::string(tok) + "'");
    }
    out.add(c, static_cast<float>(in), r, where,
            [&](int a) { return std::string(w[token_of[f.of(a)]]); });
  }
}

PointCloud parsePly(std::string_view bytes, const std::string& name, std::uint64_t limit) {
  const PlyHeader h = parsePlyHeader(bytes, name);
  std::size_t v_index = h.elements.size();
  for (std::size_t e = 0; e < h.elements.size(); ++e)
    if (h.elements[e].name == "vertex") {
      v_index = e;
      break;
    }
  if (v_index == h.elements.size()) throw InputError(quoted(name) + " has no 'vertex' element");
  const VertexFields f = vertexFields(h.elements[v_index], name);
  PointCloud cloud;
  if (h.format == PlyFormat::ascii)
    readPlyAscii(bytes, h, v_index, f, name, limit, cloud);
  else
    readPlyBinary(bytes, h, v_index, f, name, limit, cloud);
  return cloud;
}

// ---- PCD ---------------------------------------------------------------------------------

struct PcdField {
  std::string name;
  char type{'F'};
  int size{4};
  std::uint64_t count{1};
};

enum class PcdData { ascii, binary, compressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t points{0};
  PcdData data{PcdData::ascii};
  std::size_t body{0};
  std::uint64_t body_line{0};
  int x{-1}, y{-1}, z{-1}, intensity{-1};
  [[nodiscard]] int of(int axis) const { return axis == 0 ? x : axis == 1 ? y : z; }
};

Scalar pcdScalar(const PcdField& f) {
  if (f.type == 'F') return f.size == 4 ? Scalar::f32 : Scalar::f64;
  const bool s = f.type == 'I';
  switch (f.size) {
    case 1:
      return s ? Scalar::i8 : Scalar::u8;
    case 2:
      return s ? Scalar::i16 : Scalar::u16;
    case 4:
      return s ? Scalar::i32 : Scalar::u32;
    default:
      return s ? Scalar::i64 : Scalar::u64;
  }
}

PcdHeader parsePcdHeader(std::string_view bytes, const std::string& name) {
  PcdHeader h;
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> w;
  std::vector<std::string_view> sizes, types, counts;
  std::uint64_t sizes_line = 0, types_line = 0, counts_line = 0, fields_line = 0;
  std::optional<std::uint64_t> width, height, points;
  std::uint64_t points_line = 0;
  bool have_fields = false;
  const auto oneCount = [&](std::uint64_t n, std::string_view kw) {
    std::uint64_t v = 0;
    if (w.size() != 2 || !parseCount(w[1], v))
      throw InputError(at(name, n) + std::string(kw) + " expects one whole number, got '" +
                       std::string(trimmed(line)) + "'");
    return v;
  };
  while (true) {
    if (!lines.next(line))
      throw InputError(quoted(name) + " has a PCD header without a 'DATA' line");
    const std::uint64_t n = lines.lineNo();
    splitWords(trimmed(line), w);
    if (w.empty() || w[0].front() == '#') continue;
    const std::string_view kw = w[0];
    if (kw == "VERSION") continue;
    if (kw == "FIELDS" || kw == "COLUMNS") {
      h.fields.clear();
      for (std::size_t i = 1; i < w.size(); ++i) h.fields.push_back(PcdField{std::string(w[i])});
      have_fields = true;
      fields_line = n;
    } else if (kw == "SIZE" || kw == "TYPE" || kw == "COUNT") {
      auto& dst = kw == "SIZE" ? sizes : kw == "TYPE" ? types : counts;
      (kw == "SIZE" ? sizes_line : kw == "TYPE" ? types_line : counts_line) = n;
      dst.clear();
      for (std::size_t i = 1; i < w.size(); ++i) dst.push_back(w[i]);
    } else if (kw == "WIDTH") {
      width = oneCount(n, kw);
    } else if (kw == "HEIGHT") {
      height = oneCount(n, kw);
    } else if (kw == "POINTS") {
      points = oneCount(n, kw);
      points_line = n;
    } else if (kw == "VIEWPOINT") {
      static constexpr double kIdentity[7] = {0, 0, 0, 1, 0, 0, 0};
      bool identity = w.size() == 8;
      for (std::size_t i = 1; identity && i < 8; ++i) {
        double v = 0;
        if (!parseDouble(w[i], v))
          throw InputError(at(name, n) + "VIEWPOINT has a non-numeric value '" + std::string(w[i]) +
                           "'");
        identity = v == kIdentity[i - 1];
      }
      if (w.size() != 8)
        throw InputError(at(name, n) + "VIEWPOINT expects 7 numbers 'tx ty tz qw qx qy qz', got '" +
                         std::string(trimmed(line)) + "'");
      if (!identity)
        throw InputError(at(name, n) + "VIEWPOINT '" +
                         std::string(trimmed(trimmed(line).substr(9))) +
                         "' is not the identity '0 0 0 1 0 0 0' (the points are read in the "
                         "sensor frame; the sensor's pose comes from the trajectory)");
    } else if (kw == "DATA") {
      if (w.size() != 2)
        throw InputError(at(name, n) + "expected 'DATA <ascii|binary|binary_compressed>', got '" +
                         std::string(trimmed(line)) + "'");
      if (w[1] == "ascii") {
        h.data = PcdData::ascii;
      } else if (w[1] == "binary") {
        h.data = PcdData::binary;
      } else if (w[1] == "binary_compressed") {
        h.data = PcdData::compressed;
      } else {
        throw InputError(at(name, n) + "unknown DATA '" + std::string(w[1]) +
                         "' (valid: ascii, binary, binary_compressed)");
      }
      h.body = lines.position();
      h.body_line = n;
      break;
    } else {
      throw InputError(at(name, n) + "unknown PCD header keyword '" + std::string(kw) + "'");
    }
  }
  if (!have_fields) throw InputError(quoted(name) + " has a PCD header without a 'FIELDS' line");
  if (sizes_line == 0) throw InputError(quoted(name) + " has a PCD header without a 'SIZE' line");
  if (types_line == 0) throw InputError(quoted(name) + " has a PCD header without a 'TYPE' line");
  if (!width) throw InputError(quoted(name) + " has a PCD header without a 'WIDTH' line");
  if (!height) throw InputError(quoted(name) + " has a PCD header without a 'HEIGHT' line");
  const std::size_t nf = h.fields.size();
  if (nf == 0) throw InputError(at(name, fields_line) + "FIELDS names no field");
  const std::tuple<const std::vector<std::string_view>*, const char*, std::uint64_t> lists[] = {
      {&sizes, "SIZE", sizes_line}, {&types, "TYPE", types_line}, {&counts, "COUNT", counts_line}};
  for (const auto& [vals, kw, ln] : lists) {
    if (ln != 0 && vals->size() != nf)
      throw InputError(at(name, ln) + kw + " has " + std::to_string(vals->size()) +
                       " values, FIELDS has " + std::to_string(nf));
  }
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    if (types[i].size() != 1 || (types[i][0] != 'F' && types[i][0] != 'I' && types[i][0] != 'U'))
      throw InputError(at(name, types_line) + "TYPE '" + std::string(types[i]) + "' of field '" +
                       f.name + "' is not F, I or U");
    f.type = types[i][0];
    std::uint64_t size = 0;
    const bool ok = parseCount(sizes[i], size) &&
                    (f.type == 'F' ? (size == 4 || size == 8)
                                   : (size == 1 || size == 2 || size == 4 || size == 8));
    if (!ok)
      throw InputError(at(name, sizes_line) + "SIZE '" + std::string(sizes[i]) + "' of field '" +
                       f.name + "' is not a size of TYPE " + f.type +
                       (f.type == 'F' ? " (4 or 8)" : " (1, 2, 4 or 8)"));
    f.size = static_cast<int>(size);
    if (counts_line != 0 &&
        (!parseCount(counts[i], f.count) || f.count == 0 || f.count > (std::uint64_t{1} << 20)))
      throw InputError(at(name, counts_line) + "COUNT '" + std::string(counts[i]) + "' of field '" +
                       f.name + "' is not a whole number in 1..1048576");
    int* slot = f.name == "x"           ? &h.x
                : f.name == "y"         ? &h.y
                : f.name == "z"         ? &h.z
                : f.name == "intensity" ? &h.intensity
                                        : nullptr;
    if (slot == nullptr || *slot >= 0) continue;
    if ((slot != &h.intensity && f.type != 'F') || f.count != 1)
      throw InputError(at(name, types_line) + "field '" + f.name + "' must be " +
                       (slot != &h.intensity ? "TYPE F with " : "") + "COUNT 1, got TYPE " +
                       f.type + " COUNT " + std::to_string(f.count));
    *slot = static_cast<int>(i);
  }
  std::string all;
  for (const auto& f : h.fields) all += (all.empty() ? "" : " ") + f.name;
  const std::pair<int, const char*> axes[] = {{h.x, "x"}, {h.y, "y"}, {h.z, "z"}};
  for (const auto& [idx, axis] : axes)
    if (idx < 0)
      throw InputError(quoted(name) + " has no field '" + axis + "' (FIELDS " + all + ")");
  std::uint64_t wh = 0;
  const bool overflow = __builtin_mul_overflow(*width, *height, &wh);
  if (points && (overflow || wh != *points))
    throw InputError(at(name, points_line) + "POINTS " + std::to_string(*points) +
                     " is not WIDTH x HEIGHT = " + std::to_string(*width) + " x " +
                     std::to_string(*height));
  if (overflow)
    throw InputError(quoted(name) + ": WIDTH x HEIGHT = " + std::to_string(*width) + " x " +
                     std::to_string(*height) + " points is too many");
  h.points = wh;
  return h;
}

void readPcdAscii(std::string_view bytes, const PcdHeader& h, const std::string& name,
                  std::uint64_t limit, PointCloud& cloud) {
  std::vector<std::size_t> first(h.fields.size());  // each field's first token
  std::size_t values = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    first[i] = values;
    values += h.fields[i].count;
  }
  Collector out(cloud, h.intensity >= 0, "point");
  LineReader lines(bytes, h.body);
  out.reserve(std::min<std::uint64_t>(h.points, (bytes.size() - h.body) / (2 * values) + 1), name,
              limit);
  std::string_view line;
  std::vector<std::string_view> w;
  std::uint64_t index = 0;
  while (lines.next(line)) {
    const std::uint64_t line_no = h.body_line + lines.lineNo();
    const std::string_view row = trimmed(line);
    if (row.empty()) continue;
    const auto where = [&] { return at(name, line_no); };
    if (index == h.points)
      throw InputError(where() + "more points than the " + std::to_string(h.points) +
                       " its PCD header declares");
    splitWords(row, w);
    if (w.size() != values)
      throw InputError(where() + "point " + std::to_string(index) + " has " +
                       std::to_string(w.size()) + " values, the PCD header's fields need " +
                       std::to_string(values));
    double c[3];
    double in = 0;
    for (int a = 0; a <= 3; ++a) {
      const int fi = a < 3 ? h.of(a) : h.intensity;
      if (fi < 0) continue;
      const std::string_view tok = w[first[fi]];
      if (!parseDouble(tok, a < 3 ? c[a] : in))
        throw InputError(where() + "point " + std::to_string(index) + " has a non-numeric " +
                         h.fields[fi].name + " '" + std::string(tok) + "'");
    }
    out.add(c, static_cast<float>(in), index, where,
            [&](int a) { return std::string(w[first[h.of(a)]]); });
    ++index;
  }
  if (index < h.points)
    throw InputError(quoted(name) + " is truncated: its PCD header declares " +
                     std::to_string(h.points) + " points, the data has " + std::to_string(index));
}

// Binary data: point i's field j is at base + i * point_stride + field_offset[j] (AoS), or at
// field_base[j] + i * field_size[j] (SoA, as binary_compressed unpacks).
void readPcdBinaryData(const char* base, const PcdHeader& h, bool soa, const std::string& name,
                       std::uint64_t limit, PointCloud& cloud) {
  std::vector<std::uint64_t> offset(h.fields.size());
  std::uint64_t stride = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const std::uint64_t bytes = static_cast<std::uint64_t>(h.fields[i].size) * h.fields[i].count;
    if (soa && h.fields[i].name == "_") continue;  // PCL leaves padding out of compressed data
    offset[i] = soa ? stride * h.points : stride;
    stride += bytes;
  }
  const auto addr = [&](int field, std::uint64_t i) {
    return soa ? base + offset[field] + i * h.fields[field].size
               : base + i * stride + offset[field];
  };
  Collector out(cloud, h.intensity >= 0, "point");
  out.reserve(h.points, name, limit);
  for (std::uint64_t i = 0; i < h.points; ++i) {
    double c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = decode(addr(h.of(a), i), pcdScalar(h.fields[h.of(a)]), false);
    const float in = h.intensity < 0 ? 0.0f
                                     : decodeFloat(addr(h.intensity, i),
                                                   pcdScalar(h.fields[h.intensity]), false);
    out.add(
        c, in, i, [&] { return quoted(name) + ": "; }, [&](int a) { return numberText(c[a]); });
  }
}

PointCloud parsePcd(std::string_view bytes, const std::string& name, std::uint64_t limit) {
  const PcdHeader h = parsePcdHeader(bytes, name);
  PointCloud cloud;
  if (h.data == PcdData::ascii) {
    readPcdAscii(bytes, h, name, limit, cloud);
    return cloud;
  }
  std::uint64_t point_size = 0, packed_size = 0;
  for (const auto& f : h.fields) {
    point_size += static_cast<std::uint64_t>(f.size) * f.count;
    if (f.name != "_") packed_size += static_cast<std::uint64_t>(f.size) * f.count;
  }
  const std::uint64_t have = bytes.size() - h.body;
  if (h.data == PcdData::binary) {
    const std::uint64_t need = bytesFor(h.points, point_size);
    if (have < need)
      throw InputError(quoted(name) + " is truncated: the " + std::to_string(h.points) +
                       " points its PCD header declares need " + std::to_string(need) +
                       " bytes of binary data, the file has " + std::to_string(have));
    if (have > need)
      throw InputError(quoted(name) + " has " + std::to_string(have - need) + " bytes after the " +
                       std::to_string(h.points) + " points its PCD header declares");
    readPcdBinaryData(bytes.data() + h.body, h, false, name, limit, cloud);
    return cloud;
  }
  // binary_compressed: uint32 compressed size, uint32 uncompressed size, LZF data that unpacks
  // to each field's values for all points in turn (padding fields left out).
  if (have < 8)
    throw InputError(quoted(name) +
                     " is truncated: binary_compressed data starts with two "
                     "4-byte sizes, the file has " +
                     std::to_string(have) + " bytes after its header");
  std::uint32_t compressed = 0, unpacked = 0;
  std::memcpy(&compressed, bytes.data() + h.body, 4);
  std::memcpy(&unpacked, bytes.data() + h.body + 4, 4);
  const std::uint64_t need = bytesFor(h.points, packed_size);
  if (unpacked != need)
    throw InputError(quoted(name) + ": its compressed data unpacks to " + std::to_string(unpacked) +
                     " bytes, but the " + std::to_string(h.points) +
                     " points its PCD header declares need " + std::to_string(need));
  if (compressed > have - 8)
    throw InputError(quoted(name) + " is truncated: its compressed data is " +
                     std::to_string(compressed) + " bytes, the file has " +
                     std::to_string(have - 8) + " after the sizes");
  // An LZF back reference of 3 bytes copies at most 264: no data unpacks more than 88-fold, so a
  // small file cannot claim a huge buffer.
  if (unpacked > 88 * static_cast<std::uint64_t>(compressed))
    throw InputError(quoted(name) + ": its " + std::to_string(compressed) +
                     " bytes of compressed data cannot unpack to " + std::to_string(unpacked) +
                     " bytes (LZF unpacks at most 88-fold)");
  if (compressed < have - 8)
    throw InputError(quoted(name) + " has " + std::to_string(have - 8 - compressed) +
                     " bytes after its compressed data");
  requireMemory(unpacked, limit, "point cloud '" + name + "'",
                "its binary_compressed data unpacked");
  std::string buf(unpacked, '\0');
  if (unpacked > 0 &&
      lzf_decompress(bytes.data() + h.body + 8, compressed, buf.data(), unpacked) != unpacked)
    throw InputError(quoted(name) + ": its binary_compressed data is not valid LZF data of " +
                     std::to_string(unpacked) + " bytes");
  readPcdBinaryData(buf.data(), h, true, name, limit, cloud);
  return cloud;
}

// ---- KITTI -------------------------------------------------------------------------------

PointCloud parseKitti(std::string_view bytes, const std::string& name, std::uint64_t limit) {
  if (bytes.size() % 16 != 0)
    throw InputError(quoted(name) + " has " + std::to_string(bytes.size()) +
                     " bytes, not a whole number of 16-byte KITTI records (float32 x, y, z, "
                     "intensity)");
  PointCloud cloud;
  Collector out(cloud, true, "point");
  const std::uint64_t n = bytes.size() / 16;
  out.reserve(n, name, limit);
  for (std::uint64_t i = 0; i < n; ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + 16 * i, 16);
    const double c[3] = {v[0], v[1], v[2]};
    out.add(
        c, v[3], i, [&] { return quoted(name) + ": "; }, [&](int a) { return numberText(c[a]); });
  }
  return cloud;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

PointCloudFormat pointCloudFormatOf(const std::filesystem::path& file, const std::string& action) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".ply") return PointCloudFormat::ply;
  if (ext == ".pcd") return PointCloudFormat::pcd;
  if (ext == ".bin") return PointCloudFormat::kitti;
  throw InputError("cannot " + action + " point cloud file '" + file.string() +
                   "': unknown extension '" + file.extension().string() +
                   "' (valid: .ply, .pcd, .bin)");
}

PointCloud parsePointCloud(std::string_view bytes, PointCloudFormat format, const std::string& name,
                           std::uint64_t memory_limit_bytes) {
  switch (format) {
    case PointCloudFormat::ply:
      return parsePly(bytes, name, memory_limit_bytes);
    case PointCloudFormat::pcd:
      return parsePcd(bytes, name, memory_limit_bytes);
    case PointCloudFormat::kitti:
      return parseKitti(bytes, name, memory_limit_bytes);
  }
  VOXPRM_DEMAND(false, "unknown point cloud format");
  return {};
}

PointCloud readPointCloud(const std::filesystem::path& file, std::uint64_t memory_limit_bytes) {
  const PointCloudFormat format = pointCloudFormatOf(file);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec)
    requireMemory(size, memory_limit_bytes, "point cloud file '" + file.string() + "'",
                  "its bytes, read whole");
  const std::string bytes = readFile(file, "point cloud file");
  return parsePointCloud(bytes, format, file.string(), memory_limit_bytes);
}

std::string encodePointCloud(const PointCloud& cloud, PointCloudFormat format) {
  const std::size_t n = cloud.points.size();
  const bool has_i = !cloud.intensity.empty();
  VOXPRM_DEMAND(!has_i || cloud.intensity.size() == n, "one intensity per point, or none");
  VOXPRM_DEMAND(format != PointCloudFormat::pcd, "PCD is read only");
  std::string out;
  if (format == PointCloudFormat::ply) {
    out = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
          "\nproperty float x\nproperty float y\nproperty float z\n" +
          (has_i ? "property float intensity\n" : "") + "end_header\n";
  }
  const std::size_t per = format == PointCloudFormat::kitti || has_i ? 16 : 12;
  const std::size_t header = out.size();
  out.resize(header + per * n);
  char* p = out.data() + header;
  for (std::size_t i = 0; i < n; ++i, p += per) {
    std::memcpy(p, cloud.points[i].data(), 12);
    if (per == 16) {
      const float in = has_i ? cloud.intensity[i] : 0.0f;
      std::memcpy(p + 12, &in, 4);
    }
  }
  return out;
}

void writePointCloud(const std::filesystem::path& file, const PointCloud& cloud) {
  const PointCloudFormat format = pointCloudFormatOf(file, "write");
  if (format == PointCloudFormat::pcd)
    throw InputError("cannot write point cloud file '" + file.string() +
                     "': PCD is read only (write .ply or .bin)");
  writeFileAtomic(file, encodePointCloud(cloud, format));
}

}  // namespace voxprm
