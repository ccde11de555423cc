// VTK XML output (vtkXMLUnstructuredGridWriter, uncompressed, 64-bit headers and ids) of the
// particle frames and walls, and the .pvd collection written by hand; every file atomically.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkType.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cmath>
#include <cspm/atomic_file.hpp>
#include <cspm/deck.hpp>
#include <cspm_internal/checked_file.hpp>
#include <cspm_internal/vtk_output.hpp>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <locale>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cspm {

static_assert(sizeof(vtkIdType) == 8, "cspm's VTK output expects 64-bit vtkIdType");
static_assert(sizeof(int) == 4, "flags are written as Int32");

namespace detail {

struct VtkFrameBuffers {
  vtkSmartPointer<vtkDoubleArray> points = vtkSmartPointer<vtkDoubleArray>::New();
  vtkSmartPointer<vtkDoubleArray> velocity = vtkSmartPointer<vtkDoubleArray>::New();
  // A copy of the ids: VTK's 64-bit integer is long long, std::int64_t is long (no view).
  vtkSmartPointer<vtkTypeInt64Array> id = vtkSmartPointer<vtkTypeInt64Array>::New();
  vtkSmartPointer<vtkCellArray> cells;  // n_cells VTK_VERTEX cells
  vtkSmartPointer<vtkUnsignedCharArray> types;
  Index n_cells = -1;
};

}  // namespace detail

VtkEncoding parse_vtk_encoding(const std::string& name) {
  if (name == "appended") return VtkEncoding::Appended;
  if (name == "binary") return VtkEncoding::Binary;
  if (name == "ascii") return VtkEncoding::Ascii;
  throw std::invalid_argument("unknown VTK encoding '" + name +
                              "' (valid: appended, binary, ascii)");
}

namespace {

using Vec3 = Eigen::Vector3d;

template <int Dim>
Vec3 pad(const Eigen::Ref<const Vec<Dim>>& v) {
  Vec3 out = Vec3::Zero();
  out.template head<Dim>() = v;
  return out;
}

/// Writes `grid` to `path` (an empty temporary of write_atomically) with the writer settings of
/// cspm. VTK renders it into memory and cspm writes the bytes itself: vtkXMLWriter reports
/// success on a full disk and leaves a truncated file, every write of write_file_checked is
/// checked, and so is the size.
void write_grid(vtkUnstructuredGrid* grid, const std::string& path, VtkEncoding enc) {
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->WriteToOutputStringOn();
  writer->SetHeaderTypeToUInt64();
  writer->SetIdTypeToInt64();
  writer->SetByteOrderToLittleEndian();
  writer->SetCompressorTypeToNone();
  switch (enc) {
    case VtkEncoding::Appended:
      writer->SetDataModeToAppended();
      writer->EncodeAppendedDataOff();
      break;
    case VtkEncoding::Binary:
      writer->SetDataModeToBinary();
      break;
    case VtkEncoding::Ascii:
      writer->SetDataModeToAscii();
      break;
  }
  if (writer->Write() == 0)
    throw std::runtime_error("vtkXMLUnstructuredGridWriter failed (out of memory?)");
  internal::write_file_checked(path, writer->GetOutputString());  // a copy: VTK keeps its own
}

/// A VTK view of `n * components` values owned by the particle store (no copy). The writer only
/// reads; save = 1 stops VTK from ever freeing them. Valid while the store is unchanged.
template <class Array, class T>
vtkSmartPointer<Array> wrap(const char* name, const T* data, Index n, int components = 1) {
  auto a = vtkSmartPointer<Array>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetArray(const_cast<T*>(data), vtkIdType(n) * components, 1);
  return a;
}

/// The first n columns of v padded to 3 components: `buffer` reused, or a view if Dim == 3.
template <int Dim>
vtkSmartPointer<vtkDoubleArray> padded(vtkDoubleArray* buffer, const char* name,
                                       const Points<Dim>& v, Index n) {
  if constexpr (Dim == 3) {
    (void)buffer;
    return wrap<vtkDoubleArray>(name, v.data(), n, 3);
  } else {
    buffer->SetName(name);
    buffer->SetNumberOfComponents(3);
    buffer->SetNumberOfTuples(n);  // keeps the allocation when n is unchanged
    double* out = buffer->GetPointer(0);
    for (Index i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) out[3 * i + d] = v(d, i);
      for (int d = Dim; d < 3; ++d) out[3 * i + d] = 0.0;
    }
    buffer->Modified();  // new values: the cached range is stale
    return buffer;
  }
}

template <int Dim>
void check_sizes(const Particles<Dim>& ps) {
  const Index n = ps.n_owned;
  if (n < 0 || n > ps.size()) {
    throw std::invalid_argument("n_owned = " + std::to_string(n) + " outside [0, " +
                                std::to_string(ps.size()) + "]");
  }
  const auto check = [n](const std::string& name, Index size) {
    if (size < n) {
      throw std::invalid_argument("particle column '" + name + "' has " + std::to_string(size) +
                                  " entries, fewer than n_owned = " + std::to_string(n));
    }
  };
  check("x", ps.x.cols());
  check("velocity", ps.v.cols());
  check("m", ps.m.size());
  check("rho", ps.rho.size());
  check("p", ps.p.size());
  check("u", ps.u.size());
  check("h", ps.h.size());
  check("c", ps.c.size());
  check("flags", ps.flags.size());
  check("id", ps.id.size());
  const auto& standard = frame_field_names();
  for (const auto& [name, f] : ps.fields) {
    if (std::find(standard.begin(), standard.end(), name) != standard.end()) {
      throw std::invalid_argument("extra field '" + name + "' clashes with a standard array");
    }
    check(name, f.size());
  }
}

/// Field data TimeValue = t: the name ParaView reads a lone .vtu's time from.
void add_time(vtkUnstructuredGrid* grid, double t) {
  vtkNew<vtkDoubleArray> time;
  time->SetName("TimeValue");
  time->SetNumberOfTuples(1);
  time->SetValue(0, t);
  grid->GetFieldData()->AddArray(time);
}

template <int Dim>
vtkSmartPointer<vtkUnstructuredGrid> particle_grid(const Particles<Dim>& ps, double t,
                                                   const std::vector<std::string>& fields,
                                                   detail::VtkFrameBuffers& buf) {
  check_sizes(ps);
  const Index n = ps.n_owned;
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();

  vtkNew<vtkPoints> points;
  points->SetData(padded<Dim>(buf.points, "Points", ps.x, n));
  grid->SetPoints(points);

  // One VTK_VERTEX per particle: offsets 0..n, connectivity 0..n-1 (rebuilt when n changes).
  if (buf.n_cells != n) {
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfTuples(n + 1);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfTuples(n);
    vtkIdType* off = offsets->GetPointer(0);
    vtkIdType* conn = connectivity->GetPointer(0);
    for (Index i = 0; i < n; ++i) off[i] = conn[i] = i;
    off[n] = n;
    buf.cells = vtkSmartPointer<vtkCellArray>::New();
    buf.cells->SetData(offsets, connectivity);
    buf.types = vtkSmartPointer<vtkUnsignedCharArray>::New();
    buf.types->SetNumberOfTuples(n);
    std::fill_n(buf.types->GetPointer(0), n, static_cast<unsigned char>(VTK_VERTEX));
    buf.n_cells = n;
  }
  grid->SetCells(buf.types, buf.cells);

  vtkPointData* pd = grid->GetPointData();
  const auto wanted = [&](const char* name) {
    return std::find(fields.begin(), fields.end(), name) != fields.end();
  };
  if (wanted("velocity")) pd->AddArray(padded<Dim>(buf.velocity, "velocity", ps.v, n));
  for (auto [name, a] : {std::pair{"rho", &ps.rho},
                         {"p", &ps.p},
                         {"u", &ps.u},
                         {"h", &ps.h},
                         {"m", &ps.m},
                         {"c", &ps.c}})
    if (wanted(name)) pd->AddArray(wrap<vtkDoubleArray>(name, a->data(), n));
  if (wanted("flags")) pd->AddArray(wrap<vtkIntArray>("flags", ps.flags.data(), n));
  if (wanted("id")) {
    buf.id->SetName("id");
    buf.id->SetNumberOfTuples(n);  // keeps the allocation when n is unchanged
    std::copy_n(ps.id.data(), n, buf.id->GetPointer(0));
    buf.id->Modified();
    pd->AddArray(buf.id);
  }
  if (wanted("extra"))
    for (const auto& [name, f] : ps.fields)
      pd->AddArray(wrap<vtkDoubleArray>(name.c_str(), f.data(), n));

  add_time(grid, t);
  return grid;
}

/// The wall's outline at time t (points in cell order), clipped to the box where infinite;
/// empty if it misses the box.
template <int Dim>
std::vector<Vec3> wall_outline(const Wall<Dim>& w, double t,
                               const Eigen::AlignedBox<double, Dim>& box) {
  const Vec<Dim> q = w.point + w.shift(t);
  const bool infinite = !std::isfinite(w.half_extent);
  if (infinite && Dim >= 2 && box.isEmpty()) {
    throw std::invalid_argument("wall '" + w.name +
                                "' is infinite but the bounding box to clip it is empty");
  }
  if constexpr (Dim == 1) {
    return {pad<1>(q)};
  } else if constexpr (Dim == 2) {
    const Vec<2> tangent(-w.normal.y(), w.normal.x());
    double s0 = -w.half_extent, s1 = w.half_extent;
    if (infinite) {  // slab clipping of the line q + s * tangent
      s0 = -std::numeric_limits<double>::infinity();
      s1 = std::numeric_limits<double>::infinity();
      for (int d = 0; d < 2; ++d) {
        const double lo = box.min()[d], hi = box.max()[d];
        if (tangent[d] == 0.0) {
          if (q[d] < lo || q[d] > hi) return {};
          continue;
        }
        double a = (lo - q[d]) / tangent[d], b = (hi - q[d]) / tangent[d];
        if (a > b) std::swap(a, b);
        s0 = std::max(s0, a);
        s1 = std::min(s1, b);
      }
      if (!(s0 < s1)) return {};
    }
    return {pad<2>(q + s0 * tangent), pad<2>(q + s1 * tangent)};
  } else {
    // Orthonormal tangents a, b (a from the axis least aligned with n; b = n x a).
    const Vec3 n = w.normal.normalized();
    Index axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    Vec3 a = Vec3::Unit(axis) - n[axis] * n;
    a.normalize();
    const Vec3 b = n.cross(a);
    if (!infinite) {
      const double e = w.half_extent;
      return {q - e * a - e * b, q + e * a - e * b, q + e * a + e * b, q - e * a + e * b};
    }
    // Polygon of the plane n.(y - q) = 0 inside the box: crossings of the 12 box edges.
    const Vec3 lo = box.min(), hi = box.max();
    const double tol = 1e-12 * std::max(1.0, (hi - lo).norm());
    std::vector<Vec3> pts;
    const auto add = [&](const Vec3& y) {
      for (const Vec3& z : pts) {
        if ((z - y).norm() <= tol) return;
      }
      pts.push_back(y);
    };
    for (int d = 0; d < 3; ++d) {
      const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
      for (int c = 0; c < 4; ++c) {
        Vec3 p0;
        p0[d] = lo[d];
        p0[e1] = c & 1 ? hi[e1] : lo[e1];
        p0[e2] = c & 2 ? hi[e2] : lo[e2];
        Vec3 p1 = p0;
        p1[d] = hi[d];
        const double d0 = n.dot(p0 - q), d1 = n.dot(p1 - q);
        if (std::abs(d0) <= tol) add(p0);
        if (std::abs(d1) <= tol) add(p1);
        if ((d0 < -tol && d1 > tol) || (d0 > tol && d1 < -tol)) {
          add(p0 + (d0 / (d0 - d1)) * (p1 - p0));
        }
      }
    }
    if (pts.size() < 3) return {};
    Vec3 centre = Vec3::Zero();
    for (const Vec3& y : pts) centre += y;
    centre /= double(pts.size());
    const auto angle = [&](const Vec3& y) {
      return std::atan2(b.dot(y - centre), a.dot(y - centre));
    };
    std::sort(pts.begin(), pts.end(),
              [&](const Vec3& y, const Vec3& z) { return angle(y) < angle(z); });
    return pts;
  }
}

int cell_type(int dim, std::size_t points) {
  if (dim == 1) return VTK_VERTEX;
  if (dim == 2) return VTK_LINE;
  return points == 4 ? VTK_QUAD : VTK_POLYGON;
}

std::string number(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << v;
  return s.str();
}

/// STEM_NNNNN.vtu, the file of frame k.
std::string frame_name(const char* stem, std::size_t k) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%s_%05zu.vtu", stem, k);
  return buf;
}

/// A distributed run's files of frame k: rank r's piece, and the .pvtu that names them all.
std::string piece_name(std::size_t k, int r) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "particles_%05zu_%04d.vtu", k, r);
  return buf;
}
std::string pvtu_name(std::size_t k) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "particles_%05zu.pvtu", k);
  return buf;
}

/// Writes DIR/particles_NNNNN.pvtu for frame k of a run on `ranks` ranks: the arrays of rank 0's
/// piece `grid` (every piece has the same), and every rank's piece.
void write_pvtu(const std::string& dir, std::size_t k, int ranks, vtkUnstructuredGrid* grid) {
  const auto array = [](vtkDataArray* a, const char* name) {
    const char* type = a->GetDataType() == VTK_DOUBLE  ? "Float64"
                       : a->GetDataType() == VTK_FLOAT ? "Float32"
                       : a->GetDataTypeSize() == 8     ? "Int64"
                                                       : "Int32";
    std::ostringstream s;
    s << "      <PDataArray type=\"" << type << "\"";
    if (name) s << " Name=\"" << name << "\"";
    s << " NumberOfComponents=\"" << a->GetNumberOfComponents() << "\"/>\n";
    return s.str();
  };
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PUnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <PUnstructuredGrid GhostLevel=\"0\">\n    <PPointData>\n";
  vtkPointData* pd = grid->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
    s << array(pd->GetArray(a), pd->GetArrayName(a));
  s << "    </PPointData>\n    <PPoints>\n"
    << array(grid->GetPoints()->GetData(), nullptr) << "    </PPoints>\n";
  for (int r = 0; r < ranks; ++r) s << "    <Piece Source=\"" << piece_name(k, r) << "\"/>\n";
  s << "  </PUnstructuredGrid>\n</VTKFile>\n";
  write_text_atomically((std::filesystem::path(dir) / pvtu_name(k)).string(), s.str());
}

}  // namespace

template <int Dim>
VtkOutput<Dim>::VtkOutput(std::string dir, VtkEncoding enc, std::vector<std::string> fields)
    : dir_(std::move(dir)),
      enc_(enc),
      fields_(std::move(fields)),
      buffers_(std::make_unique<detail::VtkFrameBuffers>()) {
  const auto& names = frame_field_names();
  for (const auto& f : fields_)
    if (std::find(names.begin(), names.end(), f) == names.end())
      throw std::invalid_argument("unknown frame field '" + f + "' (valid: " + join(names) + ")");
  if (fields_.empty()) fields_ = names;
  ensure_dir();
}

template <int Dim>
VtkOutput<Dim>::~VtkOutput() = default;
template <int Dim>
VtkOutput<Dim>::VtkOutput(VtkOutput&&) noexcept = default;
template <int Dim>
VtkOutput<Dim>& VtkOutput<Dim>::operator=(VtkOutput&&) noexcept = default;

template <int Dim>
void VtkOutput<Dim>::ensure_dir() const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + dir_ + "': " + ec.message());
}

template <int Dim>
void VtkOutput<Dim>::write_frame(const Particles<Dim>& ps, double t) {
  ensure_dir();
  const std::size_t k = times_.size();
  const std::string path = (std::filesystem::path(dir_) /
                            (ranks_ > 1 ? piece_name(k, rank_) : frame_name("particles", k)))
                               .string();
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  write_atomically(path, [&](const std::string& tmp) {
    if (!buffers_) buffers_ = std::make_unique<detail::VtkFrameBuffers>();  // moved from
    grid = particle_grid(ps, t, fields_, *buffers_);
    write_grid(grid, tmp, enc_);
  });
  times_.push_back(t);  // the frame is complete: list it from now on
  pieces_.push_back(ranks_);
  if (rank_ > 0) return;
  if (ranks_ > 1) write_pvtu(dir_, k, ranks_, grid.Get());
  std::vector<std::size_t> frames(times_.size());
  std::iota(frames.begin(), frames.end(), std::size_t(0));
  write_pvd("particles", frames);
}

template <int Dim>
void VtkOutput<Dim>::write_pvd(const std::string& stem,
                               const std::vector<std::size_t>& frames) const {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (std::size_t k : frames) {
    s << "    <DataSet timestep=\"" << number(times_[k]) << "\" group=\"\" part=\"0\" file=\""
      << (pieces_[k] > 1 && stem == "particles" ? pvtu_name(k) : frame_name(stem.c_str(), k))
      << "\"/>\n";
  }
  s << "  </Collection>\n"
    << "</VTKFile>\n";
  write_text_atomically((std::filesystem::path(dir_) / (stem + ".pvd")).string(), s.str());
}

template <int Dim>
void VtkOutput<Dim>::write_walls(const std::vector<Wall<Dim>>& walls,
                                 const std::vector<std::vector<std::string>>& treatments,
                                 const Eigen::AlignedBox<double, Dim>& box) {
  if (walls.empty()) return;
  if (times_.empty()) throw std::logic_error("write_walls before the first write_frame");
  const std::size_t frame = times_.size() - 1;
  const double t = times_.back();
  ensure_dir();
  const std::string path = (std::filesystem::path(dir_) / frame_name("walls", frame)).string();
  write_atomically(path, [&](const std::string& tmp) {
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkDoubleArray> normal;
    normal->SetName("normal");
    normal->SetNumberOfComponents(3);
    vtkNew<vtkDoubleArray> velocity;
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    vtkNew<vtkIntArray> wall_id;
    wall_id->SetName("wall_id");
    vtkNew<vtkStringArray> name;
    name->SetName("name");
    vtkNew<vtkStringArray> treatment;
    treatment->SetName("treatments");
    vtkNew<vtkCellArray> cells;
    std::vector<int> types;
    std::vector<vtkIdType> ids;
    for (std::size_t iw = 0; iw < walls.size(); ++iw) {
      const Wall<Dim>& w = walls[iw];
      const std::vector<Vec3> outline = wall_outline<Dim>(w, t, box);
      if (outline.empty()) continue;
      const Vec3 n = pad<Dim>(w.normal), v = pad<Dim>(w.velocity_at(t));
      ids.clear();
      for (const Vec3& y : outline) {
        ids.push_back(points->InsertNextPoint(y.data()));
        normal->InsertNextTuple(n.data());
        velocity->InsertNextTuple(v.data());
      }
      cells->InsertNextCell(vtkIdType(ids.size()), ids.data());
      types.push_back(cell_type(Dim, outline.size()));
      wall_id->InsertNextValue(int(iw));
      name->InsertNextValue(w.name);
      treatment->InsertNextValue(iw < treatments.size() ? join(treatments[iw]) : "");
    }
    grid->SetPoints(points);
    if (!types.empty()) grid->SetCells(types.data(), cells);
    grid->GetPointData()->AddArray(normal);
    grid->GetPointData()->AddArray(velocity);
    grid->GetCellData()->AddArray(wall_id);
    grid->GetCellData()->AddArray(name);
    grid->GetCellData()->AddArray(treatment);
    add_time(grid, t);
    write_grid(grid, tmp, enc_);
  });
  if (wall_frames_.empty() || wall_frames_.back() != frame) wall_frames_.push_back(frame);
  write_pvd("walls", wall_frames_);
}

template class VtkOutput<1>;
template class VtkOutput<2>;
template class VtkOutput<3>;

}  // namespace cspm
