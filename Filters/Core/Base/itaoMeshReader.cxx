// SPDX-License-Identifier: BSD-3-Clause
#include "itaoMeshReader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <sys/stat.h>
#include <unistd.h>
#include <unordered_map>

namespace itao
{

namespace
{

/// Memory accounting against the limit: a request that would pass it fails.
class Budget
{
public:
  explicit Budget(std::size_t limit)
    : Left(limit)
  {
  }
  /// Takes `count` items of `size` bytes; false (and `why` set) past the limit.
  bool Take(uint64_t count, uint64_t size, const char* what, std::string& why)
  {
    if (size != 0 && count > this->Left / size)
    {
      why = std::string(what) + " would need more than the memory limit (" +
        std::to_string(count) + " x " + std::to_string(size) +
        " bytes; raise it with ITAO_MEMORY_LIMIT_MB)";
      return false;
    }
    this->Left -= count * size;
    return true;
  }

private:
  uint64_t Left;
};

// ---------------------------------------------------------------- numbers

bool IsSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// A decimal number as `Real` (float, or double for vtkOBJReader's vertex
/// coordinates) the way an istream reads it (overflow: +-the largest value).
template <typename Real>
bool ParseReal(const char* p, const char* end, Real& v, const char** stop)
{
  const char* s = p;
  if (s < end && *s == '+')
  {
    ++s;
    if (s < end && *s == '-')
    {
      return false;
    }
  }
  const char* digits = s < end && *s == '-' ? s + 1 : s;
  if (digits >= end || !(std::isdigit(static_cast<unsigned char>(*digits)) || *digits == '.'))
  {
    return false; // no "inf", "nan", hex floats
  }
  auto r = std::from_chars(s, end, v, std::chars_format::general);
  if (r.ec == std::errc::invalid_argument)
  {
    return false;
  }
  if (r.ec == std::errc::result_out_of_range)
  {
    char buf[512];
    const std::size_t n = std::min<std::size_t>(r.ptr - s, sizeof(buf) - 1);
    std::memcpy(buf, s, n);
    buf[n] = 0;
    const double d = std::strtod(buf, nullptr);
    const double m = std::numeric_limits<Real>::max();
    v = static_cast<Real>(d > m ? m : d < -m ? -m : d);
  }
  *stop = r.ptr;
  return true;
}

bool ParseFloat(const char* p, const char* end, float& v, const char** stop)
{
  return ParseReal(p, end, v, stop);
}

/// A decimal integer (its leading digits, as sscanf %d reads them); false if none or too big.
bool ParseInt(const char* p, const char* end, int64_t& v, const char** stop)
{
  const char* s = p;
  if (s < end && *s == '+')
  {
    ++s;
  }
  auto r = std::from_chars(s, end, v);
  if (r.ec != std::errc())
  {
    return false;
  }
  *stop = r.ptr;
  return true;
}

// ---------------------------------------------------------------- OBJ

/// One face corner: v, v/t, v//n, v/t/n (0 where absent; raw, 1-based or negative).
struct Corner
{
  int64_t V = 0, T = 0, N = 0;
  bool HasT = false, HasN = false;
};

/// Parses one face token as VTK's sscanf patterns do ("%d/%d/%d", "%d//%d", "%d/%d", "%d").
bool ParseCorner(const char* p, const char* end, Corner& c)
{
  const char* q = nullptr;
  if (!ParseInt(p, end, c.V, &q))
  {
    return false;
  }
  if (q < end && *q == '/')
  {
    const char* r = nullptr;
    if (ParseInt(q + 1, end, c.T, &r))
    {
      c.HasT = true;
      const char* s = nullptr;
      if (r < end && *r == '/' && ParseInt(r + 1, end, c.N, &s))
      {
        c.HasN = true;
      }
    }
    else if (q + 1 < end && q[1] == '/')
    {
      const char* s = nullptr;
      if (ParseInt(q + 2, end, c.N, &s))
      {
        c.HasN = true;
      }
    }
  }
  return true;
}

/// VTK's index convention: negative counts back from the items read so far.
int64_t Resolve(int64_t index, std::size_t soFar)
{
  return index < 0 ? static_cast<int64_t>(soFar) + index : index - 1;
}

class OBJParser
{
public:
  OBJParser(const char* data, std::size_t size, std::size_t limit)
    : Data(data)
    , End(data + size)
    , Memory(limit)
  {
  }

  MeshReadStatus Parse(MeshData& mesh, std::string& why)
  {
    const char* p = this->Data;
    while (p < this->End)
    {
      ++this->Line;
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', this->End - p));
      if (!eol)
      {
        eol = this->End;
      }
      const MeshReadStatus s = this->ParseLine(p, eol, why);
      if (s != MeshReadStatus::Read)
      {
        return s;
      }
      p = eol + 1;
    }
    return this->Finish(mesh, why);
  }

private:
  MeshReadStatus Fail(std::string& why, const std::string& what)
  {
    why = "line " + std::to_string(this->Line) + ": " + what;
    return MeshReadStatus::Failed;
  }

  /// Reads `n` numbers (float or double) after the command; false if fewer are there.
  template <typename Real>
  bool Floats(const char* p, const char* eol, int n, Real* v)
  {
    for (int k = 0; k < n; ++k)
    {
      while (p < eol && IsSpace(*p))
      {
        ++p;
      }
      const char* q = nullptr;
      if (!ParseReal(p, eol, v[k], &q))
      {
        return false;
      }
      p = q;
    }
    return true;
  }

  MeshReadStatus ParseLine(const char* p, const char* eol, std::string& why)
  {
    while (p < eol && (IsSpace(*p) || *p == 0))
    {
      ++p;
    }
    const char* cmd = p;
    while (p < eol && !IsSpace(*p))
    {
      ++p;
    }
    const std::size_t len = p - cmd;
    auto is = [&](const char* c) { return len == std::strlen(c) && std::memcmp(cmd, c, len) == 0; };
    if (len == 0 || cmd[0] == '#')
    {
      return MeshReadStatus::Read;
    }
    if (is("v"))
    {
      double xyz[3]; // vtkOBJReader keeps double points
      if (!this->Floats(p, eol, 3, xyz))
      {
        return this->Fail(why, "a vertex needs three numbers");
      }
      this->V.insert(this->V.end(), xyz, xyz + 3);
    }
    else if (is("vt"))
    {
      float uv[2];
      if (!this->Floats(p, eol, 2, uv))
      {
        return this->Fail(why, "a texture coordinate needs two numbers");
      }
      this->VT.insert(this->VT.end(), uv, uv + 2);
    }
    else if (is("vn"))
    {
      float n[3];
      if (!this->Floats(p, eol, 3, n))
      {
        return this->Fail(why, "a normal needs three numbers");
      }
      this->VN.insert(this->VN.end(), n, n + 3);
    }
    else if (is("f"))
    {
      return this->Face(p, eol, why);
    }
    else if (is("g"))
    {
      ++this->Group;
    }
    else if (is("usemtl") || is("l") || is("p"))
    {
      return MeshReadStatus::NotHandled;
    }
    return MeshReadStatus::Read;
  }

  MeshReadStatus Face(const char* p, const char* eol, std::string& why)
  {
    std::size_t nv = 0, nt = 0, nn = 0;
    while (p < eol)
    {
      while (p < eol && (IsSpace(*p) || *p == 0))
      {
        ++p;
      }
      if (p >= eol)
      {
        break;
      }
      const char* tokenEnd = p;
      while (tokenEnd < eol && !IsSpace(*tokenEnd))
      {
        ++tokenEnd;
      }
      if (*p == '\\' && tokenEnd == p + 1)
      {
        return MeshReadStatus::NotHandled; // a continuation line
      }
      Corner c;
      if (!ParseCorner(p, tokenEnd, c))
      {
        return this->Fail(why, "a face corner is not an index: '" +
            std::string(p, std::min<std::size_t>(tokenEnd - p, 40)) + "'");
      }
      this->FV.push_back(Resolve(c.V, this->V.size() / 3));
      ++nv;
      if (c.HasT)
      {
        this->FT.push_back(Resolve(c.T, this->VT.size() / 2));
        this->TSame = this->TSame && c.T == c.V;
        ++nt;
      }
      if (c.HasN)
      {
        this->FN.push_back(Resolve(c.N, this->VN.size() / 3));
        this->NSame = this->NSame && c.N == c.V;
        ++nn;
      }
      p = tokenEnd;
    }
    if (nv < 3 || (nt > 0 && nt != nv) || (nn > 0 && nn != nv))
    {
      return this->Fail(why, "a face needs three corners or more, each with the same parts");
    }
    this->FVOff.push_back(static_cast<int64_t>(this->FV.size()));
    this->FTOff.push_back(static_cast<int64_t>(this->FT.size()));
    this->FNOff.push_back(static_cast<int64_t>(this->FN.size()));
    this->HasT = this->HasT || nt > 0;
    this->HasN = this->HasN || nn > 0;
    if (this->Group < 0)
    {
      this->Group = 0;
    }
    this->Groups.push_back(static_cast<float>(this->Group));
    return MeshReadStatus::Read;
  }

  /// Every index in range, then VTK's output (shared points, or a point per corner).
  MeshReadStatus Finish(MeshData& mesh, std::string& why)
  {
    const int64_t np = static_cast<int64_t>(this->V.size() / 3);
    const int64_t nt = static_cast<int64_t>(this->VT.size() / 2);
    const int64_t nn = static_cast<int64_t>(this->VN.size() / 3);
    auto check = [&why](const std::vector<int64_t>& ids, int64_t n, const char* what) {
      for (int64_t id : ids)
      {
        if (id < 0 || id >= n)
        {
          why = std::string("a face refers to ") + what + " " + std::to_string(id + 1) +
            " of " + std::to_string(n);
          return false;
        }
      }
      return true;
    };
    if (!check(this->FV, np, "vertex") || !check(this->FT, nt, "texture coordinate") ||
      !check(this->FN, nn, "normal"))
    {
      return MeshReadStatus::Failed;
    }
    const bool hasN = this->HasN || nn > 0; // VTK: any vn line counts
    const bool fix = (this->HasT && !this->TSame) || (hasN && !this->NSame);
    return fix ? this->Split(mesh, hasN, why) : this->Shared(mesh, hasN, why);
  }

  /// The tcoords VTK keeps: each vt referenced by a face, (-1, -1) for the others.
  std::vector<float> ReferencedTCoords() const
  {
    std::vector<float> tc(this->VT.size(), -1.0f);
    for (int64_t t : this->FT)
    {
      tc[2 * t] = this->VT[2 * t];
      tc[2 * t + 1] = this->VT[2 * t + 1];
    }
    return tc;
  }

  MeshReadStatus Shared(MeshData& mesh, bool hasN, std::string&)
  {
    const std::size_t np = this->V.size() / 3;
    mesh.Points = std::move(this->V);
    mesh.DoublePoints = true;
    mesh.Connectivity = std::move(this->FV);
    mesh.Offsets = std::move(this->FVOff);
    // VTK attaches the arrays as they are in the file; one whose size is not
    // the number of points would be invalid data, so it is left out here.
    if (this->HasT && this->VT.size() / 2 == np)
    {
      mesh.TCoords = this->ReferencedTCoords();
    }
    if (hasN && this->VN.size() / 3 == np)
    {
      mesh.Normals = std::move(this->VN);
    }
    mesh.GroupIds = std::move(this->Groups);
    return MeshReadStatus::Read;
  }

  MeshReadStatus Split(MeshData& mesh, bool hasN, std::string& why)
  {
    const std::size_t corners = this->FV.size();
    if (!this->Memory.Take(corners, 12 + 8 + (this->HasT ? 8 : 0) + (hasN ? 12 : 0),
          "splitting the points at the face corners", why))
    {
      return MeshReadStatus::Failed;
    }
    const std::vector<float> tc = this->HasT ? this->ReferencedTCoords() : std::vector<float>();
    mesh.Points.reserve(3 * corners); // float points, as vtkOBJReader's split path gives
    mesh.Connectivity.reserve(corners);
    const std::size_t faces = this->FVOff.size() - 1;
    for (std::size_t f = 0; f < faces; ++f)
    {
      const int64_t b = this->FVOff[f], e = this->FVOff[f + 1];
      const int64_t tb = this->FTOff[f], nb = this->FNOff[f];
      const bool hasFT = this->FTOff[f + 1] > tb, hasFN = this->FNOff[f + 1] > nb;
      if ((this->HasT && !hasFT) || (hasN && !hasFN))
      {
        continue; // VTK drops faces without complete tcoords/normals here
      }
      for (int64_t k = 0; k < e - b; ++k)
      {
        const int64_t v = this->FV[b + k];
        mesh.Connectivity.push_back(static_cast<int64_t>(mesh.Points.size() / 3));
        for (int c = 0; c < 3; ++c)
        {
          mesh.Points.push_back(static_cast<float>(this->V[3 * v + c]));
        }
        if (hasFT)
        {
          const int64_t t = this->FT[tb + k];
          mesh.TCoords.insert(mesh.TCoords.end(), &tc[2 * t], &tc[2 * t] + 2);
        }
        if (hasFN)
        {
          const int64_t n = this->FN[nb + k];
          mesh.Normals.insert(mesh.Normals.end(), &this->VN[3 * n], &this->VN[3 * n] + 3);
        }
      }
      mesh.Offsets.push_back(static_cast<int64_t>(mesh.Connectivity.size()));
      mesh.GroupIds.push_back(this->Groups[f]);
    }
    return MeshReadStatus::Read;
  }

  const char* Data;
  const char* End;
  Budget Memory;
  std::size_t Line = 0;
  int Group = -1;
  std::vector<double> V;
  std::vector<float> VT, VN, Groups;
  std::vector<int64_t> FV, FT, FN;
  std::vector<int64_t> FVOff{ 0 }, FTOff{ 0 }, FNOff{ 0 };
  bool HasT = false, HasN = false, TSame = true, NSame = true;
};

// ---------------------------------------------------------------- PLY

enum class PlyType
{
  None,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Float32,
  Float64
};

PlyType PlyTypeOf(const std::string& s)
{
  static const std::pair<const char*, PlyType> names[] = { { "char", PlyType::Int8 },
    { "int8", PlyType::Int8 }, { "uchar", PlyType::UInt8 }, { "uint8", PlyType::UInt8 },
    { "short", PlyType::Int16 }, { "int16", PlyType::Int16 }, { "ushort", PlyType::UInt16 },
    { "uint16", PlyType::UInt16 }, { "int", PlyType::Int32 }, { "int32", PlyType::Int32 },
    { "uint", PlyType::UInt32 }, { "uint32", PlyType::UInt32 }, { "float", PlyType::Float32 },
    { "float32", PlyType::Float32 }, { "double", PlyType::Float64 },
    { "float64", PlyType::Float64 } };
  for (const auto& n : names)
  {
    if (s == n.first)
    {
      return n.second;
    }
  }
  return PlyType::None;
}

int PlySize(PlyType t)
{
  switch (t)
  {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
    default:
      return 0;
  }
}

bool IsInteger(PlyType t)
{
  return t != PlyType::Float32 && t != PlyType::Float64;
}

struct PlyProperty
{
  std::string Name;
  PlyType Type = PlyType::None;      ///< the value type (of the items of a list)
  PlyType CountType = PlyType::None; ///< None: not a list
};

struct PlyElement
{
  std::string Name;
  uint64_t Count = 0;
  std::vector<PlyProperty> Properties;
  int Find(const char* name) const
  {
    for (std::size_t k = 0; k < this->Properties.size(); ++k)
    {
      if (this->Properties[k].Name == name && this->Properties[k].CountType == PlyType::None)
      {
        return static_cast<int>(k);
      }
    }
    return -1;
  }
  int FindList(const char* name) const
  {
    for (std::size_t k = 0; k < this->Properties.size(); ++k)
    {
      if (this->Properties[k].Name == name && this->Properties[k].CountType != PlyType::None)
      {
        return static_cast<int>(k);
      }
    }
    return -1;
  }
  /// Bytes of one instance in binary, or 0 if it holds lists.
  uint64_t FixedSize() const
  {
    uint64_t n = 0;
    for (const auto& p : this->Properties)
    {
      if (p.CountType != PlyType::None)
      {
        return 0;
      }
      n += PlySize(p.Type);
    }
    return n;
  }
  /// The fewest bytes one instance can take in binary.
  uint64_t MinimumSize() const
  {
    uint64_t n = 0;
    for (const auto& p : this->Properties)
    {
      n += PlySize(p.CountType != PlyType::None ? p.CountType : p.Type);
    }
    return n;
  }
};

/// Reads the values of PLY data one at a time (ascii tokens or binary of either byte order).
class PlyValues
{
public:
  enum Encoding
  {
    Ascii,
    LittleEndian,
    BigEndian
  };
  PlyValues(const char* p, const char* end, Encoding e)
    : P(p)
    , End(end)
    , Enc(e)
  {
  }
  /// The next value of type `t`; false at the end of the data or on a bad token.
  bool Next(PlyType t, double& v)
  {
    return this->Enc == Ascii ? this->NextAscii(t, v) : this->NextBinary(t, v);
  }
  std::size_t Left() const { return this->End - this->P; }

private:
  bool NextAscii(PlyType t, double& v)
  {
    while (this->P < this->End && (IsSpace(*this->P) || *this->P == '\n' || *this->P == 0))
    {
      ++this->P;
    }
    const char* e = this->P;
    while (e < this->End && !(IsSpace(*e) || *e == '\n' || *e == 0))
    {
      ++e;
    }
    if (e == this->P)
    {
      return false;
    }
    const char* stop = nullptr;
    bool ok = false;
    if (IsInteger(t))
    {
      int64_t i = 0;
      ok = ParseInt(this->P, e, i, &stop);
      v = static_cast<double>(i);
    }
    else
    {
      // VTK's ascii PLY reads floats with atof (to double) and then stores them.
      char buf[128];
      const std::size_t n = std::min<std::size_t>(e - this->P, sizeof(buf) - 1);
      std::memcpy(buf, this->P, n);
      buf[n] = 0;
      char* end = nullptr;
      v = std::strtod(buf, &end);
      ok = end != buf;
    }
    this->P = e;
    return ok;
  }

  /// The T in the first sizeof(T) bytes of b (in the machine's byte order).
  template <typename T>
  static double Load(const unsigned char* b)
  {
    T x;
    std::memcpy(&x, b, sizeof(T));
    return static_cast<double>(x);
  }

  bool NextBinary(PlyType t, double& v)
  {
    const int n = PlySize(t);
    if (static_cast<std::size_t>(this->End - this->P) < static_cast<std::size_t>(n))
    {
      return false;
    }
    unsigned char b[8];
    std::memcpy(b, this->P, n);
    this->P += n;
    if (this->Enc == BigEndian)
    {
      std::reverse(b, b + n);
    }
    switch (t)
    {
      case PlyType::Int8:
        v = Load<int8_t>(b);
        break;
      case PlyType::UInt8:
        v = Load<uint8_t>(b);
        break;
      case PlyType::Int16:
        v = Load<int16_t>(b);
        break;
      case PlyType::UInt16:
        v = Load<uint16_t>(b);
        break;
      case PlyType::Int32:
        v = Load<int32_t>(b);
        break;
      case PlyType::UInt32:
        v = Load<uint32_t>(b);
        break;
      case PlyType::Float32:
        v = Load<float>(b);
        break;
      default:
        v = Load<double>(b);
        break;
    }
    return true;
  }

  const char* P;
  const char* End;
  Encoding Enc;
};

/// A value as the unsigned char VTK stores for colours (clamped here rather than undefined).
uint8_t ToByte(double v)
{
  return v >= 255.0 ? 255 : v > 0.0 ? static_cast<uint8_t>(v) : 0;
}

/// A PLY value stored as float (VTK casts; a double beyond float's range becomes infinite).
float ToFloat(double v)
{
  return static_cast<float>(v);
}

class PLYParser
{
public:
  PLYParser(const char* data, std::size_t size, std::size_t limit)
    : Data(data)
    , Size(size)
    , Memory(limit)
  {
  }

  MeshReadStatus Parse(MeshData& mesh, std::string& why)
  {
    std::size_t bodyStart = 0;
    if (!this->Header(bodyStart, why))
    {
      return MeshReadStatus::Failed;
    }
    const MeshReadStatus s = this->CheckLayout(why);
    if (s != MeshReadStatus::Read)
    {
      return s;
    }
    PlyValues values(this->Data + bodyStart, this->Data + this->Size, this->Enc);
    for (const PlyElement& e : this->Elements)
    {
      if (!this->Body(e, values, mesh, why))
      {
        return MeshReadStatus::Failed;
      }
    }
    const int64_t np = static_cast<int64_t>(mesh.NumberOfPoints());
    for (int64_t id : mesh.Connectivity)
    {
      if (id < 0 || id >= np)
      {
        why = "a face refers to vertex " + std::to_string(id) + " of " + std::to_string(np);
        return MeshReadStatus::Failed;
      }
    }
    return MeshReadStatus::Read;
  }

private:
  /// The next header line (without its end), or false at the end of the data.
  bool HeaderLine(std::size_t& pos, std::string& line)
  {
    if (pos >= this->Size)
    {
      return false;
    }
    const char* p = this->Data + pos;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', this->Size - pos));
    if (!eol)
    {
      return false;
    }
    line.assign(p, eol);
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    pos = eol - this->Data + 1;
    return true;
  }

  static std::vector<std::string> Words(const std::string& line)
  {
    std::vector<std::string> w;
    std::size_t i = 0;
    while (i < line.size())
    {
      while (i < line.size() && IsSpace(line[i]))
      {
        ++i;
      }
      std::size_t j = i;
      while (j < line.size() && !IsSpace(line[j]))
      {
        ++j;
      }
      if (j > i)
      {
        w.emplace_back(line, i, j - i);
      }
      i = j;
    }
    return w;
  }

  bool Header(std::size_t& pos, std::string& why)
  {
    std::string line;
    if (!this->HeaderLine(pos, line) || line != "ply")
    {
      why = "not a PLY file (no 'ply' line)";
      return false;
    }
    bool format = false;
    for (int lineNo = 2;; ++lineNo)
    {
      if (!this->HeaderLine(pos, line))
      {
        why = "the header has no end_header line";
        return false;
      }
      const std::vector<std::string> w = Words(line);
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info")
      {
        continue;
      }
      if (w[0] == "end_header")
      {
        break;
      }
      if (!this->HeaderKeyword(w, format, why))
      {
        why = "header line " + std::to_string(lineNo) + ": " + why;
        return false;
      }
    }
    if (!format)
    {
      why = "the header has no format line";
      return false;
    }
    this->BodySize = this->Size - pos;
    return true;
  }

  /// One header line of words `w` (format, element or property).
  bool HeaderKeyword(const std::vector<std::string>& w, bool& format, std::string& why)
  {
    if (w[0] == "format")
    {
      if (w.size() < 2 || format)
      {
        why = "a bad format line";
        return false;
      }
      format = true;
      return this->FormatLine(w[1], why);
    }
    if (w[0] == "element")
    {
      return this->ElementLine(w, why);
    }
    if (w[0] == "property")
    {
      return this->PropertyLine(w, why);
    }
    why = "unknown keyword '" + w[0] + "'";
    return false;
  }

  bool FormatLine(const std::string& name, std::string& why)
  {
    if (name == "ascii")
      this->Enc = PlyValues::Ascii;
    else if (name == "binary_little_endian")
      this->Enc = PlyValues::LittleEndian;
    else if (name == "binary_big_endian")
      this->Enc = PlyValues::BigEndian;
    else
    {
      why = "unknown format '" + name + "'";
      return false;
    }
    return true;
  }

  bool ElementLine(const std::vector<std::string>& w, std::string& why)
  {
    const char* stop = nullptr;
    int64_t c = 0;
    if (w.size() != 3 || !ParseInt(w[2].data(), w[2].data() + w[2].size(), c, &stop) ||
      stop != w[2].data() + w[2].size() || c < 0)
    {
      why = "an element needs a name and a count >= 0";
      return false;
    }
    this->Elements.push_back({ w[1], static_cast<uint64_t>(c), {} });
    return true;
  }

  bool PropertyLine(const std::vector<std::string>& w, std::string& why)
  {
    if (this->Elements.empty())
    {
      why = "a property before any element";
      return false;
    }
    PlyProperty p;
    if (w.size() == 5 && w[1] == "list")
    {
      p.CountType = PlyTypeOf(w[2]);
      p.Type = PlyTypeOf(w[3]);
      p.Name = w[4];
      if (p.CountType == PlyType::None || !IsInteger(p.CountType) || p.Type == PlyType::None)
      {
        why = "a bad list property";
        return false;
      }
    }
    else if (w.size() == 3)
    {
      p.Type = PlyTypeOf(w[1]);
      p.Name = w[2];
      if (p.Type == PlyType::None)
      {
        why = "unknown property type '" + w[1] + "'";
        return false;
      }
    }
    else
    {
      why = "a bad property line";
      return false;
    }
    this->Elements.back().Properties.push_back(p);
    return true;
  }

  /// The declared counts against the bytes there are and the memory limit; the features.
  MeshReadStatus CheckLayout(std::string& why)
  {
    uint64_t needed = 0;
    for (const PlyElement& e : this->Elements)
    {
      // An ascii value takes a character and a separator at least.
      const bool ascii = this->Enc == PlyValues::Ascii;
      const uint64_t each = ascii ? 2 * std::max<uint64_t>(1, e.Properties.size()) : e.MinimumSize();
      const uint64_t room = this->BodySize + (ascii ? 1 : 0) - std::min<uint64_t>(needed, this->BodySize);
      if (each != 0 && e.Count > room / each)
      {
        why = "element '" + e.Name + "' declares " + std::to_string(e.Count) +
          " items, more than the " + std::to_string(this->BodySize) +
          " bytes of data can hold (truncated or corrupt)";
        return MeshReadStatus::Failed;
      }
      needed += e.Count * each;
    }
    // Only a file whose counts hold goes on to VTK's reader.
    for (const PlyElement& e : this->Elements)
    {
      if (e.Name == "tristrips" || (e.Name == "face" && e.FindList("texcoord") >= 0))
      {
        return MeshReadStatus::NotHandled;
      }
    }
    return MeshReadStatus::Read;
  }

  /// The columns of an element's properties that the mesh takes (-1: none).
  struct PlyColumns
  {
    bool Vertex = false, Face = false;
    int X = -1, Y = -1, Z = -1, NX = -1, NY = -1, NZ = -1, U = -1, V = -1;
    int R = -1, G = -1, B = -1, A = -1, Ids = -1;
    int Colors = 0; ///< colour components: 0, 3 or 4
  };

  /// The columns of `e`: positions, normals and texture coordinates of a
  /// vertex element, colours of a vertex or face element, a face's ids.
  static bool FindColumns(const PlyElement& e, PlyColumns& c, std::string& why)
  {
    c.Vertex = e.Name == "vertex";
    c.Face = e.Name == "face";
    if (c.Vertex)
    {
      c.X = e.Find("x"), c.Y = e.Find("y"), c.Z = e.Find("z");
      if (c.X < 0 || c.Y < 0 || c.Z < 0)
      {
        why = "the vertex element has no x, y and z";
        return false;
      }
      c.NX = e.Find("nx"), c.NY = e.Find("ny"), c.NZ = e.Find("nz");
      if (c.NX < 0 || c.NY < 0 || c.NZ < 0)
        c.NX = c.NY = c.NZ = -1;
      static const char* const uvNames[4][2] = { { "u", "v" }, { "texture_u", "texture_v" },
        { "s", "t" }, { "texture_s", "texture_t" } };
      for (const auto& n : uvNames)
      {
        if (c.U < 0 && e.Find(n[0]) >= 0 && e.Find(n[1]) >= 0)
        {
          c.U = e.Find(n[0]), c.V = e.Find(n[1]);
        }
      }
    }
    if (c.Vertex || c.Face)
    {
      c.R = e.Find("red"), c.G = e.Find("green"), c.B = e.Find("blue"), c.A = e.Find("alpha");
      if (c.R < 0 || c.G < 0 || c.B < 0)
        c.R = c.G = c.B = c.A = -1;
    }
    if (c.Face)
    {
      c.Ids = e.FindList("vertex_indices");
      if (c.Ids < 0)
        c.Ids = e.FindList("vertex_index");
      if (c.Ids < 0)
      {
        why = "the face element has no vertex_indices list";
        return false;
      }
    }
    c.Colors = c.R < 0 ? 0 : c.A < 0 ? 3 : 4;
    return true;
  }

  /// Sizes the mesh's arrays for n items of a vertex or face element, within the memory limit.
  bool Allocate(const PlyColumns& c, uint64_t n, MeshData& mesh, std::string& why)
  {
    const int colors = c.Colors;
    if (c.Vertex)
    {
      if (!this->Memory.Take(n, 12 + (c.NX >= 0 ? 12 : 0) + (c.U >= 0 ? 8 : 0) + colors, "the vertices", why))
        return false;
      mesh.Points.resize(3 * n);
      mesh.Normals.resize(c.NX >= 0 ? 3 * n : 0);
      mesh.TCoords.resize(c.U >= 0 ? 2 * n : 0);
      mesh.PointColors.resize(colors * n);
      mesh.PointColorComponents = colors;
    }
    if (c.Face)
    {
      if (!this->Memory.Take(n, 8 + 3 * 8 + colors, "the faces", why))
        return false;
      mesh.Offsets.reserve(n + 1);
      mesh.Connectivity.reserve(3 * n);
      mesh.CellColors.resize(colors * n);
      mesh.CellColorComponents = colors;
    }
    return true;
  }

  /// Item i's values `row` into the mesh (a face's ids are already in it).
  static void StoreRow(const PlyColumns& c, uint64_t i, const std::vector<double>& row, MeshData& mesh)
  {
    if (c.Vertex)
    {
      double* pt = &mesh.Points[3 * i];
      pt[0] = ToFloat(row[c.X]), pt[1] = ToFloat(row[c.Y]), pt[2] = ToFloat(row[c.Z]);
      if (c.NX >= 0)
      {
        float* nm = &mesh.Normals[3 * i];
        nm[0] = ToFloat(row[c.NX]), nm[1] = ToFloat(row[c.NY]), nm[2] = ToFloat(row[c.NZ]);
      }
      if (c.U >= 0)
      {
        mesh.TCoords[2 * i] = ToFloat(row[c.U]), mesh.TCoords[2 * i + 1] = ToFloat(row[c.V]);
      }
    }
    if (c.Face)
    {
      mesh.Offsets.push_back(static_cast<int64_t>(mesh.Connectivity.size()));
    }
    if (c.Colors)
    {
      uint8_t* out = c.Vertex ? &mesh.PointColors[c.Colors * i] : &mesh.CellColors[c.Colors * i];
      out[0] = ToByte(row[c.R]), out[1] = ToByte(row[c.G]), out[2] = ToByte(row[c.B]);
      if (c.Colors == 4)
        out[3] = ToByte(row[c.A]);
    }
  }

  bool Body(const PlyElement& e, PlyValues& values, MeshData& mesh, std::string& why)
  {
    PlyColumns c;
    if (!FindColumns(e, c, why))
    {
      return false;
    }
    const uint64_t n = e.Properties.empty() ? 0 : e.Count; // no properties: no data
    if (!this->Allocate(c, n, mesh, why))
    {
      return false;
    }
    std::vector<double> row(e.Properties.size());
    for (uint64_t i = 0; i < n; ++i)
    {
      for (std::size_t k = 0; k < e.Properties.size(); ++k)
      {
        const PlyProperty& p = e.Properties[k];
        if (!this->Value(p, static_cast<int>(k) == c.Ids, values, row[k], mesh, why))
        {
          why = "element '" + e.Name + "' " + std::to_string(i) + ", property '" + p.Name + "': " + why;
          return false;
        }
      }
      StoreRow(c, i, row, mesh);
    }
    return true;
  }

  /// One property of one item: a scalar into `out`, or a list (the face's ids go to the mesh).
  bool Value(const PlyProperty& p, bool faceIds, PlyValues& values, double& out, MeshData& mesh,
    std::string& why)
  {
    if (p.CountType == PlyType::None)
    {
      if (!values.Next(p.Type, out))
      {
        why = "missing or bad value (truncated file?)";
        return false;
      }
      return true;
    }
    double count = 0;
    if (!values.Next(p.CountType, count) || count < 0)
    {
      why = "missing or negative list count";
      return false;
    }
    const uint64_t m = static_cast<uint64_t>(count);
    const uint64_t least = this->Enc == PlyValues::Ascii ? 2 : PlySize(p.Type);
    if (m > (values.Left() + 1) / least)
    {
      why = "a list of " + std::to_string(m) + " items is longer than the rest of the file";
      return false;
    }
    if (faceIds && !this->Memory.Take(m, 8, "the face corners", why))
    {
      return false;
    }
    for (uint64_t j = 0; j < m; ++j)
    {
      double item = 0;
      if (!values.Next(p.Type, item))
      {
        why = "missing or bad list item (truncated file?)";
        return false;
      }
      if (faceIds)
      {
        if (!(item >= -9.2e18 && item <= 9.2e18))
        {
          why = "a vertex index that is not a number";
          return false;
        }
        mesh.Connectivity.push_back(static_cast<int64_t>(item));
      }
    }
    return true;
  }

  const char* Data;
  std::size_t Size;
  std::size_t BodySize = 0;
  Budget Memory;
  PlyValues::Encoding Enc = PlyValues::Ascii;
  std::vector<PlyElement> Elements;
};

// ---------------------------------------------------------------- STL

/// vtksys::SystemTools::DetectFileType's rule: 5% or more non-text bytes in the first 256 is binary.
bool LooksBinary(const char* data, std::size_t size)
{
  const std::size_t n = std::min<std::size_t>(size, 256);
  std::size_t text = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if ((c >= 0x20 && c <= 0x7f) || c == '\n' || c == '\r' || c == '\t')
    {
      ++text;
    }
  }
  return n == 0 || static_cast<double>(n - text) / n >= 0.05;
}

/// Merges equal points in order of first appearance (vtkMergePoints: -0 equals 0, NaN equals nothing).
class PointMerger
{
public:
  explicit PointMerger(MeshData& m)
    : Mesh(m)
  {
  }
  int64_t Insert(const float* p)
  {
    Key k;
    bool finite = true;
    for (int i = 0; i < 3; ++i)
    {
      const float v = p[i] == 0.0f ? 0.0f : p[i];
      finite = finite && !std::isnan(v);
      std::memcpy(&k.Bits[i], &v, 4);
    }
    const int64_t next = static_cast<int64_t>(this->Mesh.NumberOfPoints());
    if (finite)
    {
      auto it = this->Map.emplace(k, next);
      if (!it.second)
      {
        return it.first->second;
      }
    }
    this->Mesh.Points.insert(this->Mesh.Points.end(), p, p + 3);
    return next;
  }

private:
  struct Key
  {
    uint32_t Bits[3];
    bool operator==(const Key& o) const
    {
      return Bits[0] == o.Bits[0] && Bits[1] == o.Bits[1] && Bits[2] == o.Bits[2];
    }
  };
  struct Hash
  {
    std::size_t operator()(const Key& k) const
    {
      uint64_t h = 1469598103934665603ull;
      for (uint32_t b : k.Bits)
      {
        h = (h ^ b) * 1099511628211ull;
      }
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  MeshData& Mesh;
  std::unordered_map<Key, int64_t, Hash> Map;
};

void AddTriangle(MeshData& mesh, PointMerger& merger, const float v[9])
{
  const int64_t a = merger.Insert(v), b = merger.Insert(v + 3), c = merger.Insert(v + 6);
  if (a != b && a != c && b != c)
  {
    mesh.Connectivity.push_back(a);
    mesh.Connectivity.push_back(b);
    mesh.Connectivity.push_back(c);
    mesh.Offsets.push_back(static_cast<int64_t>(mesh.Connectivity.size()));
  }
}

MeshReadStatus ReadBinarySTL(const char* data, std::size_t size, Budget& memory, MeshData& mesh,
  std::string& why)
{
  if (size < 84)
  {
    why = "a binary STL needs 84 bytes of header, this one has " + std::to_string(size);
    return MeshReadStatus::Failed;
  }
  uint32_t declared;
  std::memcpy(&declared, data + 80, 4); // little-endian, as x86 and the format
  const uint64_t available = (size - 84) / 50;
  if (declared > available)
  {
    why = "binary STL declares " + std::to_string(declared) + " triangles, its " +
      std::to_string(size) + " bytes hold " + std::to_string(available) + " (truncated)";
    return MeshReadStatus::Failed;
  }
  // VTK ignores a count of 0 ("many .stl files contain bogus count") and reads to the end.
  const uint64_t n = declared == 0 ? available : declared;
  if (!memory.Take(n, 3 * 12 + 3 * 8 + 8 + 48, "the triangles", why))
  {
    return MeshReadStatus::Failed;
  }
  mesh.Points.reserve(3 * 3 * std::min<uint64_t>(n, 1u << 20));
  PointMerger merger(mesh);
  for (uint64_t t = 0; t < n; ++t)
  {
    float v[9];
    std::memcpy(v, data + 84 + 50 * t + 12, 36);
    AddTriangle(mesh, merger, v);
  }
  return MeshReadStatus::Read;
}

/// Words and lines of an ASCII STL.
struct StlCursor
{
  const char* P;
  const char* End;

  /// The next word (false at the end).
  bool Word(std::string& w)
  {
    while (this->P < this->End && (IsSpace(*this->P) || *this->P == '\n'))
      ++this->P;
    const char* s = this->P;
    while (this->P < this->End && !(IsSpace(*this->P) || *this->P == '\n'))
      ++this->P;
    w.assign(s, this->P);
    return !w.empty();
  }

  void SkipLine()
  {
    while (this->P < this->End && *this->P != '\n')
      ++this->P;
  }
};

/// A facet after its 'facet' word: [normal ...], outer loop, three vertex
/// lines (their nine numbers into v), endloop, endfacet.
bool ReadStlFacet(StlCursor& in, float v[9], std::string& why)
{
  std::string w;
  in.SkipLine();
  if (!in.Word(w) || w != "outer" || !in.Word(w) || w != "loop")
  {
    why = "expected 'outer loop'";
    return false;
  }
  for (int k = 0; k < 3; ++k)
  {
    if (!in.Word(w) || w != "vertex")
    {
      why = "expected 'vertex' (a facet needs three)";
      return false;
    }
    for (int c = 0; c < 3; ++c)
    {
      while (in.P < in.End && IsSpace(*in.P))
        ++in.P;
      const char* stop = nullptr;
      if (!ParseFloat(in.P, in.End, v[3 * k + c], &stop))
      {
        why = "a vertex needs three numbers";
        return false;
      }
      in.P = stop;
    }
  }
  if (!in.Word(w) || w != "endloop" || !in.Word(w) || w != "endfacet")
  {
    why = "expected 'endloop' and 'endfacet'";
    return false;
  }
  return true;
}

/// ASCII STL: solid, facet [normal ...], outer loop, three vertex lines, endloop, endfacet, endsolid.
MeshReadStatus ReadAsciiSTL(const char* data, std::size_t size, MeshData& mesh, std::string& why)
{
  StlCursor in{ data, data + size };
  std::string w;
  if (!in.Word(w) || w != "solid")
  {
    why = "an ASCII STL starts with 'solid'";
    return MeshReadStatus::Failed;
  }
  in.SkipLine();
  PointMerger merger(mesh);
  for (;;)
  {
    if (!in.Word(w))
    {
      why = "no endsolid (truncated file?)"; // VTK refuses it too
      return MeshReadStatus::Failed;
    }
    if (w == "endsolid")
    {
      in.SkipLine();
      if (!in.Word(w))
        return MeshReadStatus::Read;
      if (w != "solid")
      {
        why = "'" + w.substr(0, 40) + "' after endsolid";
        return MeshReadStatus::Failed;
      }
      in.SkipLine();
      continue;
    }
    if (w != "facet")
    {
      why = "expected 'facet', got '" + w.substr(0, 40) + "'";
      return MeshReadStatus::Failed;
    }
    float v[9];
    if (!ReadStlFacet(in, v, why))
    {
      return MeshReadStatus::Failed;
    }
    AddTriangle(mesh, merger, v);
  }
}

} // namespace

std::size_t InputMemoryLimit()
{
  if (const char* env = std::getenv("ITAO_MEMORY_LIMIT_MB"))
  {
    char* end = nullptr;
    const double mb = std::strtod(env, &end);
    if (end != env && *end == 0 && mb > 0 && mb < 1e12)
    {
      return static_cast<std::size_t>(mb * 1048576.0);
    }
  }
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  const double half = pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * page : 0.0;
  return static_cast<std::size_t>(std::max(half, 1073741824.0));
}

MeshReadStatus ReadMesh(MeshFormat format, const char* data, std::size_t size,
  std::size_t memoryLimit, MeshData& mesh, std::string& why)
{
  mesh = MeshData();
  try
  {
    switch (format)
    {
      case MeshFormat::OBJ:
        return OBJParser(data, size, memoryLimit).Parse(mesh, why);
      case MeshFormat::PLY:
        return PLYParser(data, size, memoryLimit).Parse(mesh, why);
      default:
      {
        Budget memory(memoryLimit);
        // Like VTK: a file that starts like text is ASCII.
        return LooksBinary(data, size) ? ReadBinarySTL(data, size, memory, mesh, why)
                                       : ReadAsciiSTL(data, size, mesh, why);
      }
    }
  }
  catch (const std::bad_alloc&)
  {
    mesh = MeshData();
    why = "out of memory while reading the mesh";
    return MeshReadStatus::Failed;
  }
  catch (const std::length_error&)
  {
    mesh = MeshData();
    why = "the mesh is too large";
    return MeshReadStatus::Failed;
  }
}

MeshReadStatus ReadMeshFile(MeshFormat format, const std::string& fileName,
  std::size_t memoryLimit, MeshData& mesh, std::string& why)
{
  struct stat st;
  if (stat(fileName.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
  {
    why = "not a regular file";
    return MeshReadStatus::Failed;
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > memoryLimit)
  {
    why = "the file (" + std::to_string(size) +
      " bytes) is larger than the memory limit (raise it with ITAO_MEMORY_LIMIT_MB)";
    return MeshReadStatus::Failed;
  }
  std::vector<char> bytes;
  try
  {
    bytes.resize(size);
  }
  catch (const std::bad_alloc&)
  {
    why = "out of memory reading the file";
    return MeshReadStatus::Failed;
  }
  std::FILE* f = std::fopen(fileName.c_str(), "rb");
  if (!f)
  {
    why = "cannot open it for reading";
    return MeshReadStatus::Failed;
  }
  const std::size_t got = size ? std::fread(bytes.data(), 1, size, f) : 0;
  std::fclose(f);
  if (got != size)
  {
    why = "cannot read it whole";
    return MeshReadStatus::Failed;
  }
  return ReadMesh(format, bytes.data(), bytes.size(), memoryLimit - size, mesh, why);
}

} // namespace itao
