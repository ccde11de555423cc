// Tests of the VTK output (particle frames, .pvd collection, walls), read back with VTK's own
// XML reader and the .pvd with Boost.PropertyTree (vtkXMLCollectionReader is not in Debian's VTK).
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVariant.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <cmath>
#include <cspm_internal/vtk_output.hpp>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "support.hpp"

namespace cspm {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// n owned particles with distinct, non-round values, plus `ghosts` ghost particles that must
/// not be written; extra fields "alpha" and "divv".
template <int Dim>
Particles<Dim> make_particles(Index n, Index ghosts = 0) {
  Particles<Dim> ps;
  ps.resize(n + ghosts);
  for (Index i = 0; i < n + ghosts; ++i) {
    for (int d = 0; d < Dim; ++d) {
      ps.x(d, i) = 0.01 * double(i) + 0.3 * d + 1.0 / 3.0;
      ps.v(d, i) = std::sin(double(i) + d);
    }
    ps.rho[i] = 1.0 + double(i) / 7.0;
    ps.p[i] = std::exp(-0.01 * double(i));
    ps.u[i] = 2.5 + 1e-3 * double(i) / 3.0;
    ps.h[i] = 0.02 + 1e-5 * std::sqrt(double(i));
    ps.m[i] = 1e-3 / 3.0 + 1e-9 * double(i);
    ps.c[i] = std::sqrt(1.4 * ps.p[i] / ps.rho[i]);
    ps.flags[i] = int(i % 8);
    ps.id[i] = (std::int64_t(1) << 40) + 7 * i;  // not the index, and beyond 32 bits
  }
  Scalars& alpha = ps.require_field("alpha");
  Scalars& divv = ps.require_field("divv");
  for (Index i = 0; i < n + ghosts; ++i) {
    alpha[i] = std::cos(double(i)) / 3.0;
    divv[i] = -double(i) * 1e-7;
  }
  ps.n_owned = n;
  return ps;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path) {
  EXPECT_TRUE(fs::exists(path)) << path;
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  return grid;
}

vtkDataArray* point_array(vtkUnstructuredGrid* g, const char* name, int type, int components) {
  vtkDataArray* a = g->GetPointData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  if (!a) return nullptr;
  EXPECT_EQ(a->GetDataType(), type) << name;
  EXPECT_EQ(a->GetNumberOfComponents(), components) << name;
  EXPECT_EQ(a->GetNumberOfTuples(), g->GetNumberOfPoints()) << name;
  return a;
}

/// Every point, cell and array of `g` equals the owned particles of `ps`, exactly.
template <int Dim>
void expect_frame(vtkUnstructuredGrid* g, const Particles<Dim>& ps, double t) {
  const Index n = ps.n_owned;
  ASSERT_EQ(g->GetNumberOfPoints(), n);
  ASSERT_EQ(g->GetNumberOfCells(), n);
  vtkDataArray* vel = point_array(g, "velocity", VTK_DOUBLE, 3);
  vtkDataArray* flags = point_array(g, "flags", VTK_INT, 1);
  vtkDataArray* id = point_array(g, "id", VTK_TYPE_INT64, 1);
  ASSERT_TRUE(vel && flags && id);
  struct Column {
    const char* name;
    const Scalars* s;
  };
  std::vector<Column> cols = {{"rho", &ps.rho}, {"p", &ps.p}, {"u", &ps.u},
                              {"h", &ps.h},     {"m", &ps.m}, {"c", &ps.c}};
  for (const auto& [name, f] : ps.fields) cols.push_back({name.c_str(), &f});
  std::vector<vtkDataArray*> arrays;
  for (const Column& col : cols) {
    arrays.push_back(point_array(g, col.name, VTK_DOUBLE, 1));
    ASSERT_NE(arrays.back(), nullptr);
  }
  vtkNew<vtkIdList> ids;
  int bad = 0;  // count mismatches instead of one failure per value
  for (Index i = 0; i < n; ++i) {
    double x[3];
    g->GetPoints()->GetPoint(i, x);
    for (int d = 0; d < 3; ++d) {
      bad += x[d] != (d < Dim ? ps.x(d, i) : 0.0);
      bad += vel->GetComponent(i, d) != (d < Dim ? ps.v(d, i) : 0.0);
    }
    for (std::size_t k = 0; k < cols.size(); ++k) {
      bad += arrays[k]->GetComponent(i, 0) != (*cols[k].s)[i];
    }
    bad += flags->GetComponent(i, 0) != ps.flags[i];
    bad += vtkTypeInt64(id->GetVariantValue(i).ToTypeInt64()) != ps.id[i];  // exact, not a double
    bad += g->GetCellType(i) != VTK_VERTEX;
    g->GetCellPoints(i, ids);
    bad += ids->GetNumberOfIds() != 1 || ids->GetId(0) != i;
  }
  EXPECT_EQ(bad, 0);
  vtkDataArray* time = g->GetFieldData()->GetArray("TimeValue");
  ASSERT_NE(time, nullptr);
  EXPECT_EQ(time->GetNumberOfTuples(), 1);
  EXPECT_EQ(time->GetComponent(0, 0), t);
}

/// No temporary (".name.tmpPID") left in the folder.
void expect_no_temporaries(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name.front(), '.') << name;
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  }
}

struct PvdEntry {
  double t;
  std::string file;
};

std::vector<PvdEntry> read_pvd(const std::string& path) {
  boost::property_tree::ptree pt;
  boost::property_tree::read_xml(path, pt);
  EXPECT_EQ(pt.get<std::string>("VTKFile.<xmlattr>.type"), "Collection");
  EXPECT_EQ(pt.get<std::string>("VTKFile.<xmlattr>.byte_order"), "LittleEndian");
  std::vector<PvdEntry> out;
  for (const auto& [key, child] : pt.get_child("VTKFile.Collection")) {
    if (key != "DataSet") continue;
    EXPECT_EQ(child.get<std::string>("<xmlattr>.part"), "0");
    out.push_back({std::stod(child.get<std::string>("<xmlattr>.timestep")),
                   child.get<std::string>("<xmlattr>.file")});
  }
  return out;
}

TEST(VtkOutput, ParseEncoding) {
  EXPECT_EQ(parse_vtk_encoding("appended"), VtkEncoding::Appended);
  EXPECT_EQ(parse_vtk_encoding("binary"), VtkEncoding::Binary);
  EXPECT_EQ(parse_vtk_encoding("ascii"), VtkEncoding::Ascii);
  try {
    parse_vtk_encoding("zlib");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("zlib"), std::string::npos) << what;
    for (const char* valid : {"appended", "binary", "ascii"}) {
      EXPECT_NE(what.find(valid), std::string::npos) << what;
    }
  }
}

TEST(VtkOutput, Frame1D) {
  const std::string dir = test::scratch_dir("vtk_output_frame1d");
  const auto ps = make_particles<1>(300, 7);
  VtkOutput<1> out(dir);
  out.write_frame(ps, 0.125);
  EXPECT_EQ(out.frames(), 1u);
  expect_frame<1>(read_vtu(dir + "/particles_00000.vtu"), ps, 0.125);
  expect_no_temporaries(dir);
}

TEST(VtkOutput, Frame2D) {
  const std::string dir = test::scratch_dir("vtk_output_frame2d");
  const auto ps = make_particles<2>(417, 13);
  VtkOutput<2> out(dir);
  out.write_frame(ps, 1.0 / 3.0);
  expect_frame<2>(read_vtu(dir + "/particles_00000.vtu"), ps, 1.0 / 3.0);
  expect_no_temporaries(dir);
}

TEST(VtkOutput, Frame3D) {
  const std::string dir = test::scratch_dir("vtk_output_frame3d");
  const auto ps = make_particles<3>(200);
  VtkOutput<3> out(dir);
  out.write_frame(ps, 2.0);
  expect_frame<3>(read_vtu(dir + "/particles_00000.vtu"), ps, 2.0);
}

TEST(VtkOutput, EmptyFrame) {
  const std::string dir = test::scratch_dir("vtk_output_empty");
  const auto ps = make_particles<2>(0, 3);
  VtkOutput<2> out(dir);
  out.write_frame(ps, 0.0);
  const auto g = read_vtu(dir + "/particles_00000.vtu");
  EXPECT_EQ(g->GetNumberOfPoints(), 0);
  EXPECT_EQ(g->GetNumberOfCells(), 0);
}

TEST(VtkOutput, CreatesMissingFolder) {
  const std::string dir = test::scratch_dir("vtk_output_mkdir") + "/a/b";
  VtkOutput<1> out(dir);
  out.write_frame(make_particles<1>(5), 0.0);
  EXPECT_TRUE(fs::exists(dir + "/particles_00000.vtu"));
}

TEST(VtkOutput, PvdListsFramesInOrder) {
  const std::string dir = test::scratch_dir("vtk_output_pvd");
  VtkOutput<2> out(dir);
  const std::vector<double> times = {0.0, 0.1, 1.0 / 3.0};
  std::vector<Particles<2>> frames;
  for (std::size_t k = 0; k < times.size(); ++k) {
    frames.push_back(make_particles<2>(100 + Index(k)));
    frames.back().rho *= double(k + 1);
    out.write_frame(frames.back(), times[k]);
    EXPECT_EQ(read_pvd(dir + "/particles.pvd").size(), k + 1);
  }
  EXPECT_EQ(out.frames(), 3u);
  const auto entries = read_pvd(dir + "/particles.pvd");
  ASSERT_EQ(entries.size(), 3u);
  const char* names[] = {"particles_00000.vtu", "particles_00001.vtu", "particles_00002.vtu"};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(entries[k].t, times[k]);  // 17 significant digits round-trip exactly
    EXPECT_EQ(entries[k].file, names[k]);
    expect_frame<2>(read_vtu(dir + "/" + entries[k].file), frames[k], times[k]);
  }
  expect_no_temporaries(dir);
}

TEST(VtkOutput, SameSizeFramesReuseBuffersWithNewValues) {
  const std::string dir = test::scratch_dir("vtk_output_reuse");
  VtkOutput<2> out(dir);
  auto ps = make_particles<2>(50, 2);
  out.write_frame(ps, 0.0);
  const auto first = ps;
  ps.x *= 2.0;
  ps.v.array() += 1.0;
  ps.rho *= 3.0;
  out.write_frame(ps, 1.0);
  expect_frame<2>(read_vtu(dir + "/particles_00000.vtu"), first, 0.0);
  expect_frame<2>(read_vtu(dir + "/particles_00001.vtu"), ps, 1.0);
  // The ranges in the XML headers follow the new values too.
  const auto points_line = [](const std::string& text) {
    const auto at = text.find("Name=\"Points\"");
    return text.substr(at, text.find('>', at) - at);
  };
  EXPECT_NE(points_line(test::read_text(dir + "/particles_00000.vtu")),
            points_line(test::read_text(dir + "/particles_00001.vtu")));
}

TEST(VtkOutput, EncodingsReadBackIdentically) {
  const auto ps = make_particles<2>(257, 5);
  const std::vector<std::pair<VtkEncoding, std::string>> encodings = {
      {VtkEncoding::Appended, "appended"},
      {VtkEncoding::Binary, "binary"},
      {VtkEncoding::Ascii, "ascii"}};
  for (const auto& [enc, name] : encodings) {
    SCOPED_TRACE(name);
    const std::string dir = test::scratch_dir("vtk_output_enc_" + name);
    VtkOutput<2> out(dir, enc);
    out.write_frame(ps, 0.7);
    const std::string file = dir + "/particles_00000.vtu";
    expect_frame<2>(read_vtu(file), ps, 0.7);
    const std::string text = test::read_text(file);
    const std::string head = text.substr(0, text.find("<AppendedData"));
    EXPECT_NE(head.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_EQ(text.find("compressor"), std::string::npos);
    if (enc == VtkEncoding::Appended) {
      EXPECT_NE(text.find("<AppendedData encoding=\"raw\">"), std::string::npos);
      EXPECT_NE(head.find("format=\"appended\""), std::string::npos);
    } else {
      EXPECT_EQ(text.find("<AppendedData"), std::string::npos);
      EXPECT_NE(head.find("format=\"" + name + "\""), std::string::npos);
    }
    expect_no_temporaries(dir);
  }
}

/// The points of cell `c` of the walls grid.
std::vector<std::array<double, 3>> cell_points(vtkUnstructuredGrid* g, vtkIdType c) {
  vtkNew<vtkIdList> ids;
  g->GetCellPoints(c, ids);
  std::vector<std::array<double, 3>> out(ids->GetNumberOfIds());
  for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
    g->GetPoints()->GetPoint(ids->GetId(k), out[k].data());
  }
  return out;
}

void expect_point(const std::array<double, 3>& p, double x, double y, double z) {
  EXPECT_NEAR(p[0], x, 1e-14);
  EXPECT_NEAR(p[1], y, 1e-14);
  EXPECT_NEAR(p[2], z, 1e-14);
}

double cell_value(vtkUnstructuredGrid* g, const char* name, vtkIdType c) {
  vtkDataArray* a = g->GetCellData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  return a ? a->GetComponent(c, 0) : std::nan("");
}

std::string cell_string(vtkUnstructuredGrid* g, const char* name, vtkIdType c) {
  auto* a = vtkStringArray::SafeDownCast(g->GetCellData()->GetAbstractArray(name));
  EXPECT_NE(a, nullptr) << name;
  return a ? a->GetValue(c) : "(none)";
}

double time_value(vtkUnstructuredGrid* g) {
  vtkDataArray* time = g->GetFieldData()->GetArray("TimeValue");
  EXPECT_TRUE(time && time->GetNumberOfTuples() == 1);
  return time ? time->GetComponent(0, 0) : std::nan("");
}

TEST(VtkOutput, Walls1DMovingVertexPerFrame) {
  const std::string dir = test::scratch_dir("vtk_output_walls1d");
  VtkOutput<1> out(dir);
  Wall<1> w;
  w.name = "piston";
  w.point << 0.3;
  w.normal << -1.0;
  test::move_at(w, Vec<1>(-2.0), 0.05);
  const Eigen::AlignedBox<double, 1> box(Vec<1>(0.0), Vec<1>(1.0));
  const std::vector<std::vector<std::string>> treatments = {{"zero_normal_velocity", "impact"}};
  EXPECT_THROW(out.write_walls({w}, treatments, box), std::logic_error);  // no frame yet
  const auto ps = make_particles<1>(10);
  out.write_frame(ps, 0.0);
  out.write_walls({}, treatments, box);  // no walls: nothing written
  EXPECT_FALSE(fs::exists(dir + "/walls_00000.vtu"));
  EXPECT_FALSE(fs::exists(dir + "/walls.pvd"));
  out.write_walls({w}, treatments, box);
  EXPECT_EQ(read_pvd(dir + "/walls.pvd").size(), 1u);
  out.write_frame(ps, 0.1);
  out.write_walls({w}, treatments, box);
  expect_no_temporaries(dir);

  const auto entries = read_pvd(dir + "/walls.pvd");
  ASSERT_EQ(entries.size(), 2u);
  const double pos[] = {0.3, 0.3 - 2.0 * 0.05}, vel[] = {0.0, -2.0}, t[] = {0.0, 0.1};
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(entries[k].t, t[k]);
    EXPECT_EQ(entries[k].file, "walls_0000" + std::to_string(k) + ".vtu");
    const auto g = read_vtu(dir + "/" + entries[k].file);
    ASSERT_EQ(g->GetNumberOfCells(), 1);  // the wall at this frame's time only
    ASSERT_EQ(g->GetNumberOfPoints(), 1);
    EXPECT_EQ(time_value(g), t[k]);
    vtkDataArray* normal = point_array(g, "normal", VTK_DOUBLE, 3);
    vtkDataArray* velocity = point_array(g, "velocity", VTK_DOUBLE, 3);
    ASSERT_TRUE(normal && velocity);
    EXPECT_EQ(g->GetCellType(0), VTK_VERTEX);
    const auto pts = cell_points(g, 0);
    ASSERT_EQ(pts.size(), 1u);
    expect_point(pts[0], pos[k], 0.0, 0.0);
    EXPECT_EQ(cell_value(g, "wall_id", 0), 0.0);
    EXPECT_EQ(cell_string(g, "name", 0), "piston");
    EXPECT_EQ(cell_string(g, "treatments", 0), "zero_normal_velocity, impact");
    EXPECT_EQ(normal->GetComponent(0, 0), -1.0);
    EXPECT_EQ(normal->GetComponent(0, 1), 0.0);
    EXPECT_EQ(velocity->GetComponent(0, 0), vel[k]);
    EXPECT_EQ(velocity->GetComponent(0, 2), 0.0);
  }
}

TEST(VtkOutput, Walls2DFiniteAndInfinite) {
  const std::string dir = test::scratch_dir("vtk_output_walls2d");
  VtkOutput<2> out(dir);
  out.write_frame(make_particles<2>(4), 0.0);
  Wall<2> finite;
  finite.point << 0.5, 0.0;
  finite.normal << 1.0, 0.0;
  finite.half_extent = 0.25;
  Wall<2> floor;  // infinite, horizontal
  floor.point << 0.2, 0.0;
  floor.normal << 0.0, 1.0;
  Wall<2> diagonal;  // infinite, x + y = 1
  diagonal.point << 0.5, 0.5;
  diagonal.normal << -std::sqrt(0.5), -std::sqrt(0.5);
  Wall<2> outside;  // infinite, misses the box: no cell
  outside.point << 0.0, 5.0;
  outside.normal << 0.0, -1.0;
  const Eigen::AlignedBox<double, 2> box(Vec<2>(0.0, -1.0), Vec<2>(1.0, 2.0));
  out.write_walls({finite, floor, diagonal, outside}, {}, box);

  const auto g = read_vtu(dir + "/walls_00000.vtu");
  ASSERT_EQ(g->GetNumberOfCells(), 3);
  for (vtkIdType c = 0; c < 3; ++c) {
    EXPECT_EQ(g->GetCellType(c), VTK_LINE);
    EXPECT_EQ(cell_value(g, "wall_id", c), double(c));
    EXPECT_EQ(cell_string(g, "treatments", c), "");  // none given
  }
  EXPECT_EQ(time_value(g), 0.0);
  // Tangent (-n_y, n_x): the segment runs from point - e * tangent to point + e * tangent.
  auto p = cell_points(g, 0);
  ASSERT_EQ(p.size(), 2u);
  expect_point(p[0], 0.5, -0.25, 0.0);
  expect_point(p[1], 0.5, 0.25, 0.0);
  p = cell_points(g, 1);
  ASSERT_EQ(p.size(), 2u);
  expect_point(p[0], 1.0, 0.0, 0.0);
  expect_point(p[1], 0.0, 0.0, 0.0);
  p = cell_points(g, 2);
  ASSERT_EQ(p.size(), 2u);
  expect_point(p[0], 0.0, 1.0, 0.0);
  expect_point(p[1], 1.0, 0.0, 0.0);
  vtkDataArray* normal = point_array(g, "normal", VTK_DOUBLE, 3);
  ASSERT_NE(normal, nullptr);
  EXPECT_EQ(normal->GetComponent(2, 1), 1.0);
  EXPECT_EQ(normal->GetComponent(2, 2), 0.0);

  Wall<2> infinite = floor;
  EXPECT_THROW(out.write_walls({infinite}, {}, Eigen::AlignedBox<double, 2>()), std::runtime_error);
  expect_no_temporaries(dir);
}

TEST(VtkOutput, Walls3DQuadAndClippedPlanes) {
  const std::string dir = test::scratch_dir("vtk_output_walls3d");
  VtkOutput<3> out(dir);
  out.write_frame(make_particles<3>(4), 0.0);
  Wall<3> finite;
  finite.point << 0.0, 0.0, 0.5;
  finite.normal << 0.0, 0.0, 1.0;
  finite.half_extent = 0.5;
  Wall<3> level = finite;  // infinite z = 0.5: the square section of the unit cube
  level.point << 0.3, 0.3, 0.5;
  level.half_extent = kInf;
  Wall<3> oblique;  // infinite x + y + z = 1.5: a regular hexagon
  oblique.point << 0.5, 0.5, 0.5;
  oblique.normal = Vec<3>(1.0, 1.0, 1.0).normalized();
  const Eigen::AlignedBox<double, 3> box(Vec<3>::Zero(), Vec<3>::Ones());
  out.write_walls({finite, level, oblique}, {}, box);

  const auto g = read_vtu(dir + "/walls_00000.vtu");
  ASSERT_EQ(g->GetNumberOfCells(), 3);
  EXPECT_EQ(g->GetCellType(0), VTK_QUAD);
  EXPECT_EQ(g->GetCellType(1), VTK_QUAD);
  EXPECT_EQ(g->GetCellType(2), VTK_POLYGON);
  for (vtkIdType c = 0; c < 2; ++c) {
    const auto p = cell_points(g, c);
    ASSERT_EQ(p.size(), 4u);
    const double lo = c == 0 ? -0.5 : 0.0, hi = c == 0 ? 0.5 : 1.0;
    for (const auto& y : p) {
      EXPECT_TRUE(y[0] == lo || y[0] == hi) << y[0];
      EXPECT_TRUE(y[1] == lo || y[1] == hi) << y[1];
      EXPECT_EQ(y[2], 0.5);
    }
    // Consecutive corners share an edge of the square (ordered around it).
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& a = p[k];
      const auto& b = p[(k + 1) % 4];
      EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), hi - lo, 1e-14);
    }
  }
  const auto hex = cell_points(g, 2);
  ASSERT_EQ(hex.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& a = hex[k];
    const auto& b = hex[(k + 1) % 6];
    EXPECT_NEAR(a[0] + a[1] + a[2], 1.5, 1e-14);
    EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]), std::sqrt(0.5), 1e-14);
  }
}

TEST(VtkOutput, FailureNamesFileAndLeavesNoTemporary) {
  const std::string dir = test::scratch_dir("vtk_output_failure");
  fs::create_directories(dir + "/particles_00000.vtu/occupied");  // the rename cannot succeed
  VtkOutput<2> out(dir);
  try {
    out.write_frame(make_particles<2>(10), 0.0);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("particles_00000.vtu"), std::string::npos) << e.what();
  }
  EXPECT_EQ(out.frames(), 0u);
  EXPECT_FALSE(fs::exists(dir + "/particles.pvd"));
  expect_no_temporaries(dir);
}

TEST(VtkOutput, FieldNameClashIsRejected) {
  const std::string dir = test::scratch_dir("vtk_output_clash");
  auto ps = make_particles<1>(4);
  ps.require_field("rho");
  VtkOutput<1> out(dir);
  EXPECT_THROW(out.write_frame(ps, 0.0), std::runtime_error);
  expect_no_temporaries(dir);
}

// [output] fields: only the point data named (the points always), in a frame that reads back;
// a name outside the list is rejected with the valid ones.
TEST(VtkOutput, FieldsChooseThePointData) {
  const std::string dir = test::scratch_dir("vtk_output_fields");
  const auto ps = make_particles<2>(30);
  VtkOutput<2> out(dir, VtkEncoding::Appended, {"p", "id"});
  out.write_frame(ps, 0.5);
  const auto g = read_vtu(dir + "/particles_00000.vtu");
  ASSERT_EQ(g->GetNumberOfPoints(), 30);
  std::vector<std::string> names;
  for (int k = 0; k < g->GetPointData()->GetNumberOfArrays(); ++k)
    names.push_back(g->GetPointData()->GetArrayName(k));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"id", "p"}));
  vtkDataArray* id = point_array(g, "id", VTK_TYPE_INT64, 1);
  ASSERT_NE(id, nullptr);
  for (Index i = 0; i < 30; ++i) EXPECT_EQ(id->GetVariantValue(i).ToTypeInt64(), ps.id[i]);
  // "extra": the fields plugins declared, and no standard array.
  VtkOutput<2> extra(dir + "/extra", VtkEncoding::Appended, {"extra"});
  extra.write_frame(ps, 0.5);
  const auto e = read_vtu(dir + "/extra/particles_00000.vtu");
  EXPECT_EQ(e->GetPointData()->GetNumberOfArrays(), 2);
  EXPECT_NE(e->GetPointData()->GetArray("alpha"), nullptr);
  try {
    VtkOutput<2> bad(dir, VtkEncoding::Appended, {"p", "pressure"});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("unknown frame field 'pressure' (valid: velocity, rho"),
              std::string::npos)
        << err.what();
  }
}

}  // namespace
}  // namespace cspm
