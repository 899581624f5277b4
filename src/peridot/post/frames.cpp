#include "peridot/post/frames.hpp"

#include <expat.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>

#include "peridot/core/error.hpp"

namespace peridot::post {

namespace fs = std::filesystem;
static_assert(std::endian::native == std::endian::little, "the .vtu reader assumes little endian");

namespace {

using Attrs = std::map<std::string, std::string>;
struct Element {
  std::string name;
  Attrs attrs;
  int line = 0;
  std::vector<std::string> parents;  // names of the enclosing elements, outermost first
};

// Parses an XML text (complete or, with final = false, a prefix of one) into the list of its
// start tags. Expat does the XML; errors name the file and line.
std::vector<Element> parse_tags(const fs::path& file, const char* data, std::size_t size,
                                bool final) {
  struct State {
    std::vector<Element> out;
    std::vector<std::string> stack;
    XML_Parser parser;
  } st;
  std::unique_ptr<XML_ParserStruct, void (*)(XML_Parser)> parser(XML_ParserCreate(nullptr),
                                                                 XML_ParserFree);
  if (!parser) throw std::bad_alloc();
  st.parser = parser.get();
  XML_SetUserData(parser.get(), &st);
  XML_SetElementHandler(
      parser.get(),
      [](void* user, const XML_Char* name, const XML_Char** atts) {
        auto* s = static_cast<State*>(user);
        Element e{name, {}, static_cast<int>(XML_GetCurrentLineNumber(s->parser)), s->stack};
        for (int i = 0; atts[i]; i += 2) e.attrs[atts[i]] = atts[i + 1];
        s->out.push_back(std::move(e));
        s->stack.emplace_back(name);
      },
      [](void* user, const XML_Char*) { static_cast<State*>(user)->stack.pop_back(); });
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(
        fmt::format("{}: {} bytes of XML, more than an index or a frame's header "
                    "can be (2 GiB)",
                    file.string(), size));
  if (XML_Parse(parser.get(), data, static_cast<int>(size), final) != XML_STATUS_OK)
    throw InputError(fmt::format("{}:{}: not valid XML: {}", file.string(),
                                 XML_GetCurrentLineNumber(parser.get()),
                                 XML_ErrorString(XML_GetErrorCode(parser.get()))));
  return std::move(st.out);
}

const std::string& attr(const fs::path& file, const Element& e, const std::string& key) {
  auto it = e.attrs.find(key);
  if (it == e.attrs.end())
    throw InputError(
        fmt::format("{}:{}: <{}> has no '{}' attribute", file.string(), e.line, e.name, key));
  return it->second;
}

std::string attr_or(const Element& e, const std::string& key, const std::string& fallback) {
  auto it = e.attrs.find(key);
  return it == e.attrs.end() ? fallback : it->second;
}

std::uint64_t to_uint(const fs::path& file, const Element& e, const std::string& key) {
  const std::string& s = attr(file, e, key);
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || s[0] == '-')
    throw InputError(fmt::format("{}:{}: <{} {}=\"{}\">: expected a non-negative integer",
                                 file.string(), e.line, e.name, key, s));
  return v;
}

std::string read_all(const fs::path& file, const char* what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open '{}' ({})", file.string(), what));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::size_t size_of(ScalarType t) {
  switch (t) {
    case ScalarType::Float64:
    case ScalarType::Int64:
      return 8;
    case ScalarType::Int32:
      return 4;
    case ScalarType::UInt8:
      return 1;
  }
  return 1;
}

bool parse_type(const std::string& s, ScalarType& t) {
  if (s == "Float64")
    t = ScalarType::Float64;
  else if (s == "Int32")
    t = ScalarType::Int32;
  else if (s == "Int64")
    t = ScalarType::Int64;
  else if (s == "UInt8")
    t = ScalarType::UInt8;
  else
    return false;
  return true;
}

}  // namespace

std::vector<FrameEntry> read_pvd(const fs::path& path) {
  if (!fs::exists(path))
    throw InputError(
        fmt::format("'{}' does not exist: expected the output folder of `peridot "
                    "run` (holding fields.pvd) or a .pvd file",
                    path.string()));
  const fs::path pvd = fs::is_directory(path) ? path / "fields.pvd" : path;
  if (!fs::exists(pvd))
    throw InputError(fmt::format(
        "'{}' does not exist: expected the fields.pvd index that `peridot run` writes in its "
        "output folder (did the run write fields?)",
        pvd.string()));
  const std::string text = read_all(pvd, "the frame index");
  const auto tags = parse_tags(pvd, text.data(), text.size(), true);
  if (tags.empty() || tags[0].name != "VTKFile" || attr_or(tags[0], "type", "") != "Collection")
    throw InputError(
        fmt::format("{}: expected a <VTKFile type=\"Collection\"> (a .pvd index)", pvd.string()));
  std::vector<FrameEntry> frames;
  for (const Element& e : tags) {
    if (e.name != "DataSet") continue;
    const std::string& ts = attr(pvd, e, "timestep");
    FrameEntry f;
    std::size_t used = 0;
    try {
      f.time = std::stod(ts, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != ts.size() || ts.empty())
      throw InputError(fmt::format("{}:{}: <DataSet timestep=\"{}\">: expected a number",
                                   pvd.string(), e.line, ts));
    const fs::path file = attr(pvd, e, "file");
    f.file = file.is_absolute() ? file : pvd.parent_path() / file;
    frames.push_back(std::move(f));
  }
  return frames;
}

bool Frame::has(std::string_view name) const {
  return std::any_of(arrays.begin(), arrays.end(),
                     [&](const PointData& a) { return a.name == name; });
}

std::vector<std::string> Frame::names() const {
  std::vector<std::string> out;
  for (const auto& a : arrays) out.push_back(a.name);
  return out;
}

const PointData& Frame::array(std::string_view name) const {
  for (const auto& a : arrays)
    if (a.name == name) return a;
  throw InputError(fmt::format("{}: no point array '{}' (it has: {})", file.string(), name,
                               fmt::join(names(), ", ")));
}

std::vector<double> Frame::doubles(std::string_view name) const {
  const PointData& a = array(name);
  const std::size_t count = a.bytes.size() / size_of(a.type);
  std::vector<double> out(count);
  auto convert = [&]<typename T>(T) {
    for (std::size_t i = 0; i < count; ++i) {
      T v;
      std::memcpy(&v, a.bytes.data() + i * sizeof(T), sizeof(T));
      out[i] = static_cast<double>(v);
    }
  };
  switch (a.type) {
    case ScalarType::Float64:
      convert(double{});
      break;
    case ScalarType::Int32:
      convert(std::int32_t{});
      break;
    case ScalarType::Int64:
      convert(std::int64_t{});
      break;
    case ScalarType::UInt8:
      convert(std::uint8_t{});
      break;
  }
  return out;
}

std::vector<std::int64_t> Frame::integers(std::string_view name) const {
  const PointData& a = array(name);
  if (a.type == ScalarType::Float64)
    throw InputError(fmt::format("{}: point array '{}' is Float64, expected an integer array",
                                 file.string(), name));
  const std::size_t count = a.bytes.size() / size_of(a.type);
  std::vector<std::int64_t> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (a.type == ScalarType::Int32) {
      std::int32_t v;
      std::memcpy(&v, a.bytes.data() + 4 * i, 4);
      out[i] = v;
    } else if (a.type == ScalarType::Int64) {
      std::memcpy(&out[i], a.bytes.data() + 8 * i, 8);
    } else {
      out[i] = a.bytes[i];
    }
  }
  return out;
}

Frame read_vtu(const fs::path& file, const std::vector<std::string>& only) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(
        fmt::format("cannot open '{}' (a .vtu frame listed in fields.pvd)", file.string()));
  const std::uint64_t file_size = fs::file_size(file);

  // The XML header runs up to <AppendedData encoding="raw">; the raw data starts after the '_'
  // that follows it. Read blocks until the tag is found.
  std::string head;
  std::size_t tag = std::string::npos, tag_end = std::string::npos, underscore = std::string::npos;
  constexpr std::size_t kBlock = 1 << 16;
  while (true) {
    const std::size_t old = head.size();
    head.resize(old + kBlock);
    in.read(head.data() + old, static_cast<std::streamsize>(kBlock));
    head.resize(old + static_cast<std::size_t>(in.gcount()));
    if (tag == std::string::npos) tag = head.find("<AppendedData");
    if (tag != std::string::npos && tag_end == std::string::npos) tag_end = head.find('>', tag);
    if (tag_end != std::string::npos) underscore = head.find('_', tag_end);
    if (underscore != std::string::npos) break;
    if (!in || head.size() > (64u << 20))
      throw InputError(fmt::format(
          "{}: no <AppendedData encoding=\"raw\"> section followed by '_': expected a .vtu "
          "frame written by `peridot run` (raw appended data)",
          file.string()));
  }
  const auto tags = parse_tags(file, head.data(), tag_end + 1, false);
  if (tags.empty() || tags[0].name != "VTKFile" ||
      attr_or(tags[0], "type", "") != "UnstructuredGrid")
    throw InputError(
        fmt::format("{}: expected a <VTKFile type=\"UnstructuredGrid\">", file.string()));
  const Element& root = tags[0];
  if (attr_or(root, "byte_order", "LittleEndian") != "LittleEndian" ||
      attr_or(root, "header_type", "UInt32") != "UInt64" || root.attrs.count("compressor"))
    throw InputError(fmt::format(
        "{}: expected byte_order=\"LittleEndian\", header_type=\"UInt64\" and no compressor "
        "(the layout `peridot run` writes)",
        file.string()));
  const Element& appended = tags.back();
  if (appended.name != "AppendedData" || attr_or(appended, "encoding", "") != "raw")
    throw InputError(fmt::format("{}:{}: expected <AppendedData encoding=\"raw\">", file.string(),
                                 appended.line));
  const std::uint64_t base = underscore + 1;
  // A complete file ends with the closing tags after the data.
  {
    const std::uint64_t tail_len = std::min<std::uint64_t>(file_size, 64);
    std::string tail(tail_len, '\0');
    in.clear();
    in.seekg(static_cast<std::streamoff>(file_size - tail_len));
    in.read(tail.data(), static_cast<std::streamsize>(tail_len));
    const auto last = tail.find_last_not_of(" \t\r\n");
    if (!in || last == std::string::npos || tail.rfind("</VTKFile>") == std::string::npos ||
        tail.rfind("</VTKFile>") + 9 != last)
      throw InputError(fmt::format(
          "{}: does not end with </VTKFile>: the file is truncated (expected a complete .vtu "
          "frame)",
          file.string()));
  }

  Frame fr;
  fr.file = file;
  int pieces = 0;
  for (const Element& e : tags)
    if (e.name == "Piece") {
      ++pieces;
      fr.num_points = to_uint(file, e, "NumberOfPoints");
    }
  if (pieces != 1)
    throw InputError(
        fmt::format("{}: expected exactly one <Piece>, found {}", file.string(), pieces));
  const std::uint64_t n = fr.num_points;

  // Reads DataArray e's block (n × comps values of elem bytes) into dst, sized to hold it. The
  // file must hold the block before anything is allocated: NumberOfPoints may say anything.
  auto load = [&](const Element& e, std::size_t elem, int comps, auto& dst) {
    if (attr(file, e, "format") != "appended")
      throw InputError(fmt::format("{}:{}: DataArray '{}': expected format=\"appended\"",
                                   file.string(), e.line, attr_or(e, "Name", "")));
    const std::uint64_t off = to_uint(file, e, "offset");
    const std::uint64_t value_bytes = static_cast<std::uint64_t>(comps) * elem;
    const std::uint64_t room = file_size - std::min<std::uint64_t>(base, file_size);
    if (off > room || room - off < 8 || (room - off - 8) / value_bytes < n)
      throw InputError(fmt::format(
          "{}: DataArray '{}' ({} points × {} × {} bytes at offset {}) runs past the end of the "
          "file ({} bytes): the file is truncated or corrupt",
          file.string(), attr_or(e, "Name", ""), n, comps, elem, off, file_size));
    const std::uint64_t want = n * value_bytes;
    std::uint64_t bytes = 0;
    in.clear();
    in.seekg(static_cast<std::streamoff>(base + off));
    in.read(reinterpret_cast<char*>(&bytes), 8);
    if (!in || bytes != want)
      throw InputError(fmt::format(
          "{}: DataArray '{}': its block holds {} bytes, expected {} ({} points × {} × {} "
          "bytes): the file is corrupt",
          file.string(), attr_or(e, "Name", ""), bytes, want, n, comps, elem));
    dst.resize(want / sizeof(dst[0]));
    in.read(reinterpret_cast<char*>(dst.data()), static_cast<std::streamsize>(want));
    if (!in)
      throw InputError(
          fmt::format("{}: read error in DataArray '{}'", file.string(), attr_or(e, "Name", "")));
  };

  bool have_points = false;
  std::vector<std::string> all_names;
  for (const Element& e : tags) {
    if (e.name != "DataArray" || e.parents.empty()) continue;
    const std::string& parent = e.parents.back();
    if (parent == "Points") {
      if (attr(file, e, "type") != "Float64" || attr_or(e, "NumberOfComponents", "1") != "3")
        throw InputError(
            fmt::format("{}:{}: expected Float64 points with 3 components", file.string(), e.line));
      load(e, 8, 3, fr.points);
      have_points = true;
    } else if (parent == "PointData") {
      PointData a;
      a.name = attr(file, e, "Name");
      all_names.push_back(a.name);
      if (!only.empty() && std::find(only.begin(), only.end(), a.name) == only.end()) continue;
      const std::string& type = attr(file, e, "type");
      if (type == "Float64")
        a.type = ScalarType::Float64;
      else if (type == "Int32")
        a.type = ScalarType::Int32;
      else if (type == "Int64")
        a.type = ScalarType::Int64;
      else if (type == "UInt8")
        a.type = ScalarType::UInt8;
      else
        throw InputError(
            fmt::format("{}:{}: DataArray '{}' has type {}: expected Float64, "
                        "Int32, Int64 or UInt8",
                        file.string(), e.line, a.name, type));
      const std::uint64_t comps = to_uint(file, e, "NumberOfComponents");
      if (comps < 1 || comps > 64)
        throw InputError(fmt::format("{}:{}: DataArray '{}': NumberOfComponents {} out of range",
                                     file.string(), e.line, a.name, comps));
      a.components = static_cast<int>(comps);
      load(e, size_of(a.type), a.components, a.bytes);
      fr.arrays.push_back(std::move(a));
    }
  }
  if (!have_points) throw InputError(fmt::format("{}: no <Points> DataArray", file.string()));
  for (const auto& name : only)
    if (!fr.has(name))
      throw InputError(fmt::format("{}: no point array '{}' (it has: {})", file.string(), name,
                                   fmt::join(all_names, ", ")));
  return fr;
}

Frame read_pvtu(const fs::path& file, const std::vector<std::string>& only) {
  const std::string text = read_all(file, "a .pvtu frame listed in fields.pvd");
  const auto tags = parse_tags(file, text.data(), text.size(), true);
  if (tags.empty() || tags[0].name != "VTKFile" ||
      attr_or(tags[0], "type", "") != "PUnstructuredGrid")
    throw InputError(fmt::format(
        "{}: expected a <VTKFile type=\"PUnstructuredGrid\"> (the .pvtu index of a distributed "
        "run's pieces)",
        file.string()));

  // The index: the arrays it declares and its pieces.
  Frame fr;
  fr.file = file;
  std::vector<std::string> declared;
  std::vector<const Element*> pieces;
  bool have_points = false;
  for (const Element& e : tags) {
    const std::string parent = e.parents.empty() ? "" : e.parents.back();
    if (e.name == "PDataArray" && parent == "PPointData") {
      PointData a;
      a.name = attr(file, e, "Name");
      const std::string& type = attr(file, e, "type");
      if (!parse_type(type, a.type))
        throw InputError(fmt::format(
            "{}:{}: PDataArray '{}' has type {}: expected Float64, Int32, Int64 or UInt8",
            file.string(), e.line, a.name, type));
      const std::uint64_t comps =
          e.attrs.count("NumberOfComponents") ? to_uint(file, e, "NumberOfComponents") : 1;
      if (comps < 1 || comps > 64)
        throw InputError(fmt::format("{}:{}: PDataArray '{}': NumberOfComponents {} out of range",
                                     file.string(), e.line, a.name, comps));
      a.components = static_cast<int>(comps);
      declared.push_back(a.name);
      if (only.empty() || std::find(only.begin(), only.end(), a.name) != only.end())
        fr.arrays.push_back(std::move(a));
    } else if (e.name == "PDataArray" && parent == "PPoints") {
      if (attr(file, e, "type") != "Float64" || attr_or(e, "NumberOfComponents", "1") != "3")
        throw InputError(
            fmt::format("{}:{}: expected Float64 points with 3 components", file.string(), e.line));
      have_points = true;
    } else if (e.name == "Piece" && parent == "PUnstructuredGrid") {
      pieces.push_back(&e);
    }
  }
  if (!have_points) throw InputError(fmt::format("{}: no <PPoints> PDataArray", file.string()));
  if (pieces.empty()) throw InputError(fmt::format("{}: no <Piece Source=...>", file.string()));
  for (const auto& name : only)
    if (!fr.has(name))
      throw InputError(fmt::format("{}: no point array '{}' (it has: {})", file.string(), name,
                                   fmt::join(declared, ", ")));
  std::vector<std::string> wanted;
  for (const auto& a : fr.arrays) wanted.push_back(a.name);

  // The pieces, each checked against the index, concatenated in order.
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const Element& e = *pieces[k];
    const fs::path source = attr(file, e, "Source");
    const fs::path piece = source.is_absolute() ? source : file.parent_path() / source;
    const std::string where =
        fmt::format("{}:{}: piece {} '{}'", file.string(), e.line, k, piece.string());
    if (!fs::is_regular_file(piece))
      throw InputError(
          fmt::format("{}: does not exist (expected the .vtu of one rank's nodes)", where));
    Frame p;
    try {
      p = read_vtu(piece, only.empty() ? std::vector<std::string>{} : wanted);
    } catch (const InputError& err) {
      throw InputError(fmt::format("{}: {}", where, err.what()));
    }
    if (only.empty() && p.names() != declared)
      throw InputError(fmt::format("{}: has the arrays ({}), the index lists ({})", where,
                                   fmt::join(p.names(), ", "), fmt::join(declared, ", ")));
    for (std::size_t j = 0; j < fr.arrays.size(); ++j) {
      PointData& a = fr.arrays[j];
      const PointData& b = p.array(a.name);
      if (b.type != a.type || b.components != a.components)
        throw InputError(fmt::format(
            "{}: array '{}' is {} with {} components, the index lists {} with {}", where, a.name,
            scalar_type_name(b.type), b.components, scalar_type_name(a.type), a.components));
      a.bytes.insert(a.bytes.end(), b.bytes.begin(), b.bytes.end());
    }
    fr.points.insert(fr.points.end(), p.points.begin(), p.points.end());
    fr.num_points += p.num_points;
  }
  return fr;
}

Frame read_frame(const fs::path& file, const std::vector<std::string>& only) {
  return file.extension() == ".pvtu" ? read_pvtu(file, only) : read_vtu(file, only);
}

const char* scalar_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::Float64:
      return "Float64";
    case ScalarType::Int32:
      return "Int32";
    case ScalarType::Int64:
      return "Int64";
    case ScalarType::UInt8:
      return "UInt8";
  }
  return "?";
}

}  // namespace peridot::post
