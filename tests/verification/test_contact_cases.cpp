// Whole-run contact cases through the real deck reader, the penalty_surface plugin and the
// solver: two crossing yarn strips in single-surface contact (no pass-through, load balance,
// penalty scale SFS), a projectile perforating an eroding plate (no projectile node inside a
// remaining plate element, energy), and contacts naming surfaces that do not exist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "plugin/loader.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;

namespace {

std::shared_ptr<weft::Registry> registry() {
  static auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  return reg;
}

weft::RunOptions quiet() {
  weft::RunOptions o;
  o.write_files = false;
  o.progress = 0;
  o.threads = 1;  // small models: one thread (an OpenMP team only adds overhead here)
  return o;
}

// A shell grid like DeckBuilder::shell_grid, but in the plane z = z0 (shell_grid puts every
// node at z = 0). Nodes row by row from first_node, elements from first_elem.
void shell_grid_at(DeckBuilder& d, int nx, int ny, double lx, double ly, int pid, int first_node,
                   int first_elem, double x0, double y0, double z0) {
  d.line("*NODE");
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      d.fmt("%d,%.17g,%.17g,%.17g", first_node + j * (nx + 1) + i, x0 + lx * i / nx,
            y0 + ly * j / ny, z0);
  d.line("*ELEMENT_SHELL");
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n1 = first_node + j * (nx + 1) + i;
      d.fmt("%d,%d,%d,%d,%d,%d", first_elem + j * nx + i, pid, n1, n1 + 1, n1 + nx + 2,
            n1 + nx + 1);
    }
}

// ---------------------------------------------------------------------------------------------
// (a) Crossing yarn strips.
//
// Strip A (part 1) runs along x: 8 x 4 shells, x in [-0.5, 0.5] mm, y in [-0.5, 0.5] mm (4
// shells across), mid-plane z = +t/2. Strip B (part 2) runs along y: 4 x 12 shells, x in
// [-0.6, 0.6] mm (4 shells across), y in [-1.5, 1.5] mm, mid-plane z = -t/2: the strips cross
// in the square |x|, |y| <= 0.5 mm and start exactly touching (contact thickness t/2 + t/2).
// The meshes do not match (A: 0.125 x 0.25 mm, B: 0.3 x 0.25 mm).
// B is held: its two end rows are clamped and every other B node is held in z (the lower yarn
// on a stiff under-layer). Reason: the membrane shells have no bending stiffness, so a free
// span of B with zero pretension would swing as a slack string (period and amplitude set by the
// cube root of the load) and nothing would settle within a short run; held, the only dynamics
// left is A bouncing on the contact springs, which VDC = 40 % damps in a few periods.
// A is free and pushed down onto B by a body load g (*LOAD_BODY_Z): the only other force on A
// is the contact force, so once A has settled its z-momentum stops changing and the time
// average of the contact force on A equals the load m_A g.
constexpr double kT = 1e-4;  // shell thickness 0.1 mm
constexpr double kG = 1e7;   // body load [m/s^2]: a measurable overlap in a short run
constexpr int kAnx = 8, kAny = 4, kBnx = 4, kBny = 12;
constexpr int kAfirst = 1, kBfirst = 1001;

std::string crossing_deck(double sfs, double endtim) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n%.10g,0", endtim);
  d.line("*PART").line("strip A").line("1,1,1");
  d.line("*PART").line("strip B").line("2,1,1");
  d.line("*SECTION_SHELL").line("1,2,1.0,1").fmt("%g,%g,%g,%g", kT, kT, kT, kT);
  d.line("*MAT_ELASTIC").line("1,1440,90e9,0.3");
  shell_grid_at(d, kAnx, kAny, 1e-3, 1e-3, 1, kAfirst, 1, -0.5e-3, -0.5e-3, 0.5 * kT);
  shell_grid_at(d, kBnx, kBny, 1.2e-3, 3e-3, 2, kBfirst, 1001, -0.6e-3, -1.5e-3, -0.5 * kT);
  std::vector<int> ends, rest;
  for (int j = 0; j <= kBny; ++j)
    for (int i = 0; i <= kBnx; ++i)
      (j == 0 || j == kBny ? ends : rest).push_back(kBfirst + j * (kBnx + 1) + i);
  d.node_set(1, ends).node_set(2, rest);
  d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1,0,0,0").line("2,0,0,0,1,0,0,0");
  d.line("*SET_PART_LIST").line("5").line("1,2");
  d.line("*DEFINE_CURVE").line("9").line("0,1").line("1,1");
  d.fmt("*LOAD_BODY_Z\n9,%.10g", kG);
  // The strips start touching at t/2 + t/2: the actual thickness (SSTHK 1); under LS-DYNA's
  // default SSTHK 0 strip A's 0.1 mm shells on 0.125 mm edges would contact at 0.05 mm
  // (test_contact_ssthk.cpp).
  d.line("*CONTROL_CONTACT").line("0.1,0,1,0,1,0,1,0").line("0,0,0,0,0,1,0,0");
  // Single surface on the part set of both strips (SURFATYP 2), no friction, VDC 40 %.
  d.line("*CONTACT_AUTOMATIC_SINGLE_SURFACE").line("5,0,2,0");
  d.line("0.0,0.0,0.0,0.0,40.0");
  d.fmt("%g,%g", sfs, sfs);
  d.line("*END");
  return d.text();
}

struct CrossingResult {
  double min_gap = 1e30;        // smallest (z_A - z_B) - 0 over all A nodes and cycles [m]
  double mean_overlap = 0.0;    // t - (z_A - z_B), mean over A nodes and the settled window
  double force_ratio = 0.0;     // time-averaged contact force on A / (m_A g), settled window
  double energy_ratio = 0.0;
  int64_t cycles = 0;
};

CrossingResult run_crossing(double sfs) {
  const double endtim = 12e-6;
  weft::Model model = weft::read_deck_text(crossing_deck(sfs, endtim), "crossing.k", *registry());
  auto o = quiet();
  CrossingResult res;
  std::vector<int64_t> a_nodes;
  double m_a = 0.0;
  // Settled window: the second half of the run.
  double t1 = -1.0, p1 = 0.0, t2 = 0.0, p2 = 0.0, overlap_sum = 0.0;
  int64_t overlap_n = 0;
  o.on_cycle = [&](const weft::Solver& s) {
    if (a_nodes.empty())
      for (int id = kAfirst; id < kAfirst + (kAnx + 1) * (kAny + 1); ++id) {
        a_nodes.push_back(s.node_index(id));
        m_a += s.mass()[a_nodes.back()];
      }
    // B's mid-surface stays at z = -t/2 (held in z), and every A node lies over it.
    double pz = 0.0;
    for (int64_t i : a_nodes) {
      const double gap = s.x()[3 * i + 2] - (-0.5 * kT);
      res.min_gap = std::min(res.min_gap, gap);
      pz += s.mass()[i] * s.v()[3 * i + 2];
      if (s.time() >= 0.5 * endtim) {
        overlap_sum += kT - gap;
        ++overlap_n;
      }
    }
    if (s.time() >= 0.5 * endtim) {
      if (t1 < 0.0) {
        t1 = s.time();
        p1 = pz;
      }
      t2 = s.time();
      p2 = pz;
    }
  };
  weft::Solver solver(model, registry(), o);
  const auto r = solver.run();
  EXPECT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  // m_A dp/dt = F_contact,z - m_A g  =>  <F_contact,z> = m_A g + (p2 - p1) / (t2 - t1).
  res.force_ratio = (m_a * kG + (p2 - p1) / (t2 - t1)) / (m_a * kG);
  res.mean_overlap = overlap_n ? overlap_sum / overlap_n : 0.0;
  res.energy_ratio = r.energies.ratio();
  res.cycles = r.cycles;
  return res;
}

// SFS = 1: no A node ever gets below B's mid-surface (no pass-through: the gap stays above
// 90 % of the contact thickness t, i.e. the overlap stays under 10 % of t), and once settled the
// time-averaged contact force on A equals the applied load m_A g within 2 % (the residual bounce
// left after VDC damping changes A's momentum by far less than 2 % of the load's impulse).
TEST(ContactCases, crossing_strips_no_pass_through_and_load_balance) {
  const CrossingResult r = run_crossing(1.0);
  EXPECT_GT(r.min_gap, 0.9 * kT) << "smallest A-B mid-surface distance " << r.min_gap;
  EXPECT_GT(r.mean_overlap, 0.0);
  EXPECT_NEAR(r.force_ratio, 1.0, 0.02) << "contact force / load";
  std::printf("crossing SFS 1: cycles %lld, min gap %.6g t, mean overlap %.4g m, F/(m g) %.5f\n",
              static_cast<long long>(r.cycles), r.min_gap / kT, r.mean_overlap, r.force_ratio);
}

// The SOFT = 0 penalty stiffness is proportional to SFS (SFSA for the single surface's one slave
// side; SFSB is set too): the same settled load on a 10x softer spring overlaps 10x more. The
// ratio is exact for linear springs in statics; the tolerance of 20 % covers the residual
// bounce of the time average and the node-to-node redistribution of the load.
TEST(ContactCases, crossing_strips_overlap_scales_with_sfs) {
  const CrossingResult stiff = run_crossing(1.0);
  const CrossingResult soft = run_crossing(0.1);
  ASSERT_GT(stiff.mean_overlap, 0.0);
  const double ratio = soft.mean_overlap / stiff.mean_overlap;
  EXPECT_NEAR(ratio, 10.0, 2.0) << "overlap SFS 0.1 / SFS 1";
  EXPECT_GT(soft.min_gap, 0.0) << "pass-through with SFS 0.1";
  EXPECT_NEAR(soft.force_ratio, 1.0, 0.02);
  std::printf("crossing: overlap SFS 1 %.4g m, SFS 0.1 %.4g m, ratio %.3f\n", stiff.mean_overlap,
              soft.mean_overlap, ratio);
}

// ---------------------------------------------------------------------------------------------
// (b) Eroding contact.
//
// Part 1: an elastic steel cube of 4 x 4 x 4 hexahedra, 3 mm, centred over part 2: a clamped
// 8 x 8 mm steel plate, 1 mm thick (16 x 16 x 2 hexahedra of 0.5 mm), MAT_003 with erosion at
// FS = 0.3. The cube starts 0.05 mm above the plate at 600 m/s and perforates it.
// SFSA = SFSB = 5: with the default penalty (SLSFAC 0.1 x SFS 1, k = 0.1 K A^2/V ~ 8e6 N/m on
// a 0.5 mm face) a cube node of ~1.7e-6 kg meeting the plate at 600 m/s sinks v sqrt(m/k) ~
// 0.27 mm, over half the 0.5 mm element, before it is stopped (seen: nodes inside plate
// elements at 400, 600 and 800 m/s with SFS 1); 5x stiffer gives sqrt(5) less, ~0.12 mm.
constexpr int kPnx = 16, kPny = 16, kPnz = 2;
constexpr int kPfirstNode = 1001, kPfirstElem = 1001;
constexpr double kPlateH = 1e-3;

int plate_node(int i, int j, int k) { return kPfirstNode + (k * (kPny + 1) + j) * (kPnx + 1) + i; }

// tssfac > 0: a *CONTROL_TIMESTEP card with that TSSFAC (else none: LS-DYNA's default 0.9).
std::string eroding_deck(double endtim, double v0, double sfs, double tssfac = 0.0) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n%.10g,0", endtim);
  if (tssfac > 0.0) d.fmt("*CONTROL_TIMESTEP\n0.0,%.10g", tssfac);
  d.line("*PART").line("projectile").line("1,1,1,0,1");
  d.line("*PART").line("plate").line("2,1,2,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.line("*MAT_ELASTIC").line("1,7850,200e9,0.3");
  d.line("*MAT_PLASTIC_KINEMATIC").line("2,7850,200e9,0.3,300e6,1e9,1.0").line("0,0,0.3");
  d.brick(4, 4, 4, 3e-3, 3e-3, 3e-3, 1, 1, 1, -1.5e-3, -1.5e-3, kPlateH + 0.05e-3);
  d.brick(kPnx, kPny, kPnz, 8e-3, 8e-3, kPlateH, 2, kPfirstNode, kPfirstElem, -4e-3, -4e-3, 0.0);
  std::vector<int> edge;
  for (int k = 0; k <= kPnz; ++k)
    for (int j = 0; j <= kPny; ++j)
      for (int i = 0; i <= kPnx; ++i)
        if (i == 0 || j == 0 || i == kPnx || j == kPny) edge.push_back(plate_node(i, j, k));
  d.node_set(1, edge);
  d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1,0,0,0");
  d.line("*INITIAL_VELOCITY_GENERATION").fmt("1,2,0,0,0,%g", -v0).line("0,0,0,0,0,0");
  d.line("*CONTACT_ERODING_SURFACE_TO_SURFACE").line("1,2,3,3").line("0.0,0.0").fmt("%g,%g", sfs, sfs)
      .line("0,1,1");  // ISYM EROSOP IADJ: the eroding contacts' own card
  d.line("*END");
  return d.text();
}

// Natural coordinates of p in the trilinear hexahedron c (LS-DYNA node order) by Newton;
// false if the iteration does not converge (a badly distorted element).
bool hex_natural(const double (&c)[8][3], const double p[3], double (&r)[3]) {
  static const double s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                 {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  r[0] = r[1] = r[2] = 0.0;
  for (int it = 0; it < 30; ++it) {
    double f[3] = {-p[0], -p[1], -p[2]}, J[3][3] = {};
    for (int a = 0; a < 8; ++a) {
      const double n[3] = {1 + s[a][0] * r[0], 1 + s[a][1] * r[1], 1 + s[a][2] * r[2]};
      const double N = 0.125 * n[0] * n[1] * n[2];
      const double dN[3] = {0.125 * s[a][0] * n[1] * n[2], 0.125 * s[a][1] * n[0] * n[2],
                            0.125 * s[a][2] * n[0] * n[1]};
      for (int i = 0; i < 3; ++i) {
        f[i] += N * c[a][i];
        for (int j = 0; j < 3; ++j) J[i][j] += c[a][i] * dN[j];
      }
    }
    const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                       J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                       J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    if (!(std::fabs(det) > 0.0)) return false;
    double inv[3][3];
    inv[0][0] = (J[1][1] * J[2][2] - J[1][2] * J[2][1]) / det;
    inv[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) / det;
    inv[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) / det;
    inv[1][0] = (J[1][2] * J[2][0] - J[1][0] * J[2][2]) / det;
    inv[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) / det;
    inv[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) / det;
    inv[2][0] = (J[1][0] * J[2][1] - J[1][1] * J[2][0]) / det;
    inv[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) / det;
    inv[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) / det;
    double step = 0.0;
    for (int i = 0; i < 3; ++i) {
      double d = 0.0;
      for (int j = 0; j < 3; ++j) d += inv[i][j] * f[j];
      r[i] -= d;
      step += std::fabs(d);
    }
    if (std::fabs(r[0]) > 5 || std::fabs(r[1]) > 5 || std::fabs(r[2]) > 5) return false;
    if (step < 1e-12) return true;
  }
  return false;
}

struct Intrusion {
  int count = 0;          // projectile nodes inside the core of an alive plate element
  int unresolved = 0;     // element/node pairs whose Newton inversion failed (near the element)
  int alive = 0, eroded = 0;
  double worst = 0.0;     // largest 1 - max|r_i| of an intruding node (1 = at the centre)
  std::string detail;     // the first intrusions: node, element, natural coordinates
};

// A projectile node counts as inside an alive plate element when all its natural coordinates
// are within +-kCore: then it lies at least (1 - kCore)/2 = 20 % of the element's size inside
// every face. Tolerance reason: the penalty lets a contacting node sink slightly into the face
// it presses on (a few % of the 0.5 mm element at 600 m/s with SFS 5), which is contact, not pass-through.
constexpr double kCore = 0.6;

Intrusion intrusion(const weft::Solver& s) {
  Intrusion out;
  const auto& x = s.x();
  std::vector<int64_t> proj;
  for (int id = 1; id <= 125; ++id) proj.push_back(s.node_index(id));
  for (int k = 0; k < kPnz; ++k)
    for (int j = 0; j < kPny; ++j)
      for (int i = 0; i < kPnx; ++i) {
        const int eid = kPfirstElem + (k * kPny + j) * kPnx + i;
        bool alive = true;
        double st[6], eps = 0.0;
        if (!s.element_state(eid, alive, st, eps)) {
          ++out.unresolved;
          continue;
        }
        if (!alive) {
          ++out.eroded;
          continue;
        }
        ++out.alive;
        const int ids[8] = {plate_node(i, j, k),         plate_node(i + 1, j, k),
                            plate_node(i + 1, j + 1, k), plate_node(i, j + 1, k),
                            plate_node(i, j, k + 1),     plate_node(i + 1, j, k + 1),
                            plate_node(i + 1, j + 1, k + 1), plate_node(i, j + 1, k + 1)};
        double c[8][3], lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
        for (int a = 0; a < 8; ++a) {
          const int64_t n = s.node_index(ids[a]);
          for (int d = 0; d < 3; ++d) {
            c[a][d] = x[3 * n + d];
            lo[d] = std::min(lo[d], c[a][d]);
            hi[d] = std::max(hi[d], c[a][d]);
          }
        }
        for (int64_t n : proj) {
          const double p[3] = {x[3 * n], x[3 * n + 1], x[3 * n + 2]};
          bool in_box = true;
          for (int d = 0; d < 3; ++d) in_box = in_box && p[d] >= lo[d] && p[d] <= hi[d];
          if (!in_box) continue;
          double r[3];
          if (!hex_natural(c, p, r)) {
            ++out.unresolved;
            continue;
          }
          const double m = std::max({std::fabs(r[0]), std::fabs(r[1]), std::fabs(r[2])});
          if (m < kCore) {
            ++out.count;
            out.worst = std::max(out.worst, 1.0 - m);
            if (out.count <= 4) {
              char buf[200];
              std::snprintf(buf, sizeof buf, " [node index %lld in element %d (r %.3f %.3f %.3f, eps_p %.3f)]",
                            static_cast<long long>(n), eid, r[0], r[1], r[2], eps);
              out.detail += buf;
            }
          }
        }
      }
  return out;
}

// The cube perforates the plate: some plate elements erode, the eroding contact keeps holding
// the cube out of what is left (no projectile node inside an alive plate element, checked every
// cycle and at the end), and the energy ratio stays within 5 %. Why 5 % and not the 2 % of a
// non-eroding impact: each erosion removes an element's energy at once and the contact is
// re-bound on the new surface, so the penalty energy stored in springs on faces that vanish is
// booked with a one-cycle lag; a few % is what LS-DYNA users accept for eroding runs.
// Every cycle, not every other one: the corner nodes below (ero23) went into the hole's corner
// element at cycles 22-24 of the TSSFAC 0.9 run too, on odd cycles, which a check of every
// second cycle missed.
void check_eroding_perforation(double tssfac) {
  const double endtim = 8e-6;
  weft::Model model =
      weft::read_deck_text(eroding_deck(endtim, 600.0, 5.0, tssfac), "erode.k", *registry());
  auto o = quiet();
  int worst_count = 0, samples = 0, unresolved = 0;
  std::string worst_detail;
  double worst_depth = 0.0, worst_ratio_dev = 0.0;
  o.on_cycle = [&](const weft::Solver& s) {
    const Intrusion in = intrusion(s);
    ++samples;
    if (in.count > worst_count) worst_detail = "cycle " + std::to_string(s.cycle()) + ":" + in.detail;
    worst_count = std::max(worst_count, in.count);
    worst_depth = std::max(worst_depth, in.worst);
    unresolved += in.unresolved;
    worst_ratio_dev = std::max(worst_ratio_dev, std::fabs(s.energies().ratio() - 1.0));
  };
  weft::Solver solver(model, registry(), o);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  const Intrusion end = intrusion(solver);
  EXPECT_GT(samples, 20);
  EXPECT_GT(end.eroded, 0) << "no plate element eroded";
  EXPECT_EQ(end.count, 0) << "projectile nodes inside alive plate elements at the end";
  EXPECT_EQ(worst_count, 0) << "projectile nodes inside alive plate elements (worst sample), "
                            << "deepest " << worst_depth << "; " << worst_detail;
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.05);
  EXPECT_LT(worst_ratio_dev, 0.05);
  // Perforation: the cube's lowest node has passed below the plate's original lower face.
  double zmin = 1e30, vz = 0.0, m = 0.0;
  for (int id = 1; id <= 125; ++id) {
    const int64_t i = solver.node_index(id);
    zmin = std::min(zmin, solver.x()[3 * i + 2]);
    vz += solver.mass()[i] * solver.v()[3 * i + 2];
    m += solver.mass()[i];
  }
  EXPECT_LT(zmin, 0.0) << "not perforated";
  std::printf("eroding (TSSFAC %s): cycles %lld, eroded %d of %d, intruding worst %d, "
              "unresolved %d, energy ratio %.4f (worst dev %.4f), cube z_min %.4g mm, "
              "v_z %.1f m/s\n",
              tssfac > 0.0 ? std::to_string(tssfac).c_str() : "default",
              static_cast<long long>(r.cycles), end.eroded, end.eroded + end.alive, worst_count,
              unresolved, r.energies.ratio(), worst_ratio_dev, zmin * 1e3, vz / m);
}

TEST(ContactCases, eroding_plate_perforation_keeps_contact_with_remaining_elements) {
  check_eroding_perforation(0.0);
}

// The same perforation at other time steps: which cycles the erosions fall on changes with the
// step, and with them the pattern of eroded and live elements around the hole's corners. Before
// ero23 the cube's bottom corner nodes went 0.1-0.25 mm (natural coordinates about +-0.55,
// +-0.55, 0.05-0.2) into the live corner element of the hole at cycles 22-24 at TSSFAC 0.9,
// 0.8991, 0.8, ...: the elements beside it (one in x, one in y) had eroded, the diagonal one
// had not, and the nearest-segment choice took the edge the two live elements share, seen from
// outside the diagonal one's face (no contact), over the top face the node was 0.06 mm behind.
// The eroding contact now falls back on the nearest face the node is behind (penalty_surface),
// holding a node it catches there late from where it is caught (an offset, as for a re-bind):
// ero23's fallback pushed such nodes out from their whole depth and made energy on
// examples/lead_plate (sliding energy -0.17 J). Sampled every cycle, main before ero24 had 2
// intruding nodes at TSSFAC 0.9, 4 at 0.8991 and 4 at 0.8 (cycles 23-26, 0.44-0.49 deep in
// natural coordinates).
TEST(ContactCases, eroding_plate_perforation_other_time_steps) {
  for (const double tssfac : {0.8991, 0.8}) {
    SCOPED_TRACE("TSSFAC " + std::to_string(tssfac));
    check_eroding_perforation(tssfac);
  }
}

// ---------------------------------------------------------------------------------------------
// (c) Bad input: a contact naming a part or a part set that does not exist is refused with the
// file and line of the contact's card 1 and the missing id in the message.

// Message of the InputError raised by reading or by setting up the solver ("" if none).
std::string input_error_of(const std::string& deck, const std::string& name) {
  try {
    weft::Model model = weft::read_deck_text(deck, name, *registry());
    weft::Solver solver(model, registry(), quiet());
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return {};
}

std::string deck_with_contact(const std::string& contact_kw, const std::string& card1,
                              int& card1_line) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*CONTROL_TERMINATION").line("1e-6,0");
  d.line("*PART").line("strip").line("1,1,1");
  d.line("*SECTION_SHELL").line("1,2,1.0,1").line("1e-4,1e-4,1e-4,1e-4");
  d.line("*MAT_ELASTIC").line("1,1440,90e9,0.3");
  d.shell_grid(2, 2, 1e-3, 1e-3, 1);
  d.line("*SET_PART_LIST").line("5").line("1");
  d.line(contact_kw);
  card1_line = static_cast<int>(std::count(d.text().begin(), d.text().end(), '\n')) + 1;
  d.line(card1).line("0.0,0.0").line("1.0,1.0");
  if (contact_kw.find("ERODING") != std::string::npos) d.line("0,1,1");  // ISYM EROSOP IADJ
  d.line("*END");
  return d.text();
}

TEST(ContactCases, contact_on_missing_part_or_part_set_reports_file_and_line) {
  struct Case {
    const char* kw;
    const char* card1;
    const char* expect;
  };
  const Case cases[] = {
      {"*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", "1,99,3,3", "SURFB = 99: no *PART 99"},
      {"*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", "98,1,3,3", "SURFA = 98: no *PART 98"},
      {"*CONTACT_AUTOMATIC_SINGLE_SURFACE", "7,0,2,0", "SURFA = 7: no *SET_PART 7"},
      {"*CONTACT_ERODING_SURFACE_TO_SURFACE", "5,8,2,2", "SURFB = 8: no *SET_PART 8"},
  };
  for (const auto& c : cases) {
    int line = 0;
    const std::string deck = deck_with_contact(c.kw, c.card1, line);
    const std::string msg = input_error_of(deck, "missing.k");
    SCOPED_TRACE(std::string(c.kw) + " " + c.card1);
    ASSERT_FALSE(msg.empty()) << "no InputError";
    EXPECT_NE(msg.find("missing.k:" + std::to_string(line) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
}

}  // namespace

// Stacked fabric layers: a lead slug (6 x 6 x 6 hexahedra, 0.5 mm, 300 m/s) on three free
// shell layers (0.25 mm thick, mid-planes 1.3 t apart: the study's 30 % spacing), frictionless,
// slug/layers surface to surface plus single surface over the layers. A node of a middle layer
// pressed between its neighbours touches both; when the nearer one changes it must be pushed
// from the new one's side. Keeping the old side pushed it through the new layer and the
// interfaces made energy: here the sliding energy fell to -24 J on a 13.7 J impact within 150
// cycles and the kinetic energy rose to 19 J (bench_contact's bullet case: -41 J on 32 J by
// cycle 200). Now the
// frictionless interface books what it stores (>= 0 up to the time-discretisation error) and
// the energy balance holds.
TEST(ContactCases, slug_on_stacked_shell_layers_makes_no_energy) {
  DeckBuilder d;
  const double h = 0.5e-3, t = 0.25e-3;
  const int n = 16, layers = 3;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("0.0,150");
  d.line("*PART").line("slug").line("1,1,1,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.line("*MAT_PLASTIC_KINEMATIC").line("1,11270,17e9,0.4,8e6,15e6,0.2").line("600,3,0,0");
  // Slug offset by a third of an element from the layers' nodes.
  d.brick(6, 6, 6, 6 * h, 6 * h, 6 * h, 1, 1, 1, -3 * h + 0.17e-3, -3 * h + 0.17e-3,
          (layers - 1) * 1.3 * t + 0.5 * t + 0.05e-3);
  d.line("*SECTION_SHELL").line("2,2,1.0,1").fmt("%.10g,%.10g,%.10g,%.10g", t, t, t, t);
  d.line("*MAT_ELASTIC").line("2,1440,90e9,0.3");
  for (int l = 0; l < layers; ++l) {
    d.line("*PART").fmt("layer %d", l + 1).fmt("%d,2,2", 2 + l);
    shell_grid_at(d, n, n, n * h, n * h, 2 + l, 10001 + 1000 * l, 10001 + 1000 * l, -0.5 * n * h,
                  -0.5 * n * h, l * 1.3 * t);
  }
  d.line("*SET_PART_LIST").line("9").line("2,3,4");
  d.line("*INITIAL_VELOCITY_GENERATION").line("1,2,0,0,0,-300").line("0,0,0,0,0,0");
  d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE").line("1,9,3,2").line("0.0,0.0").line("1.0,1.0");
  d.line("*CONTACT_AUTOMATIC_SINGLE_SURFACE").line("9,0,2,0").line("0.0,0.0").line("1.0,1.0");
  d.line("*END");
  weft::Model model = weft::read_deck_text(d.text(), "slug_layers.k", *registry());
  double worst_sliding = 0.0, worst_ke = 0.0;
  weft::Solver run(model, registry(), [&] {
    weft::RunOptions r = quiet();
    r.on_cycle = [&](const weft::Solver& sv) {
      const weft::Energies e = sv.energies();
      worst_sliding = std::min(worst_sliding, e.sliding);
      worst_ke = std::max(worst_ke, e.kinetic);
    };
    return r;
  }());
  const double ke0 = run.energies().kinetic;
  const auto r = run.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_GT(worst_sliding, -0.005 * ke0);
  EXPECT_LT(worst_ke, 1.001 * ke0);
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.01);
}

// SOFT = 1 while the time step changes under a sustained contact. A steel block rests on a
// clamped steel plate under a body load (it starts touching, at rest, and oscillates on the
// contact springs); *CONTROL_TIMESTEP LCTM halves the step at t = 12-16 us, during the contact.
// SFSA = SFSB = 0.01 make the SOFT = 0 stiffness negligible, so k = SOFSCL m_eff / dt^2.
// The frictionless, undamped penalty is elastic: the work the interface books is the energy
// its springs hold, 1/2 k g^2 >= 0. Re-evaluating k every cycle raised it fourfold on the
// compressed springs: they pushed the block up with energy from nothing and the booked sliding
// energy went negative (to -0.0012 J, -0.87 x its largest value before the step changed);
// keeping the stiffness of each node's episode, it stays >= 0 (least 3e-6 J). (The energy
// ratio of this case, 1.07 at the element step and 0.996 under LCTM, is the same either way:
// SOFT = 1 springs are about as stiff as the elements, and the time discretisation shows.)
std::string resting_block_deck(bool lctm) {
  DeckBuilder d;
  const double h = 1e-3;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("3e-5,0");
  d.line("*CONTROL_TIMESTEP").fmt("0.0,0.9,0,0.0,0.0,%d", lctm ? 7 : 0);
  d.line("*DEFINE_CURVE").line("7").line("0,1e-7").line("1.2e-5,1e-7").line("1.6e-5,5e-8")
      .line("1,5e-8");
  d.line("*PART").line("block").line("1,1,1");
  d.line("*PART").line("plate").line("2,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_ELASTIC").line("1,7850,200e9,0.3");
  // Block 2 x 2 x 2 elements on the plate's top face z = 0, offset from the plate's nodes.
  d.brick(2, 2, 2, 2 * h, 2 * h, 2 * h, 1, 1, 1, -0.7e-3, -0.6e-3, 0.0);
  d.brick(4, 4, 1, 4 * h, 4 * h, h, 2, 1001, 1001, -2e-3, -2e-3, -h);
  std::vector<int> plate;
  for (int i = 0; i < 50; ++i) plate.push_back(1001 + i);
  d.node_set(1, plate);
  d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1,0,0,0");
  d.line("*DEFINE_CURVE").line("8").line("0,1").line("1,1");
  d.line("*LOAD_BODY_Z").line("8,2e6");
  d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE").line("1,2,3,3").line("0.0,0.0")
      .line("0.01,0.01").line("1,0.01");
  d.line("*END");
  return d.text();
}

TEST(ContactCases, soft_constraint_contact_stays_elastic_when_the_step_changes) {
  for (const bool lctm : {false, true}) {
    weft::Model model = weft::read_deck_text(resting_block_deck(lctm), "resting_block.k",
                                             *registry());
    double peak_before = 0.0, worst_after = 1e30, dt_first = 0.0, dt_last = 0.0;
    int64_t cycles = 0;
    weft::Solver run(model, registry(), [&] {
      weft::RunOptions r = quiet();
      r.on_cycle = [&](const weft::Solver& sv) {
        const double e = sv.energies().sliding;
        if (sv.time() < 1.2e-5) peak_before = std::max(peak_before, e);
        else worst_after = std::min(worst_after, e);
        if (cycles++ == 1) dt_first = sv.dt();
        dt_last = sv.dt();
      };
      return r;
    }());
    const auto r = run.run();
    ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
    std::printf("LCTM %d: dt %.3g -> %.3g, %lld cycles, sliding energy: peak %.4g J before "
                "12 us, least %.4g J after; energy ratio %.4f\n",
                lctm ? 1 : 0, dt_first, dt_last, static_cast<long long>(cycles), peak_before,
                worst_after, r.energies.ratio());
    ASSERT_GT(peak_before, 0.0);
    if (lctm) {
      EXPECT_NEAR(dt_last / dt_first, 0.5, 1e-9);
    }
    EXPECT_GT(worst_after, -0.02 * peak_before);
  }
}
