#include "peridot/output/vtu.hpp"

#include <fmt/format.h>

#include <numeric>
#include <stdexcept>

#include "peridot/output/file.hpp"
#include "peridot/output/record.hpp"

namespace peridot::output {

namespace {

struct Blob {
  const void* data;
  std::uint64_t bytes;
};

const char* vtk_type(const PointArray& a) {
  switch (a.data.index()) {
    case 0:
      return "Float64";
    case 1:
      return "Int32";
    case 2:
      return "Int64";
    default:
      return "UInt8";
  }
}

std::size_t elem_size(const PointArray& a) {
  switch (a.data.index()) {
    case 0:
      return 8;
    case 1:
      return 4;
    case 2:
      return 8;
    default:
      return 1;
  }
}

const void* raw(const PointArray& a) {
  return std::visit([](auto p) { return static_cast<const void*>(p); }, a.data);
}

}  // namespace

void write_vtu(const std::filesystem::path& path, std::size_t n, const double* points,
               const std::vector<PointArray>& arrays) {
  record(path);
  // Cells: one vertex per node.
  std::vector<std::int64_t> connectivity(n), offsets(n);
  std::iota(connectivity.begin(), connectivity.end(), 0);
  std::iota(offsets.begin(), offsets.end(), 1);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX

  std::vector<Blob> blobs;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n";
  xml += fmt::format(
      "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  std::uint64_t offset = 0;
  auto add = [&](const std::string& open, const void* data, std::uint64_t bytes) {
    xml += fmt::format("{} format=\"appended\" offset=\"{}\"/>\n", open, offset);
    blobs.push_back({data, bytes});
    offset += sizeof(std::uint64_t) + bytes;
  };
  xml += "      <PointData>\n";
  for (const auto& a : arrays)
    add(fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"",
                    vtk_type(a), a.name, a.components),
        raw(a), static_cast<std::uint64_t>(n * a.components * elem_size(a)));
  xml += "      </PointData>\n      <Points>\n";
  add("        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"", points,
      n * 3 * 8);
  xml += "      </Points>\n      <Cells>\n";
  add("        <DataArray type=\"Int64\" Name=\"connectivity\"", connectivity.data(), n * 8);
  add("        <DataArray type=\"Int64\" Name=\"offsets\"", offsets.data(), n * 8);
  add("        <DataArray type=\"UInt8\" Name=\"types\"", types.data(), n);
  xml +=
      "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n"
      "   _";

  // Written to a temporary name and renamed: a frame is complete or absent. On an error the
  // temporary is removed and the frames written before stay as they were.
  write_atomically(path, [&](OutFile& out) {
    out.write(xml);
    for (const Blob& b : blobs) {
      out.write(&b.bytes, sizeof(b.bytes));
      out.write(b.data, b.bytes);
    }
    out.write("\n  </AppendedData>\n</VTKFile>\n");
  });
}

void write_pvtu(const std::filesystem::path& path, const std::vector<PointArray>& arrays,
                const std::vector<std::string>& pieces) {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "  <PUnstructuredGrid GhostLevel=\"0\">\n    <PPointData>\n";
  for (const auto& a : arrays)
    xml += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n",
                       vtk_type(a), a.name, a.components);
  xml +=
      "    </PPointData>\n    <PPoints>\n"
      "      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n"
      "    </PPoints>\n    <PCells>\n"
      "      <PDataArray type=\"Int64\" Name=\"connectivity\"/>\n"
      "      <PDataArray type=\"Int64\" Name=\"offsets\"/>\n"
      "      <PDataArray type=\"UInt8\" Name=\"types\"/>\n    </PCells>\n";
  for (const auto& p : pieces) {
    xml += fmt::format("    <Piece Source=\"{}\"/>\n", p);
    record(path.parent_path() / p);  // the other ranks' pieces: rank 0 keeps the record
  }
  xml += "  </PUnstructuredGrid>\n</VTKFile>\n";
  write_atomically(path, xml);
}

void PvdWriter::resume(std::vector<std::pair<double, std::string>> frames) {
  frames_ = std::move(frames);
  write();
}

void PvdWriter::add(double time, const std::string& file) {
  frames_.emplace_back(time, file);
  write();
}

void PvdWriter::write() const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [t, f] : frames_)
    xml += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t,
                       f);
  xml += "  </Collection>\n</VTKFile>\n";
  write_atomically(path_, xml);
}

}  // namespace peridot::output
