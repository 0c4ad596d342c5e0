#include "scene/ply.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/finite.h"

namespace strata {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

Scalar parseScalar(const std::string& t, const std::string& src) {
  if (t == "char" || t == "int8") return Scalar::Int8;
  if (t == "uchar" || t == "uint8") return Scalar::UInt8;
  if (t == "short" || t == "int16") return Scalar::Int16;
  if (t == "ushort" || t == "uint16") return Scalar::UInt16;
  if (t == "int" || t == "int32") return Scalar::Int32;
  if (t == "uint" || t == "uint32") return Scalar::UInt32;
  if (t == "float" || t == "float32") return Scalar::Float32;
  if (t == "double" || t == "float64") return Scalar::Float64;
  throw InputError(src, "unknown PLY property type '" + t + "'");
}

size_t scalarSize(Scalar s) {
  switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8:
      return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
      return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
      return 4;
    case Scalar::Float64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Scalar type;
  bool isList = false;
  Scalar countType = Scalar::UInt8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

// Reads scalars from the body in whichever format, with bounds checks.
class Reader {
 public:
  Reader(const std::string& bytes, size_t pos, Format f, const std::string& src)
      : b_(bytes), pos_(pos), f_(f), src_(src) {
    if (f_ == Format::Ascii) ascii_.str(bytes.substr(pos));
  }
  double read(Scalar s) {
    if (f_ == Format::Ascii) {
      std::string tok;
      if (!(ascii_ >> tok)) throw InputError(src_, "truncated PLY body (ran out of values)");
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() + tok.size()) throw InputError(src_, "malformed PLY value '" + tok + "'");
      return v;
    }
    const size_t n = scalarSize(s);
    if (pos_ + n > b_.size()) throw InputError(src_, "truncated PLY body (file ends early)");
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, n);
    pos_ += n;
    const bool swap = (f_ == Format::BinaryBE) == (std::endian::native == std::endian::little);
    if (swap)
      for (size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    switch (s) {
      case Scalar::Int8:
        return static_cast<int8_t>(raw[0]);
      case Scalar::UInt8:
        return raw[0];
      case Scalar::Int16: {
        int16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Scalar::UInt16: {
        uint16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Scalar::Int32: {
        int32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Scalar::UInt32: {
        uint32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Scalar::Float32: {
        float v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Scalar::Float64: {
        double v;
        std::memcpy(&v, raw, 8);
        return v;
      }
    }
    return 0.0;
  }

 private:
  const std::string& b_;
  size_t pos_;
  Format f_;
  std::string src_;
  std::istringstream ascii_;
};

// A list's length, read as a double: a non-negative integer the body can hold.
int listCount(double n, const std::string& src, const std::string& element, std::size_t entry) {
  if (!(n >= 0 && n <= 1e6) || n != std::floor(n))
    throw InputError(src, "PLY " + element + " " + std::to_string(entry) + " has a bad list length");
  return static_cast<int>(n);
}

}  // namespace

Mesh parsePly(const std::string& bytes, const std::string& src) {
  if (bytes.rfind("ply", 0) != 0) throw InputError(src, "not a PLY file (no 'ply' magic)");
  const size_t headerEnd = bytes.find("end_header");
  if (headerEnd == std::string::npos) throw InputError(src, "PLY header has no end_header (truncated file)");
  size_t bodyStart = bytes.find('\n', headerEnd);
  if (bodyStart == std::string::npos) throw InputError(src, "PLY file ends after its header");
  ++bodyStart;

  std::istringstream header(bytes.substr(0, headerEnd));
  std::string line;
  std::vector<Element> elements;
  bool haveFormat = false;
  Format format = Format::Ascii;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        format = Format::Ascii;
      else if (f == "binary_little_endian")
        format = Format::BinaryLE;
      else if (f == "binary_big_endian")
        format = Format::BinaryBE;
      else
        throw InputError(src, "unknown PLY format '" + f + "'");
      haveFormat = true;
    } else if (key == "element") {
      Element e;
      long long count = -1;
      ls >> e.name >> count;
      if (!ls || count < 0) throw InputError(src, "malformed PLY element line '" + line + "'");
      e.count = static_cast<size_t>(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) throw InputError(src, "PLY property before any element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.isList = true;
        p.countType = parseScalar(ct, src);
        p.type = parseScalar(it, src);
      } else {
        p.type = parseScalar(t, src);
        ls >> p.name;
      }
      if (p.name.empty()) throw InputError(src, "malformed PLY property line '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  if (!haveFormat) throw InputError(src, "PLY header has no format line");
  // Every declared element needs at least one byte per property (binary: its size; ascii: a
  // digit) in the body: a count that the bytes present cannot hold is refused before any
  // allocation (element vertex 4000000000 in a 1 KiB file).
  {
    const std::size_t body = bytes.size() - bodyStart;
    std::size_t need = 0;
    for (const Element& e : elements) {
      std::size_t per = 0;
      for (const Property& p : e.props)
        per += format == Format::Ascii ? 2 : (p.isList ? scalarSize(p.countType) : scalarSize(p.type));
      if (per > 0 && e.count > (body - std::min(need, body)) / per)
        throw InputError(src, "truncated PLY body: element '" + e.name + "' declares " + std::to_string(e.count) +
                                  " entries, more than the " + std::to_string(body) + " bytes of the body can hold");
      need += per * e.count;
    }
  }

  Mesh mesh;
  mesh.name = src;
  Reader rd(bytes, bodyStart, format, src);
  bool sawVertex = false;
  for (const Element& e : elements) {
    // An element without properties holds no bytes: nothing to read, however many entries
    // it declares (a fuzz_ply finding: 120132127201 empty entries took minutes to skip).
    if (e.props.empty() && e.name != "vertex") continue;
    if (e.name == "vertex") {
      sawVertex = true;
      int ix = -1, iy = -1, iz = -1;
      for (size_t i = 0; i < e.props.size(); ++i) {
        if (e.props[i].name == "x") ix = static_cast<int>(i);
        if (e.props[i].name == "y") iy = static_cast<int>(i);
        if (e.props[i].name == "z") iz = static_cast<int>(i);
      }
      if (ix < 0 || iy < 0 || iz < 0) throw InputError(src, "PLY vertex element lacks x, y or z");
      mesh.positions.reserve(e.count);
      std::vector<double> vals(e.props.size());
      for (size_t v = 0; v < e.count; ++v) {
        for (size_t i = 0; i < e.props.size(); ++i) {
          if (e.props[i].isList) {
            const int n = listCount(rd.read(e.props[i].countType), src, e.name, v);
            for (int k = 0; k < n; ++k) rd.read(e.props[i].type);
          } else {
            vals[i] = rd.read(e.props[i].type);
          }
        }
        if (!std::isfinite(vals[ix]) || !std::isfinite(vals[iy]) || !std::isfinite(vals[iz]))
          throw InputError(src, "PLY vertex " + std::to_string(v) + " has a non-finite coordinate");
        if (!fitsFloat(vals[ix]) || !fitsFloat(vals[iy]) || !fitsFloat(vals[iz]))
          throw InputError(src, "PLY vertex " + std::to_string(v) +
                                    " has a coordinate out of the 32-bit float range (|x| > 3.4e38)");
        glm::vec3 p(static_cast<float>(vals[ix]), static_cast<float>(vals[iy]), static_cast<float>(vals[iz]));
        mesh.positions.push_back(p);
      }
    } else if (e.name == "face") {
      if (!sawVertex) throw InputError(src, "PLY face element before the vertex element");
      for (size_t f = 0; f < e.count; ++f) {
        for (const Property& p : e.props) {
          if (!p.isList) {
            rd.read(p.type);
            continue;
          }
          const double nd = rd.read(p.countType);
          if (!(nd >= 0 && nd <= 1000) || nd != std::floor(nd))
            throw InputError(src, "PLY face " + std::to_string(f) + " has a bad vertex count");
          const int n = static_cast<int>(nd);
          std::vector<uint32_t> poly(n);
          for (int k = 0; k < n; ++k) {
            const double idx = rd.read(p.type);
            // NaN, 4e22 and 1.5 are no index (and casting 4e22 to an integer is undefined:
            // fuzz_ply finding, tests/fuzz/regressions/ply/): print the value as read.
            if (!(idx >= 0 && idx < static_cast<double>(mesh.positions.size())) || idx != std::floor(idx)) {
              char value[32];
              std::snprintf(value, sizeof value, "%.17g", idx);
              throw InputError(src, "PLY face " + std::to_string(f) + " index " + value + " out of range (" +
                                        std::to_string(mesh.positions.size()) + " vertices)");
            }
            poly[k] = static_cast<uint32_t>(idx);
          }
          if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
          if (n < 3) throw InputError(src, "PLY face " + std::to_string(f) + " has fewer than 3 vertices");
          for (int k = 1; k + 1 < n; ++k) mesh.indices.insert(mesh.indices.end(), {poly[0], poly[k], poly[k + 1]});
        }
      }
    } else {
      for (size_t i = 0; i < e.count; ++i)
        for (const Property& p : e.props) {
          if (p.isList) {
            const int n = listCount(rd.read(p.countType), src, e.name, i);
            for (int k = 0; k < n; ++k) rd.read(p.type);
          } else {
            rd.read(p.type);
          }
        }
    }
  }
  if (mesh.positions.empty()) throw InputError(src, "PLY file has no vertices");
  if (mesh.indices.empty()) throw InputError(src, "PLY file has no faces");
  validateMesh(mesh, src);
  return mesh;
}

Mesh loadPly(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a PLY file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parsePly(ss.str(), path);
}

}  // namespace strata
