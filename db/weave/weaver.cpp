#include "weaver.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_map>

// The closest-point rule of weft's penalty contact, so that the penetrations removed here are
// the ones that contact finds (CMakeLists.txt: include path).
#include "geometry.h"
#include "centre_line.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "time/run_state.h"
#include "time/solver.h"

namespace weft::weave {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Keyword text built line by line (comma free format: any width, full precision).
class Deck {
 public:
  Deck& line(const std::string& s) {
    text_ += s;
    text_ += '\n';
    return *this;
  }
  Deck& fmt(const char* f, ...) __attribute__((format(printf, 2, 3))) {
    char buf[512];
    va_list ap;
    va_start(ap, f);
    std::vsnprintf(buf, sizeof buf, f, ap);
    va_end(ap);
    return line(buf);
  }
  Deck& ids(const std::vector<int>& v) {  // 8 per line, as *SET_NODE_LIST members
    std::string row;
    int k = 0;
    for (int id : v) {
      row += (k ? "," : "") + std::to_string(id);
      if (++k == 8) {
        line(row);
        row.clear();
        k = 0;
      }
    }
    if (!row.empty()) line(row);
    return *this;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

int parity(int k) { return (std::abs(k) % 2) == 0 ? 1 : -1; }

// One yarn of the patch: a structured strip mesh n_along x n_across nodes.
struct Yarn {
  std::string name;
  int dir = 0;        // 0 warp (along x), 1 weft (along y)
  int k = 0;          // index across: centre at k x pitch
  double s0 = 0.0;    // along-coordinate of the first node
  int n_along = 0;    // nodes along
  std::vector<double> off;     // lateral offsets of the node lines from the centre line
  std::vector<double> strip_t;  // [off.size() - 1] strip thicknesses
  int node0 = 0, elem0 = 0;     // first node / element index (0-based) in the patch
  int centre_line = 0;          // index into off of the centre line (offset 0)
  int n_across() const { return static_cast<int>(off.size()); }
};

struct Patch {
  double L = 0.0;  // half size: the patch is [-L, L] on an unmirrored axis, [0, L] on a mirrored one
  bool mirror_x = false, mirror_y = false;
  std::vector<Yarn> yarns;
  std::vector<double> x0;          // [3n] straight coordinates
  std::vector<double> lift;        // [n] signed lift shape (cos of the along-coordinate)
  std::vector<char> held, sym_x, sym_y;
  PatchGeometry geo;               // connectivity, thickness, yarn of each node/quad
  std::vector<char> nofail;        // [m] quad in the never-failing ring
  int n_nodes() const { return static_cast<int>(lift.size()); }
  int n_quads() const { return static_cast<int>(geo.quad_thick.size()); }
};

// The strips of one yarn across its width. A shell's contact surface is rounded by half its
// thickness around its free edge, so the mesh is narrower than the lens by the outer strip's
// thickness: the contact envelope then spans the lens width b, and parallel neighbours (pitch
// minus b apart, 0.048 mm for CT709, less than a strip is thick) do not press on each other's
// edges. Strip m stands for the m-th of `strips` equal parts of the lens; "area": its thickness
// keeps that part's area on the narrower strip (the yarn's mass and axial stiffness are the
// lens'); "centre": the lens thickness at the part's centre.
struct CrossSection {
  std::vector<double> off, strip_t;  // strips + 1 offsets, strips thicknesses
  double mesh_width = 0.0;
};

// Where a yarn passes from over to under, a node of its edge sits in the gap between the two
// parallel yarns of the other direction, at their height: it touches both their edges unless
// the gap is twice the edge contact thickness (with a margin). The mesh is narrowed to that too.
double mesh_width(const Recipe& r, double edge_t) {
  return std::min(r.width - edge_t, r.pitch - 2.2 * edge_t);
}

CrossSection cross_section(const Recipe& r) {
  const double b = r.width;
  const int n = r.strips;
  CrossSection cs;
  cs.strip_t.resize(n);
  double edge_t = 0.0;
  for (int it = 0; it < 50; ++it) {
    const double bm = mesh_width(r, edge_t);
    for (int m = 0; m < n; ++m) {
      const double u0 = -0.5 * b + m * b / n, u1 = u0 + b / n;
      cs.strip_t[m] = r.strip_thickness == StripThickness::area
                          ? lens_mean_thickness(b, r.height, u0, u1) * b / bm
                          : lens_thickness(b, r.height, 0.5 * (u0 + u1));
    }
    if (std::fabs(cs.strip_t[0] - edge_t) < 1e-12 * b) break;
    edge_t = cs.strip_t[0];
  }
  cs.mesh_width = mesh_width(r, cs.strip_t[0]);
  for (int m = 0; m <= n; ++m) cs.off.push_back(-0.5 * cs.mesh_width + m * cs.mesh_width / n);
  return cs;
}

Patch build_patch(const Recipe& r) {
  Patch P;
  const double p = r.pitch;
  P.L = (r.yarns - 0.5) * p;
  P.mirror_x = r.symmetry != Symmetry::full;
  P.mirror_y = r.symmetry == Symmetry::quarter;
  const double ds = p / r.elements_per_pitch;
  const CrossSection cs = cross_section(r);
  for (int dir = 0; dir < 2; ++dir) {
    // Warps lie across y (index k along y), run along x; wefts the other way round.
    const bool mirror_index = dir == 0 ? P.mirror_y : P.mirror_x;
    const bool mirror_along = dir == 0 ? P.mirror_x : P.mirror_y;
    const int k_lo = mirror_index ? 0 : -(r.yarns - 1);
    for (int k = k_lo; k <= r.yarns - 1; ++k) {
      Yarn y;
      y.dir = dir;
      y.k = k;
      y.name = std::string(dir == 0 ? "Wp" : "Wf") + std::to_string(k);
      y.s0 = mirror_along ? 0.0 : -P.L;
      y.n_along = static_cast<int>(std::lround((P.L - y.s0) / ds)) + 1;
      // The yarn on a symmetry plane keeps the strips on the positive side.
      const bool half = mirror_index && k == 0;
      const int first = half ? r.strips / 2 : 0;
      y.off.assign(cs.off.begin() + first, cs.off.end());
      y.strip_t.assign(cs.strip_t.begin() + first, cs.strip_t.end());
      y.centre_line = half ? 0 : r.strips / 2;
      P.yarns.push_back(y);
    }
  }
  int node = 0, elem = 0;
  for (int yi = 0; yi < static_cast<int>(P.yarns.size()); ++yi) {
    Yarn& y = P.yarns[yi];
    y.node0 = node;
    y.elem0 = elem;
    const int na = y.n_along, nc = y.n_across();
    for (int a = 0; a < na; ++a) {
      const double s = y.s0 + a * ds;
      const double sign = y.dir == 0 ? parity(y.k) : -parity(y.k);
      for (int c = 0; c < nc; ++c) {
        const double lat = y.k * p + y.off[c];
        const double xx = y.dir == 0 ? s : lat, yy = y.dir == 0 ? lat : s;
        P.x0.insert(P.x0.end(), {xx, yy, 0.0});
        const bool end = std::fabs(std::fabs(s) - P.L) < 1e-9 * p;
        P.lift.push_back(end ? 0.0 : sign * std::cos(kPi * s / p));
        P.held.push_back(end);
        P.sym_x.push_back(P.mirror_x && std::fabs(xx) < 1e-12 * p);
        P.sym_y.push_back(P.mirror_y && std::fabs(yy) < 1e-12 * p);
        P.geo.node_yarn.push_back(yi);
        double t = 0.0;
        if (c > 0) t = std::max(t, y.strip_t[c - 1]);
        if (c < nc - 1) t = std::max(t, y.strip_t[c]);
        P.geo.node_thick.push_back(t);
        ++node;
      }
    }
    for (int a = 0; a + 1 < na; ++a)
      for (int c = 0; c + 1 < nc; ++c) {
        const int n00 = y.node0 + a * nc + c, n10 = n00 + nc, n01 = n00 + 1, n11 = n10 + 1;
        // Normal +z and edge 1-2 along the yarn for both directions (warp: along x, across y;
        // weft: along y, across x). Edge 1-2 is the shell's local x: the material a axis of an
        // AOPT 0 law (the elastic-brittle yarn measures its axial strain along it), so a weft
        // numbered across itself would fail on its transverse strain.
        if (y.dir == 0) P.geo.quads.insert(P.geo.quads.end(), {n00, n10, n11, n01});
        else P.geo.quads.insert(P.geo.quads.end(), {n01, n11, n10, n00});
        P.geo.quad_thick.push_back(y.strip_t[c]);
        P.geo.quad_yarn.push_back(yi);
        // Never-failing ring: elements within nofail_ring pitches of the patch edge.
        const double s_mid = y.s0 + (a + 0.5) * ds;
        const double lat_mid = y.k * p + 0.5 * (y.off[c] + y.off[c + 1]);
        const double edge = P.L - r.nofail_ring * p;
        P.nofail.push_back(std::fabs(s_mid) > edge || std::fabs(lat_mid) > edge);
        ++elem;
      }
  }
  P.geo.x = P.x0;
  // Held yarn ends stay where the membrane is tied to them; symmetry nodes on their plane.
  P.geo.locked.assign(3 * P.lift.size(), 0);
  for (size_t i = 0; i < P.lift.size(); ++i) {
    if (P.held[i]) P.geo.locked[3 * i] = P.geo.locked[3 * i + 1] = P.geo.locked[3 * i + 2] = 1;
    if (P.sym_x[i]) P.geo.locked[3 * i] = 1;
    if (P.sym_y[i]) P.geo.locked[3 * i + 1] = 1;
  }
  return P;
}

// Lift amplitude that clears every node of the other yarns: at a crossing the warp is at
// A lift_w and the weft at A lift_f (opposite signs), so a node at the point needs
// A (|lift_w| + |lift_f|) >= (t_node + t_strip) / 2.
double clearing_amplitude(const Recipe& r, const Patch& P) {
  const double p = r.pitch;
  const CrossSection cs = cross_section(r);
  const double b = cs.mesh_width;
  double need = 0.5 * r.height;
  const double ds = p / r.elements_per_pitch;
  for (const Yarn& y : P.yarns) {
    for (int a = 0; a < y.n_along; ++a) {
      const double s = y.s0 + a * ds;
      const double lift_self = std::fabs(std::cos(kPi * s / p));
      // Which yarn of the other direction lies under this along-position, and where in it.
      const int i = static_cast<int>(std::lround(s / p));
      const double u = s - i * p;
      if (std::fabs(u) >= 0.5 * b + 0.5 * cs.strip_t[0]) continue;
      const int m = std::min(r.strips - 1, std::max(0, static_cast<int>(std::floor((u + 0.5 * b) / (b / r.strips)))));
      const double t_other = cs.strip_t[m];
      for (int c = 0; c < y.n_across(); ++c) {
        const double lat = y.k * p + y.off[c];
        const double lift_other = std::fabs(std::cos(kPi * lat / p));
        const double t_node = P.geo.node_thick[y.node0 + a * y.n_across() + c];
        need = std::max(need, 0.5 * (t_node + t_other) / (lift_self + lift_other));
      }
    }
  }
  return need;
}

// Calls f(node, quad, penetration, unit direction from the quad to the node) for every node
// and quad of another yarn that lies within the contact gap (half the sum of the node's and the
// quad's thickness) of the node, with the penetration weft's penalty contact (penalty_surface)
// would find for the pair: its own closest-point rule (geometry.h: bilinear quad, interior
// within its edge tolerance measured along the normal, else the closest point of the edges),
// since its shell surface is the mid-surface offset by t/2 and rounded by t/2 around every
// edge and vertex. The edge and vertex cases are most of the contacts of a woven patch: a
// yarn's cross-section is a convex polygon of flat strips, so a node of the crossing yarn over
// a crease between two strips, or over the apex node of a crossing centre, projects into the
// interior of neither neighbouring strip. A measure of interior projections saw none of them
// (4 x 4 quarter patch: 56 nodes left up to 1.6e-5 m, 10 % of the gap, inside the other yarn;
// the contact pushed them out in the first 17 cycles with 3.1e-4 J that nothing had stored).
// A measure of flat triangles instead of the bilinear quad is off by the quad's warp (up to
// 2e-6 m there: 96 nodes left in contact).
template <class F>
void for_each_penetration(const PatchGeometry& g, F&& f) {
  const int m = static_cast<int>(g.quad_thick.size());
  const int n = static_cast<int>(g.node_yarn.size());
  if (m == 0) return;
  double t_node_max = 0.0;
  for (double t : g.node_thick) t_node_max = std::max(t_node_max, t);
  // Bucket the quads by their xy box (the layer is thin: a 2-D grid is enough), padded by the
  // largest gap a node can have with them.
  double cell = 0.0, lo[2] = {INFINITY, INFINITY};
  std::vector<double> box(4 * m);
  for (int q = 0; q < m; ++q) {
    double b[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (int c = 0; c < 4; ++c)
      for (int d = 0; d < 2; ++d) {
        const double v = g.x[3 * g.quads[4 * q + c] + d];
        b[d] = std::min(b[d], v);
        b[2 + d] = std::max(b[2 + d], v);
      }
    const double pad = 0.5 * (g.quad_thick[q] + t_node_max);
    for (int d = 0; d < 2; ++d) {
      box[4 * q + d] = b[d] - pad;
      box[4 * q + 2 + d] = b[2 + d] + pad;
      lo[d] = std::min(lo[d], box[4 * q + d]);
      cell = std::max(cell, box[4 * q + 2 + d] - box[4 * q + d]);
    }
  }
  std::unordered_map<int64_t, std::vector<int>> grid;
  auto key = [](int64_t i, int64_t j) { return (i << 32) ^ (j & 0xffffffff); };
  for (int q = 0; q < m; ++q) {
    const int64_t i0 = static_cast<int64_t>((box[4 * q] - lo[0]) / cell), i1 = static_cast<int64_t>((box[4 * q + 2] - lo[0]) / cell);
    const int64_t j0 = static_cast<int64_t>((box[4 * q + 1] - lo[1]) / cell), j1 = static_cast<int64_t>((box[4 * q + 3] - lo[1]) / cell);
    for (int64_t i = i0; i <= i1; ++i)
      for (int64_t j = j0; j <= j1; ++j) grid[key(i, j)].push_back(q);
  }
  for (int a = 0; a < n; ++a) {
    const double* xp = &g.x[3 * a];
    const int64_t i = static_cast<int64_t>((xp[0] - lo[0]) / cell), j = static_cast<int64_t>((xp[1] - lo[1]) / cell);
    auto it = grid.find(key(i, j));
    if (it == grid.end()) continue;
    for (int q : it->second) {
      if (g.quad_yarn[q] == g.node_yarn[a]) continue;
      const int* c = &g.quads[4 * q];
      penalty_surface::V3 quad[4];
      for (int k = 0; k < 4; ++k) quad[k] = penalty_surface::load(g.x.data(), c[k]);
      const penalty_surface::V3 xs = penalty_surface::load(g.x.data(), a);
      penalty_surface::Projection pr;
      penalty_surface::project_quad(xs, quad, pr);
      const double gap = 0.5 * (g.node_thick[a] + g.quad_thick[q]);
      const penalty_surface::V3 d = xs - pr.point;
      double pen, nv[3];
      if (pr.inside) {
        const double sd = penalty_surface::dot(d, pr.normal);
        const double side = sd >= 0.0 ? 1.0 : -1.0;
        pen = gap - side * sd;
        nv[0] = side * pr.normal.x;
        nv[1] = side * pr.normal.y;
        nv[2] = side * pr.normal.z;
      } else {
        if (!(pr.distance > 0.0)) continue;  // on the edge line itself: no direction
        pen = gap - pr.distance;
        nv[0] = d.x / pr.distance;
        nv[1] = d.y / pr.distance;
        nv[2] = d.z / pr.distance;
      }
      if (pen <= 0.0) continue;
      f(a, q, pen, nv);
    }
  }
}

}  // namespace

PatchGeometry contact_geometry(const PatchGeometry& g, int ssthk) {
  PatchGeometry c = g;
  if (ssthk == 1) return c;
  // SSTHK 0 as weft's penalty contact applies it (plugins/contacts/penalty_surface/
  // ssthk_limits.h): a quad's thickness at most 0.4 x its shortest edge in these coordinates
  // (the layer's own: a run of the layer takes its edges from its initial geometry), a node's
  // at most the largest limit of its quads.
  const int m = static_cast<int>(g.quad_thick.size());
  std::vector<double> node_cap(g.node_thick.size(), -1.0);
  for (int q = 0; q < m; ++q) {
    const int* cn = &g.quads[4 * q];
    double e = INFINITY;
    for (int k = 0; k < 4; ++k) {
      const double* a = &g.x[3 * cn[k]];
      const double* b = &g.x[3 * cn[(k + 1) % 4]];
      e = std::min(e, std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                (b[2] - a[2]) * (b[2] - a[2])));
    }
    const double cap = 0.4 * e;
    c.quad_thick[q] = std::min(g.quad_thick[q], cap);
    for (int k = 0; k < 4; ++k) node_cap[cn[k]] = std::max(node_cap[cn[k]], cap);
  }
  for (size_t i = 0; i < c.node_thick.size(); ++i)
    if (node_cap[i] >= 0.0) c.node_thick[i] = std::min(g.node_thick[i], node_cap[i]);
  return c;
}

double max_penetration(const PatchGeometry& g) {
  double worst = 0.0;
  for_each_penetration(g, [&](int, int, double pen, const double*) { worst = std::max(worst, pen); });
  return worst;
}

double remove_penetrations(PatchGeometry& g, int& moved) {
  // Jacobi passes: each penetrating node moves out along the direction of the quad it is
  // deepest in (normal, or from the closest edge or vertex). Where two yarns press on each
  // other both sides' nodes penetrate, and each moving by the whole depth would open a gap of
  // that depth (the crossing apexes move apart twice as far as needed, and the crimp grows):
  // the first passes move half the depth, which closes a mutual pair in one pass and a one-sided
  // one geometrically; the last passes move the whole depth, plus a margin of 1e-3 of the gap.
  constexpr int kHalfPasses = 30, kPasses = 40;
  const size_t n = g.node_yarn.size();
  std::vector<double> shift(3 * n, 0.0);
  for (int pass = 0; pass < kPasses; ++pass) {
    std::vector<double> depth(n, 0.0), dir(3 * n, 0.0);
    bool any = false;
    for_each_penetration(g, [&](int a, int q, double pen, const double* nv) {
      // The margin keeps the moved node clear of round-off and of what moving the quad's own
      // nodes in the same pass does to it.
      pen += 1e-3 * 0.5 * (g.node_thick[a] + g.quad_thick[q]);
      if (pen <= depth[a]) return;
      depth[a] = pen;
      for (int k = 0; k < 3; ++k) dir[3 * a + k] = nv[k];
      any = true;
    });
    if (!any) break;
    const double share = pass < kHalfPasses ? 0.5 : 1.0;
    for (size_t a = 0; a < n; ++a) {
      if (depth[a] <= 0.0) continue;
      const double mv = share * depth[a];
      for (int k = 0; k < 3; ++k)
        if (g.locked.empty() || !g.locked[3 * a + k]) {
          g.x[3 * a + k] += mv * dir[3 * a + k];
          shift[3 * a + k] += mv * dir[3 * a + k];
        }
    }
  }
  double largest = 0.0;
  moved = 0;
  for (size_t a = 0; a < n; ++a) {
    const double d = std::sqrt(shift[3 * a] * shift[3 * a] + shift[3 * a + 1] * shift[3 * a + 1] +
                               shift[3 * a + 2] * shift[3 * a + 2]);
    if (d > 0.0) ++moved;
    largest = std::max(largest, d);
  }
  return largest;
}

WovenLayer weave(const std::string& recipe_toml, const std::string& recipe_name,
                 const WeaveOptions& options) {
  const Recipe r = parse_recipe(recipe_toml, recipe_name);
  if (!options.registry) throw std::invalid_argument("weave: no plugin registry given");
  const auto wall0 = std::chrono::steady_clock::now();
  Patch P = build_patch(r);
  const int nn = P.n_nodes(), nq = P.n_quads();
  const double p = r.pitch;

  // ---- the weaving run's timing and damping (overridable in [relax])
  const double c = std::sqrt(r.youngs_modulus / r.density);  // bar wave speed along a yarn
  // Slowest mode that must settle: the axial quarter wave of a yarn held at the patch edge
  // and free to slide at a symmetry plane (or a half wave between two held ends, of twice
  // the length): the same frequency pi c / (2 L).
  const double omega1 = kPi * c / (2.0 * P.L);
  const double damping = r.damping > 0 ? r.damping : 2.0 * omega1;  // critical for that mode
  const double t_lift = r.lift_time > 0 ? r.lift_time : 4.0 / omega1;
  const double t_max = r.max_time > 0 ? r.max_time : t_lift + 80.0 / omega1;
  const double t_settle = 5.0 / omega1;  // the earliest the relaxation may be judged settled
  const double a_clear = clearing_amplitude(r, P) * r.clearance;
  const double a_ref = r.initial_undulation * a_clear;  // stress-free undulation

  // ---- weaving deck: warps part 1, wefts part 2, all *MAT_ELASTIC (study section 3: the
  // yarns are elastic while the weave forms; the failure law is given to the finished layer).
  // The same deck, without the lift and with initial stresses, is the springback run.
  std::vector<int> held, symx, symy;
  for (int i = 0; i < nn; ++i) {
    if (P.held[i]) held.push_back(i + 1);
    if (P.sym_x[i]) symx.push_back(i + 1);
    if (P.sym_y[i]) symy.push_back(i + 1);
  }
  auto patch_deck = [&](const std::vector<double>& xyz, const std::vector<double>* stress,
                        bool lift, double t_end) {
    Deck d;
    d.line("*KEYWORD");
    d.line("*CONTROL_TERMINATION").fmt("%.9g,0", t_end);
    d.line("*CONTROL_TIMESTEP").fmt("0.0,%.6g", r.tssfac);
    // The yarns' single surface contact under the recipe's SSTHK ([contact] ssthk): 0, LS-DYNA's
    // default, limits a strip's contact thickness to 0.4 x its shortest edge (0.15 mm strips on
    // 0.125 mm edges: 0.05 mm), 1 takes the actual thickness. The layer is woven under the
    // setting it is impacted with: a layer woven thick and impacted thin starts with its
    // crossings apart in contact terms (the weave's crossing pressure lost), one woven thin and
    // impacted thick starts interpenetrated. Card 1 at LS-DYNA's defaults.
    const std::string cc = control_contact_card(r.ssthk);
    d.line(cc.substr(0, cc.size() - 1));
    d.line("*PART").line("warps").line("1,1,1");
    d.line("*PART").line("wefts").line("2,1,1");
    d.line("*SECTION_SHELL").line("1,2,1.0,1");
    d.fmt("%.9g,%.9g,%.9g,%.9g", r.height, r.height, r.height, r.height);
    d.line("*MAT_ELASTIC").fmt("1,%.9g,%.9g,%.9g", r.density, r.youngs_modulus, r.poisson);
    d.line("*NODE");
    for (int i = 0; i < nn; ++i) d.fmt("%d,%.17g,%.17g,%.17g", i + 1, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    d.line("*ELEMENT_SHELL_THICKNESS");
    for (int q = 0; q < nq; ++q) {
      const int* cn = &P.geo.quads[4 * q];
      const int pid = P.yarns[P.geo.quad_yarn[q]].dir + 1;
      const double t = P.geo.quad_thick[q];
      d.fmt("%d,%d,%d,%d,%d,%d", q + 1, pid, cn[0] + 1, cn[1] + 1, cn[2] + 1, cn[3] + 1);
      d.fmt("%.9g,%.9g,%.9g,%.9g", t, t, t, t);
    }
    if (stress) {
      d.line("*INITIAL_STRESS_SHELL");
      for (int q = 0; q < nq; ++q) {
        const double* sg = &(*stress)[6 * q];
        d.fmt("%d,1,1,0,0,0", q + 1);
        d.fmt("0.0,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,0.0", sg[0], sg[1], sg[2], sg[3], sg[4], sg[5]);
      }
    }
    // Yarn ends at the patch edge are held: the patch is a piece of a larger fabric.
    d.line("*SET_NODE_LIST").line("1").ids(held);
    d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1");
    if (!symx.empty()) d.line("*SET_NODE_LIST").line("2").ids(symx).line("*BOUNDARY_SPC_SET").line("2,0,1,0,0");
    if (!symy.empty()) d.line("*SET_NODE_LIST").line("3").ids(symy).line("*BOUNDARY_SPC_SET").line("3,0,0,1,0");
    if (lift) {
      // Lift: z displacement (1 - u) A lift(s) x ramp(t), one set per distinct lift value,
      // released (DEATH) when the contact is born.
      d.line("*DEFINE_CURVE").line("1");
      for (int k = 0; k <= 16; ++k)
        d.fmt("%.9g,%.12g", t_lift * k / 16.0, 0.5 * (1.0 - std::cos(kPi * k / 16.0)));
      d.fmt("%.9g,1.0", 10.0 * t_end);
      std::map<int64_t, std::vector<int>> groups;
      for (int i = 0; i < nn; ++i) {
        if (P.held[i] || std::fabs(P.lift[i]) < 1e-12) continue;
        groups[std::llround(P.lift[i] * 1e9)].push_back(i + 1);
      }
      int sid = 10;
      for (const auto& [key, ids] : groups) {
        d.line("*SET_NODE_LIST").fmt("%d", sid).ids(ids);
        d.line("*BOUNDARY_PRESCRIBED_MOTION_SET");
        d.fmt("%d,3,2,1,%.15g,0,%.9g,0", sid, (1.0 - r.initial_undulation) * a_clear * (key * 1e-9), t_lift);
        ++sid;
      }
    }
    d.line("*SET_PART_LIST").line("1").line("1,2");
    d.line("*CONTACT_AUTOMATIC_SINGLE_SURFACE").line("1,0,2,0");
    d.fmt("%.6g,%.6g,0,0,%.6g,0,%.9g,0", r.friction, r.friction, r.contact_damping, lift ? t_lift : 0.0);
    d.fmt("%.6g,%.6g", r.sfs, r.sfs);
    d.line("*DAMPING_GLOBAL").fmt("0,%.9g", damping);
    d.line("*END");
    return d.text();
  };

  // One damped run until the kinetic energy stays under the tolerance of the internal energy
  // for 1/omega1 (a sixth of the slowest period), judged from t_from on.
  struct Relaxed {
    RunResult res;
    double ke_ratio = INFINITY;
    std::vector<double> x, sig;
    std::string deck, state;  // the relaxation deck and its end state (run state bytes)
  };
  auto relax = [&](const std::string& deck, const std::string& what, double t_from) {
    Model model = read_deck_text(deck, recipe_name + " (" + what + " deck)", *options.registry);
    RunOptions ro;
    ro.write_files = false;
    ro.progress = 0;
    ro.threads = options.threads;
    // The lift stretches the yarns; releasing it turns that work into kinetic energy that the
    // damping takes: the error is reported, not used to stop a relaxation.
    ro.energy_error_limit = 0.0;
    ro.energy_warning_limit = 0.0;  // nor warned about: a weave's log and --json stay clean
    Relaxed out;
    double settled_since = -1.0;
    int64_t last_check = -1;
    // A relaxation that stalls: kinetic/internal energy on a floor above the tolerance instead
    // of decaying (4 elements per pitch on a 6 x 6 or larger quarter patch: the ratio stays at
    // 1.1e-4 to 1.7e-4 from a few slowest periods after the lift on, while the hourglass energy
    // grows linearly and the yarn contact's energy falls by what the hourglass and the damping
    // gain: the contact keeps a vibration of the crossings up through the strips' hourglass
    // modes). The ratio's smallest value in each window of 10 / omega1 gives its decay rate over
    // the last three windows; where that rate would not bring it to the tolerance within three
    // times the time left to max_time and the ratio is above 1.5 x the tolerance, the run stops
    // with an error naming the recipe entries. A run that reaches max_time unsettled says the
    // same.
    const double window = 10.0 / omega1;
    double win_start = -1.0, win_min = INFINITY;
    std::vector<double> mins, hg_at, sl_at, t_at;  // per finished window; energies and time at its start
    double hg0 = 0.0, sl0 = 0.0, t0 = 0.0;
    std::string stalled;
    // Why it is not settling, from what the windows saw; empty when they saw too little.
    auto diagnosis = [&](const Energies& e, double now, bool at_end) -> std::string {
      if (mins.size() < 4) return {};
      const size_t k = mins.size() - 1;
      const double m = mins[k], rate = std::pow(mins[k] / mins[k - 3], 1.0 / 3.0);
      const double need = rate < 1.0 ? window * std::log(r.tolerance / m) / std::log(rate) : INFINITY;
      // Early only well above the tolerance: a floor just above it (the 30 x 30 calibration
      // recipe sits at 1.07 x its 3e-4 for 100 us) may still dip under it for 1/omega1 and be
      // judged settled, as it was before this check; that run goes on to max_time.
      if (!at_end && !(need > 3.0 * (t_max - now) && m > 1.5 * r.tolerance)) return {};
      const double dhg = e.hourglass - hg_at[k - 3], dsl = sl_at[k - 3] - e.sliding;
      // Still settling: the window minimum falls by a fifth or more per window (the 3 x 3 strip at
      // initial_undulation 0.4 / 0.5 ended its automatic max_time at 1.2-1.4e-4 falling 33-42 % per
      // window and settled at max_time 4e-5, crimp23; the stalls above sit on a floor). Such a
      // run is told how much longer it needs, not that more max_time will not settle it.
      const bool settling = rate <= 0.8;
      char rate_text[120];
      if (rate < 1.0)
        std::snprintf(rate_text, sizeof rate_text, "falling by %.3g %% per %.3g s", 100.0 * (1.0 - rate), window);
      else
        std::snprintf(rate_text, sizeof rate_text, "not decaying");
      char buf[900];
      std::snprintf(buf, sizeof buf,
                    "%s: the %s run does not settle: kinetic/internal energy %s %.3g (above [relax] "
                    "tolerance = %.3g) from t = %.3g s to %.3g s, %s; meanwhile the hourglass energy grew "
                    "by %.3g J and the yarn contact's energy fell by %.3g J (internal %.3g J). ",
                    recipe_name.c_str(), what.c_str(), settling ? "is still at" : "stays at", m, r.tolerance,
                    t_at[k - 3], now, rate_text, dhg, dsl, e.internal);
      std::string msg = buf;
      if (settling) {
        char more[600];
        std::snprintf(more, sizeof more,
                      "It is still settling: at that rate it reaches the tolerance about %.3g s later (t about "
                      "%.3g s), after the run's end at %.3g s (%s): raise [relax] max_time to about %.2g s, "
                      "or [relax] damping",
                      need, now + need, t_max, r.max_time > 0 ? "[relax] max_time" : "the automatic max_time",
                      now + 2.0 * need);
        msg += more;
      } else if (dhg > 0.0 && dsl > 0.0)
        msg += "The contact keeps a vibration of the crossings up through the yarn strips' hourglass "
               "modes; more [relax] max_time will not settle it. [weave] elements_per_pitch = " +
               std::to_string(r.elements_per_pitch) +
               " is too coarse for the crossings at this patch size (8, the example recipes' value, "
               "settles; the coarse calibration recipes raise [relax] tolerance)";
      else
        msg += "More [relax] max_time will not settle it at this rate: raise [relax] damping or tolerance";
      return msg;
    };
    ro.stop_when = [&](const Solver& s) {
      if (s.cycle() - last_check < 20) return false;
      last_check = s.cycle();
      if (s.time() < t_from) return false;
      const Energies e = s.energies();
      out.ke_ratio = e.internal > 0 ? e.kinetic / e.internal : INFINITY;
      if (win_start < 0.0) {
        win_start = t0 = s.time();
        hg0 = e.hourglass;
        sl0 = e.sliding;
      }
      win_min = std::min(win_min, out.ke_ratio);
      if (s.time() - win_start >= window) {
        mins.push_back(win_min);
        hg_at.push_back(hg0);
        sl_at.push_back(sl0);
        t_at.push_back(t0);
        win_min = INFINITY;
        win_start = t0 = s.time();
        hg0 = e.hourglass;
        sl0 = e.sliding;
        if (out.ke_ratio >= r.tolerance) {
          stalled = diagnosis(e, s.time(), false);
          if (!stalled.empty()) return true;
        }
      }
      if (options.progress && s.cycle() % 2000 < 20) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s %s: cycle %lld t %.3e s  kinetic/internal %.3e", what.c_str(),
                      recipe_name.c_str(), static_cast<long long>(s.cycle()), s.time(), out.ke_ratio);
        options.progress(buf);
      }
      if (out.ke_ratio < r.tolerance) {
        if (settled_since < 0) settled_since = s.time();
        return s.time() - settled_since > 1.0 / omega1;
      }
      settled_since = -1.0;
      return false;
    };
    Solver solver(model, options.registry, ro);
    out.res = solver.run();
    if (out.res.status != RunResult::Status::completed)
      throw std::runtime_error(recipe_name + ": the " + what + " run failed: " + out.res.message);
    if (!stalled.empty()) throw std::runtime_error(stalled + " (stopped at cycle " + std::to_string(solver.cycle()) + ")");
    const Energies e = solver.energies();
    out.ke_ratio = e.internal > 0 ? e.kinetic / e.internal : (e.kinetic > 0 ? INFINITY : 0.0);
    if (!(out.ke_ratio < r.tolerance)) {
      const std::string why = diagnosis(e, solver.time(), true);
      throw std::runtime_error(
          recipe_name + ": the " + what + " run did not relax: kinetic/internal energy " +
          std::to_string(out.ke_ratio) + " at t = " + std::to_string(solver.time()) + " s (cycle " +
          std::to_string(solver.cycle()) + "), above [relax] tolerance = " + std::to_string(r.tolerance) +
          (why.empty() ? "; raise [relax] max_time or damping" : ". " + why));
    }
    out.deck = deck;
    out.state = run_state_bytes(solver.take_state());
    out.x.resize(3 * static_cast<size_t>(nn));
    for (int i = 0; i < nn; ++i)
      for (int k = 0; k < 3; ++k) out.x[3 * i + k] = solver.x()[3 * solver.node_index(i + 1) + k];
    // All stresses at once (element_state() looks each id up: quadratic in the patch size).
    out.sig.assign(6 * static_cast<size_t>(nq), 0.0);
    std::vector<char> got(nq, 0);
    const ElementValues ev = solver.element_values();
    for (size_t k = 0; k < ev.ids.size(); ++k) {
      const int64_t q = ev.ids[k] - 1;
      if (q < 0 || q >= nq) continue;
      std::copy(&ev.stress[6 * k], &ev.stress[6 * k] + 6, &out.sig[6 * q]);
      got[q] = 1;
    }
    for (int q = 0; q < nq; ++q)
      if (!got[q]) throw std::logic_error("weave: element " + std::to_string(q + 1) + " lost");
    return out;
  };
  std::vector<double> x_start(3 * static_cast<size_t>(nn));
  for (int i = 0; i < nn; ++i) {
    x_start[3 * i] = P.x0[3 * i];
    x_start[3 * i + 1] = P.x0[3 * i + 1];
    x_start[3 * i + 2] = a_ref * P.lift[i];
  }
  const Relaxed woven = relax(patch_deck(x_start, nullptr, true, t_max), "weaving", t_lift + t_settle);
  const RunResult& res = woven.res;
  const double ke_ratio = woven.ke_ratio;
  const double weave_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  P.geo.x = woven.x;
  const std::vector<double>& sig = woven.sig;
  // The relaxed contact presses the yarns into each other by the penalty's equilibrium depth.
  // A layer whose stresses are scaled below 1 is not in equilibrium with that: the contact
  // would push the yarns apart at t = 0 with energy nothing stored (weft books it as contact-
  // made energy). As LS-DYNA does with initial penetrations of automatic contacts, the
  // penetrating nodes are moved out, without stress, before the layer is written.
  // Measured with the thickness the layer's contact takes under its SSTHK (contact_geometry):
  // under SSTHK 0 the actual thickness would find every crossing 0.1 mm deep and push the
  // yarns apart.
  // Under SSTHK 0 that thickness depends on the geometry (0.4 x each quad's shortest edge),
  // and the layer's contact takes it from the coordinates the layer is written with, that is
  // after the nodes were moved. Removed against the caps of the relaxed geometry, as the weaver
  // did, a move that shortens an edge thins its quad's contact and one that lengthens it
  // thickens it: the 2 x 2 strip of tests/fabric (4 elements per pitch) was written with 32
  // nodes up to 3.1e-7 m inside their partners (caps changed by up to 5e-7 m), which its
  // contact pushed out at t = 0 with energy nothing had stored (the tension run stopped on the
  // energy check at cycle 53), while the report said max_penetration 0. So the caps are made
  // again from the moved geometry and what they find is moved out again, until the layer as
  // written has no penetration under its own contact (each round's moves are about 0.4 x the
  // last's edge changes: 2 to 3 rounds). Under SSTHK 1 the thickness does not depend on the
  // geometry: one round, as before.
  PatchGeometry cgeo = contact_geometry(P.geo, r.ssthk);
  const double pen_woven = max_penetration(cgeo);
  const std::vector<double> x_relaxed = P.geo.x;
  int moved = 0, removal_rounds = 1;
  double pushed = remove_penetrations(cgeo, moved);
  P.geo.x = cgeo.x;
  if (r.ssthk == 0) {
    constexpr int kRemovalRounds = 10;
    for (; removal_rounds < kRemovalRounds; ++removal_rounds) {
      cgeo = contact_geometry(P.geo, r.ssthk);
      if (!(max_penetration(cgeo) > 0.0)) break;
      int moved_now = 0;
      remove_penetrations(cgeo, moved_now);
      P.geo.x = cgeo.x;
    }
    cgeo = contact_geometry(P.geo, r.ssthk);  // the caps of the layer as written (the report's max_penetration)
    // Moved nodes and the largest move, over all rounds.
    moved = 0;
    pushed = 0.0;
    for (int i = 0; i < nn; ++i) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double d = P.geo.x[3 * i + k] - x_relaxed[3 * i + k];
        d2 += d * d;
      }
      if (d2 > 0.0) ++moved;
      pushed = std::max(pushed, std::sqrt(d2));
    }
  }
  double axial_sum[2] = {0, 0}, relaxed_sum[2] = {0, 0};
  int axial_n[2] = {0, 0};
  for (int q = 0; q < nq; ++q) {
    const int dir = P.yarns[P.geo.quad_yarn[q]].dir;
    axial_sum[dir] += sig[6 * q + dir];  // sigma_xx of warps, sigma_yy of wefts
    relaxed_sum[dir] += sig[6 * q + dir];
    ++axial_n[dir];
  }
  const double pen = max_penetration(cgeo);

  // Crimp: centre-line length over projected length, minus 1, averaged over the yarns of a direction.
  double crimp_sum[2] = {0, 0};
  int crimp_n[2] = {0, 0};
  for (const Yarn& y : P.yarns) {
    double len = 0.0;
    const int nc = y.n_across();
    for (int a = 0; a + 1 < y.n_along; ++a) {
      const double* p0 = &P.geo.x[3 * (y.node0 + a * nc + y.centre_line)];
      const double* p1 = &P.geo.x[3 * (y.node0 + (a + 1) * nc + y.centre_line)];
      len += std::sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) + (p1[1] - p0[1]) * (p1[1] - p0[1]) +
                       (p1[2] - p0[2]) * (p1[2] - p0[2]));
    }
    const double* first = &P.geo.x[3 * (y.node0 + y.centre_line)];
    const double* last = &P.geo.x[3 * (y.node0 + (y.n_along - 1) * nc + y.centre_line)];
    const double proj = std::fabs(last[y.dir] - first[y.dir]);
    crimp_sum[y.dir] += len / proj - 1.0;
    ++crimp_n[y.dir];
  }
  // The relaxed centre lines must be smooth (centre_line.h): the KE/IE settle check does not see
  // a node-to-node zig-zag frozen in by too little damping (crimp23), which the layer would keep
  // as its stress-free shape. Judged on the geometry as written (after the penetration moves),
  // and also reported for the relaxed one.
  struct Worst {
    CentreLineMeasure m;
    const Yarn* y = nullptr;
  };
  auto worst_centre_line = [&](const std::vector<double>& x) {
    Worst w;
    for (const Yarn& y : P.yarns) {
      std::vector<double> z(y.n_along);
      for (int a = 0; a < y.n_along; ++a) z[a] = x[3 * (y.node0 + a * y.n_across() + y.centre_line) + 2];
      const CentreLineMeasure m = measure_centre_line(z, p / r.elements_per_pitch, p, y.s0 == 0.0);
      if (!w.y || m.ratio > w.m.ratio) w = {m, &y};
    }
    return w;
  };
  const Worst cl = worst_centre_line(P.geo.x), cl_relaxed = worst_centre_line(x_relaxed);
  const double cl_s = cl.y ? cl.y->s0 + cl.m.node * p / r.elements_per_pitch : 0.0;
  const double cl_lat = cl.y ? cl.y->k * p : 0.0;
  if (cl.m.ratio > 1.0 && !r.accept_centre_line_zigzag) {
    const bool warp = cl.y->dir == 0;
    char buf[1600];
    std::snprintf(
        buf, sizeof buf,
        "%s: the relaxed yarn centre lines zig-zag node to node: yarn %s at %s = %.4g mm (%s = %.4g mm), "
        "|z[a-1] - 2 z[a] + z[a+1]| = %.3g um where the yarn's own smooth shape allows %.3g um (%.3g x the "
        "second difference of a cosine through the yarn's heights, amplitude %.3g um, at %d elements per "
        "pitch), %.2f times the allowed. The layer is not written: it would keep the zig-zag as its "
        "stress-free shape and report false crimp (%.3g %% warp, %.3g %% weft). Raise [relax] damping "
        "(this weave: %s %.3g 1/s; the automatic one of this patch is %.3g; for the 10 x 10 quarter patch "
        "of 1 mm pitch three times its automatic 2.6e6, 7.8e6, gave clean cosines), or set [relax] "
        "accept_centre_line_zigzag = true to write it anyway",
        recipe_name.c_str(), cl.y->name.c_str(), warp ? "x" : "y", 1e3 * cl_s, warp ? "y" : "x", 1e3 * cl_lat,
        1e6 * cl.m.second_difference, 1e6 * cl.m.allowed, kCentreLineFactor, 1e6 * cl.m.amplitude,
        r.elements_per_pitch, cl.m.ratio, 100.0 * (crimp_n[0] ? crimp_sum[0] / crimp_n[0] : 0.0),
        100.0 * (crimp_n[1] ? crimp_sum[1] / crimp_n[1] : 0.0),
        r.damping > 0 ? "[relax] damping =" : "the automatic damping", damping, 2.0 * omega1);
    throw std::runtime_error(buf);
  }
  double ztop = -INFINITY, zbot = INFINITY;
  for (int i = 0; i < nn; ++i) {
    ztop = std::max(ztop, P.geo.x[3 * i + 2] + 0.5 * P.geo.node_thick[i]);
    zbot = std::min(zbot, P.geo.x[3 * i + 2] - 0.5 * P.geo.node_thick[i]);
  }
  const double thickness = ztop - zbot;
  double yarn_mass = 0.0;
  for (int q = 0; q < nq; ++q) {
    const int* cn = &P.geo.quads[4 * q];
    double d1[3], d2[3];
    for (int k = 0; k < 3; ++k) {
      d1[k] = P.geo.x[3 * cn[2] + k] - P.geo.x[3 * cn[0] + k];
      d2[k] = P.geo.x[3 * cn[3] + k] - P.geo.x[3 * cn[1] + k];
    }
    const double cx = d1[1] * d2[2] - d1[2] * d2[1], cy = d1[2] * d2[0] - d1[0] * d2[2],
                 cz = d1[0] * d2[1] - d1[1] * d2[0];
    yarn_mass += r.density * P.geo.quad_thick[q] * 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
  }
  const double patch_area = (P.mirror_x ? P.L : 2 * P.L) * (P.mirror_y ? P.L : 2 * P.L);
  const double areal = yarn_mass / patch_area;

  // ---- the layer: patch (parts 1 yarn, 2 yarn_nofail) + membrane (part 3) tied to its edge
  const double t_m = r.membrane_thickness > 0 ? r.membrane_thickness : thickness;
  const double rho_m = r.density_ratio * areal / t_m;
  const double e_m = r.modulus_ratio * r.youngs_modulus;
  const double g_m = r.shear_ratio * e_m;
  // Membrane grid lines along one axis: uniform cells of about first_size up to the patch edge
  // L, then growing by `grading` up to the extent; mirrored for an axis without a symmetry plane.
  auto axis = [&](bool mirrored) {
    const double s0 = r.first_size > 0 ? r.first_size : p;
    const int n0 = std::max(1, static_cast<int>(std::lround(P.L / s0)));
    std::vector<double> pos;
    for (int i = 0; i <= n0; ++i) pos.push_back(P.L * i / n0);
    double h = P.L / n0, at = P.L;
    while (at < r.extent * (1 - 1e-12)) {
      h *= r.grading;
      if (at + h > r.extent || r.extent - (at + h) < 0.5 * h * r.grading) {
        // The last cell ends at the extent (merged with what would be a sliver).
        at = r.extent;
      } else {
        at += h;
      }
      pos.push_back(at);
    }
    if (!mirrored) {
      std::vector<double> full;
      for (size_t i = pos.size(); i-- > 1;) full.push_back(-pos[i]);
      full.insert(full.end(), pos.begin(), pos.end());
      return full;
    }
    return pos;
  };
  const std::vector<double> gx = axis(P.mirror_x), gy = axis(P.mirror_y);
  const int mx = static_cast<int>(gx.size()), my = static_cast<int>(gy.size());
  std::vector<int> mnode(static_cast<size_t>(mx) * my, 0);
  std::vector<std::array<int, 4>> mquads;
  auto in_patch = [&](double xc, double yc) { return std::fabs(xc) < P.L && std::fabs(yc) < P.L; };
  int next_node = nn + 1;
  for (int j = 0; j + 1 < my; ++j)
    for (int i = 0; i + 1 < mx; ++i) {
      if (in_patch(0.5 * (gx[i] + gx[i + 1]), 0.5 * (gy[j] + gy[j + 1]))) continue;
      // Edge 1-2 (the shell's local x, which carries the stress and the AOPT 0 axes of the
      // orthotropic membrane) runs along x beyond the warp ends (|x| >= |y|) and along y beyond
      // the weft ends (|y| > |x|), so that the two sides are each other's mirror image. With edge 1-2 along x everywhere, the membrane beyond
      // the weft ends, sheared along the symmetry plane x = 0, turned its frame with the
      // x-lines and gave way under the wefts' pull (issue 11: the wefts' ends pulled in twice
      // as far as the warps', the wefts at half the warps' strain).
      const bool weft_side = std::fabs(0.5 * (gy[j] + gy[j + 1])) > std::fabs(0.5 * (gx[i] + gx[i + 1]));
      const int corner_x[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
      const int corner_y[4][2] = {{i + 1, j}, {i + 1, j + 1}, {i, j + 1}, {i, j}};
      const auto& corner = weft_side ? corner_y : corner_x;
      std::array<int, 4> q;
      for (int c = 0; c < 4; ++c) {
        int& id = mnode[static_cast<size_t>(corner[c][1]) * mx + corner[c][0]];
        if (!id) id = next_node++;
        q[c] = id;
      }
      mquads.push_back(q);
    }

  Deck k;
  k.line("$ weft woven layer: " + (r.name.empty() ? recipe_name : r.name));
  k.line("$ made by weft::weave::weave from the recipe stored with it; units kg, m, s (N, Pa)");
  k.fmt("$ patch %d x %d yarns (%s), pitch %.6g m, relaxed crimp warp %.5f weft %.5f, thickness %.6g m",
        r.yarns, r.yarns, r.symmetry == Symmetry::quarter ? "quarter" : r.symmetry == Symmetry::half ? "half" : "full",
        p, crimp_n[0] ? crimp_sum[0] / crimp_n[0] : 0.0, crimp_n[1] ? crimp_sum[1] / crimp_n[1] : 0.0, thickness);
  k.fmt("$ residual stress fraction %.6g of the relaxed state", r.residual_fraction);
  k.line("*PART").line("yarn").line("1,1,1");
  k.line("*PART").line("yarn_nofail").line("2,1,2");
  k.line("*PART").line("membrane").line("3,2,3");
  k.line("*SECTION_SHELL").line("1,2,1.0,1");
  k.fmt("%.9g,%.9g,%.9g,%.9g", r.height, r.height, r.height, r.height);
  k.line("*SECTION_SHELL").line("2,2,1.0,1");
  k.fmt("%.9g,%.9g,%.9g,%.9g", t_m, t_m, t_m, t_m);
  if (r.failure_law == FailureLaw::yarn_elastic_brittle) {
    k.line("$ yarn: fails at total axial strain EPSF (weft's elastic-brittle law)");
    k.line("*MAT_YARN_ELASTIC_BRITTLE");
    k.fmt("1,%.9g,%.9g,%.9g,%.9g,%.9g", r.density, r.youngs_modulus, r.poisson, r.failure_strain,
          r.compressive_failure_strain);
  } else {
    k.line("$ yarn: MAT_003 yielding at SIGY = E x failure strain, eroding at effective plastic strain FS");
    k.line("*MAT_PLASTIC_KINEMATIC");
    k.fmt("1,%.9g,%.9g,%.9g,%.9g,0.0,0.0", r.density, r.youngs_modulus, r.poisson,
          r.youngs_modulus * r.failure_strain);
    k.fmt("0.0,0.0,%.9g,0", r.plastic_fs);
  }
  k.line("$ yarn next to the membrane: never fails (study section 2.3)");
  k.line("*MAT_ELASTIC").fmt("2,%.9g,%.9g,%.9g", r.density, r.youngs_modulus, r.poisson);
  k.fmt("$ membrane: areal density %.4g x patch, E %.4g x yarn, G/E %.4g, thickness %.6g m",
        r.density_ratio, r.modulus_ratio, r.shear_ratio, t_m);
  k.line("*MAT_ORTHOTROPIC_ELASTIC");
  k.fmt("3,%.9g,%.9g,%.9g,0.0,%.9g,0.0,0.0", rho_m, e_m, e_m, r.membrane_poisson);
  k.fmt("%.9g,0.0,0.0,0", g_m);
  k.line("*NODE");
  for (int i = 0; i < nn; ++i)
    k.fmt("%d,%.15g,%.15g,%.15g", i + 1, P.geo.x[3 * i], P.geo.x[3 * i + 1], P.geo.x[3 * i + 2]);
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i)
      if (const int id = mnode[static_cast<size_t>(j) * mx + i]) k.fmt("%d,%.15g,%.15g,0.0", id, gx[i], gy[j]);
  k.line("*ELEMENT_SHELL_THICKNESS");
  for (int q = 0; q < nq; ++q) {
    const int* cn = &P.geo.quads[4 * q];
    const double t = P.geo.quad_thick[q];
    k.fmt("%d,%d,%d,%d,%d,%d", q + 1, P.nofail[q] ? 2 : 1, cn[0] + 1, cn[1] + 1, cn[2] + 1, cn[3] + 1);
    k.fmt("%.9g,%.9g,%.9g,%.9g", t, t, t, t);
  }
  for (size_t q = 0; q < mquads.size(); ++q) {
    const auto& cn = mquads[q];
    k.fmt("%d,3,%d,%d,%d,%d", nq + 1 + static_cast<int>(q), cn[0], cn[1], cn[2], cn[3]);
    k.fmt("%.9g,%.9g,%.9g,%.9g", t_m, t_m, t_m, t_m);
  }
  double written_sum[2] = {0, 0};
  if (r.residual_fraction > 0.0) {
    k.line("*INITIAL_STRESS_SHELL");
    for (int q = 0; q < nq; ++q) {
      const double* s = &sig[6 * q];
      const double f = r.residual_fraction;
      k.fmt("%d,1,1,0,0,0", q + 1);
      // LS-DYNA order SIGXX SIGYY SIGZZ SIGXY SIGYZ SIGZX; weft's stress is xx yy zz xy yz zx.
      k.fmt("0.0,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,0.0", f * s[0], f * s[1], f * s[2], f * s[3], f * s[4], f * s[5]);
      written_sum[P.yarns[P.geo.quad_yarn[q]].dir] += f * s[P.yarns[P.geo.quad_yarn[q]].dir];
    }
  }
  // Node sets: 1 x = 0 plane, 2 y = 0 plane (symmetry, SPC DOFX / DOFY), 3 the yarn ends tied
  // to the membrane, 4 the membrane's outer edge.
  std::vector<int> set_x, set_y, set_edge, set_outer;
  for (int i = 0; i < nn; ++i) {
    if (P.sym_x[i]) set_x.push_back(i + 1);
    if (P.sym_y[i]) set_y.push_back(i + 1);
    if (P.held[i]) set_edge.push_back(i + 1);
  }
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i) {
      const int id = mnode[static_cast<size_t>(j) * mx + i];
      if (!id) continue;
      if (P.mirror_x && i == 0) set_x.push_back(id);
      if (P.mirror_y && j == 0) set_y.push_back(id);
      if (i == mx - 1 || j == my - 1 || (!P.mirror_x && i == 0) || (!P.mirror_y && j == 0))
        set_outer.push_back(id);
    }
  nlohmann::json sets = nlohmann::json::object();
  auto node_set = [&](int id, const std::string& title, const std::vector<int>& ids, const std::string& use) {
    if (ids.empty()) return;
    k.line("*SET_NODE_LIST_TITLE").line(title).fmt("%d", id).ids(ids);
    sets[title] = {{"id", id}, {"type", "node"}, {"use", use}, {"count", ids.size()}};
  };
  node_set(1, "sym_x0", set_x, "symmetry plane x = 0: *BOUNDARY_SPC_SET DOFX");
  node_set(2, "sym_y0", set_y, "symmetry plane y = 0: *BOUNDARY_SPC_SET DOFY");
  node_set(3, "patch_edge", set_edge, "yarn ends tied to the membrane (tie slave side)");
  node_set(4, "membrane_outer", set_outer, "outer edge of the membrane (free in the study)");
  k.line("*SET_PART_LIST_TITLE").line("yarns").line("1").line("1,2");
  k.line("*SET_PART_LIST_TITLE").line("layer").line("2").line("1,2,3");
  sets["yarns"] = {{"id", 1}, {"type", "part"}, {"use", "yarn-yarn single-surface contact"}};
  sets["layer"] = {{"id", 2}, {"type", "part"}, {"use", "every part of the layer"}};
  k.line(std::string("$ yarn-yarn contact: penalty scale SFS, friction FS = FD; woven under *CONTROL_CONTACT SSTHK ") +
         (r.ssthk ? "1 (the actual yarn thickness)" : "0 (at most 0.4 x the shortest edge)") +
         ": a master deck must state the same");
  k.line("*CONTACT_AUTOMATIC_SINGLE_SURFACE").line("1,0,2,0");
  k.fmt("%.6g,%.6g,0,0,%.6g,0,0,0", r.friction, r.friction, r.vdc);
  k.fmt("%.6g,%.6g", r.sfs, r.sfs);
  k.line("$ the yarn ends at the patch edge tied to the membrane");
  k.line("*CONTACT_TIED_SHELL_EDGE_TO_SURFACE").line("3,3,4,3").line("0,0").line("1,1");

  WovenLayer out;
  out.include_k = k.text();
  out.weave_deck = woven.deck;
  out.weave_state = woven.state;
  out.recipe_toml = recipe_toml;
  nlohmann::json parts = nlohmann::json::array();
  parts.push_back({{"id", 1}, {"role", "yarn"}, {"title", "yarn"}});
  parts.push_back({{"id", 2}, {"role", "yarn_nofail"}, {"title", "yarn_nofail"}});
  parts.push_back({{"id", 3}, {"role", "membrane"}, {"title", "membrane"}});
  nlohmann::json yarns = nlohmann::json::array();
  for (const Yarn& y : P.yarns) {
    const int ne = (y.n_along - 1) * (y.n_across() - 1);
    std::vector<int> ids(ne);
    int fail = 0;
    for (int e = 0; e < ne; ++e) {
      ids[e] = y.elem0 + e + 1;
      fail += !P.nofail[y.elem0 + e];
    }
    yarns.push_back({{"name", y.name}, {"direction", y.dir == 0 ? "warp" : "weft"}, {"part", 1},
                     {"nofail_part", 2}, {"failing_elements", fail}, {"elements", ids}});
  }
  const double e_err = res.energy_error;
  nlohmann::json report = {
      {"crimp_warp", crimp_n[0] ? crimp_sum[0] / crimp_n[0] : 0.0},
      {"crimp_weft", crimp_n[1] ? crimp_sum[1] / crimp_n[1] : 0.0},
      {"thickness", thickness},
      {"areal_density", areal},
      {"nominal_areal_density", r.nominal_areal_density},
      {"areal_density_ratio", areal / r.nominal_areal_density},
      {"weave_time_s", weave_seconds},
      {"cycles", res.cycles},
      {"weave_end_time", res.time},
      {"final_ke_ratio", ke_ratio},
      {"max_penetration", pen},
      {"energy_error", e_err},
      {"energy_error_max", res.energy_error_max},
      {"lift_amplitude", a_clear},
      {"damping", damping},
      {"lift_time", t_lift},
      {"strip_thickness", P.yarns.back().strip_t},
      {"lens_area", lens_area(r.width, r.height)},
      {"mean_axial_stress_relaxed", {axial_n[0] ? relaxed_sum[0] / axial_n[0] : 0.0, axial_n[1] ? relaxed_sum[1] / axial_n[1] : 0.0}},
      {"max_penetration_relaxed", pen_woven},
      {"penetration_nodes_moved", moved},
      {"penetration_largest_move", pushed},
      {"penetration_removal_rounds", removal_rounds},
      {"mean_axial_stress_written", {axial_n[0] ? written_sum[0] / axial_n[0] : 0.0, axial_n[1] ? written_sum[1] / axial_n[1] : 0.0}},
      {"membrane", {{"thickness", t_m}, {"density", rho_m}, {"E", e_m}, {"G", g_m}, {"elements", mquads.size()}}},
      {"patch_nodes", nn},
      {"patch_elements", nq},
      {"patch_half_size", P.L},
      {"centre_line", {{"ratio", cl.m.ratio},
                       {"yarn", cl.y ? cl.y->name : ""},
                       {"position", cl_s},
                       {"second_difference", cl.m.second_difference},
                       {"allowed", cl.m.allowed},
                       {"factor", kCentreLineFactor},
                       {"ratio_relaxed", cl_relaxed.m.ratio},
                       {"accepted", cl.m.ratio > 1.0 ? "accepted ([relax] accept_centre_line_zigzag)" : "passed"}}},
      {"weaver_version", kWeaverVersion},
      {"ssthk", r.ssthk}};
  out.meta = {{"name", r.name.empty() ? recipe_name : r.name},
              {"units", "kg, m, s (N, Pa)"},
              {"parts", parts},
              {"yarns", yarns},
              {"sets", sets},
              {"contacts", {{{"type", "*CONTACT_AUTOMATIC_SINGLE_SURFACE"}, {"surfa", "part set 1"}},
                            {{"type", "*CONTACT_TIED_SHELL_EDGE_TO_SURFACE"}, {"surfa", "node set 3"}, {"surfb", "part 3"}}}},
              {"report", report}};
  return out;
}

}  // namespace weft::weave
