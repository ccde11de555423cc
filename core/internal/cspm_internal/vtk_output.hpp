// VTK output of a run for ParaView: particle frames (DIR/particles_NNNNN.vtu), their collection
// (DIR/particles.pvd), the walls at each frame (DIR/walls_NNNNN.vtu) and theirs (DIR/walls.pvd),
// all written atomically.
#pragma once

#include <Eigen/Geometry>
#include <cspm/particles.hpp>
#include <cspm/state.hpp>
#include <cspm/wall.hpp>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace cspm {

namespace detail {
struct VtkFrameBuffers;  // VTK arrays reused from frame to frame (vtk_output.cpp)
}

/// How the arrays of a .vtu are stored: appended raw binary (default, fastest), inline base64,
/// or ASCII text.
enum class VtkEncoding { Appended, Binary, Ascii };

/// "appended" | "binary" | "ascii"; anything else throws std::invalid_argument listing them.
VtkEncoding parse_vtk_encoding(const std::string& name);

/// The names `[output] fields` chooses a frame's point data from: the standard arrays, and
/// `extra` for every field a plugin declared (Particles::fields). The points (positions) are
/// always written: they are the frame's geometry.
inline const std::vector<std::string>& frame_field_names() {
  static const std::vector<std::string> names = {"velocity", "rho", "p",     "u",  "h",
                                                 "m",        "c",   "flags", "id", "extra"};
  return names;
}

/// Writes the frames of one run into a folder (created if missing). Not thread-safe. Keeps the
/// cell arrays and (1D/2D) padded point/velocity arrays of the last frame, 65 bytes per particle
/// (17 in 3D), so later frames of the same size allocate nothing large.
template <int Dim>
class VtkOutput {
 public:
  /// `fields`: the point data to write, from frame_field_names() (empty: all of them); a name
  /// not in that list throws std::invalid_argument.
  explicit VtkOutput(std::string dir, VtkEncoding enc = VtkEncoding::Appended,
                     std::vector<std::string> fields = {});
  ~VtkOutput();
  VtkOutput(VtkOutput&&) noexcept;
  VtkOutput& operator=(VtkOutput&&) noexcept;

  /// Writes DIR/particles_NNNNN.vtu (NNNNN = frame number from 00000) for the owned particles
  /// [0, ps.n_owned): points padded to 3D, one VTK_VERTEX per particle, point data velocity
  /// (3 components), rho, p, u, h, m, c (Float64), flags (Int32), id (Int64) and every entry of
  /// ps.fields (those the fields chosen name); field data TimeValue. Then rewrites
  /// DIR/particles.pvd listing every frame so far with its time. Throws std::runtime_error naming
  /// the file on failure.
  void write_frame(const Particles<Dim>& ps, double t);

  /// Writes DIR/walls_NNNNN.vtu with the NNNNN and time t of the particle frame written last
  /// (throws std::logic_error if none): every wall at t from its motion law, then rewrites
  /// DIR/walls.pvd listing every walls frame so far. 1D: a vertex; 2D: a segment
  /// point + shift(t) +- half_extent along (-n_y, n_x); 3D: a square quad of side
  /// 2 * half_extent. Infinite walls are clipped to `box` (in 3D the plane-box polygon); a wall
  /// that misses the box gets no cell. Point data normal, velocity (velocity_at(t), 3
  /// components); cell data wall_id (Int32, the index in walls), name and treatments (strings;
  /// treatments[i], the names of wall i's treatments, joined by ", "; missing: empty); field
  /// data TimeValue. Writes nothing if walls is empty.
  void write_walls(const std::vector<Wall<Dim>>& walls,
                   const std::vector<std::vector<std::string>>& treatments,
                   const Eigen::AlignedBox<double, Dim>& box);

  /// A distributed run's rank of ranks: each frame is then this rank's piece
  /// DIR/particles_NNNNN_RRRR.vtu, and rank 0 writes DIR/particles_NNNNN.pvtu (ParaView's
  /// parallel format, naming every rank's piece), which particles.pvd lists.
  void set_piece(int rank, int ranks) {
    rank_ = rank;
    ranks_ = ranks;
  }

  /// Number of particle frames written so far.
  std::size_t frames() const { return times_.size(); }

  const std::string& dir() const { return dir_; }

  /// The frames written so far, to or from a checkpoint: a restarted run numbers its frames on
  /// and lists the earlier ones in its .pvd files (continued, not overwritten).
  void state(StateArchive& a) {
    a.value("frames.times", times_);
    a.value("frames.pieces", pieces_);
    a.value("frames.walls", wall_frames_);
  }

 private:
  void ensure_dir() const;
  /// Rewrites DIR/STEM.pvd listing the frames `frames` (indices into times_): STEM_NNNNN.vtu, or
  /// particles_NNNNN.pvtu for a frame in pieces.
  void write_pvd(const std::string& stem, const std::vector<std::size_t>& frames) const;

  std::string dir_;
  VtkEncoding enc_;
  std::vector<std::string> fields_;       // the point data written (every name: all)
  std::vector<double> times_;             // time of frame k
  std::vector<int> pieces_;               // the pieces of frame k (> 1: a .pvtu; after a resume
                                          // on another number of ranks, not all the same)
  std::vector<std::size_t> wall_frames_;  // the frames with a walls_NNNNN.vtu
  std::unique_ptr<detail::VtkFrameBuffers> buffers_;
  int rank_ = 0, ranks_ = 1;  // set_piece
};

extern template class VtkOutput<1>;
extern template class VtkOutput<2>;
extern template class VtkOutput<3>;

}  // namespace cspm
